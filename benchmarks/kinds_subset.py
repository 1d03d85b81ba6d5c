"""The benchmark report on a stated subset of the suite (the full run is long on 2 cores).

Scenes whose suite index i has ``i % every == offset`` (and, unless ``--large``, not the
large family), ``--trials`` trials each, the same seeds as ``actowl benchmark``:

    python benchmarks/kinds_subset.py --variants paper,recommended,kinds --every 4 --offset 1 \\
        --trials 1 --out docs/results/kinds_subset
"""

from __future__ import annotations

import argparse
from pathlib import Path

from actowl.experiments import benchmark as bm
from actowl.experiments.benchmark_report import write_outputs
from actowl.experiments.harness import timed_execute


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variants", default="paper,recommended,kinds")
    ap.add_argument("--every", type=int, default=4)
    ap.add_argument("--offset", type=int, default=1)
    ap.add_argument("--large", action="store_true", help="keep the large family")
    ap.add_argument("--trials", type=int, default=1)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("kinds_subset"))
    args = ap.parse_args()
    names = bm.parse_variants(args.variants)
    specs = [
        s
        for s in bm.suite()
        if s.index % args.every == args.offset and (args.large or s.family != "large")
    ]
    tasks = bm.make_tasks(specs, names, seed=args.seed, trials=args.trials)
    records, interrupted, execution = timed_execute(
        tasks, workers=args.workers, run=bm.run_benchmark_task, cost=bm.task_cost
    )
    config = {"quick": False, "seed": args.seed, "variants": names, "unavailable": {},
              "trials": args.trials, "particles": 100, "tau": bm.TAU}  # fmt: skip
    doc = bm.build_document(
        specs, names, tasks, records, config=config, interrupted=interrupted, execution=execution
    )
    command = "python benchmarks/kinds_subset.py " + " ".join(
        f"--{k} {v}" for k, v in vars(args).items() if k not in ("out", "large") or v is True
    )
    paths = write_outputs(doc, args.out, command=command, timing=False)
    print(paths.get("report", args.out))


if __name__ == "__main__":
    main()

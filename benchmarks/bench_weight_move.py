"""What a move of the learned weights costs on the incremental path, and what it does to
owner accuracy and ARI.

Runs the sessions of ``actowl simulate FILE --preset recommended --max-questions Q --trials T``
(the same trial seeds, the same summary) on each scene file given, and prints per scene the
mean ± standard error over the trials of the owner accuracy after the last question, the mean
over questions 1..Q of the accuracy and of the ARI, the CPU seconds of a trial, and how many
answers moved the weights and how many of those rebuilt the particles from every object
(on the incremental path, above 200 objects: up to ``learner.MOVE_REBUILD_MAX_OBJECTS`` every
move, beyond none, the particles reweighted to the new weights' target, ``filter.retarget``).
``--arm`` runs another rule for the moves of the incremental path instead of the code's:

- ``reweight``: every move reweights the particles (the rule beyond the limit, everywhere);
- ``reweight-ess``: a move reweights the particles while their ESS stays ≥ R/2 and rebuilds
  them otherwise.

With ``--json`` every trial's row too; ``--compare A B`` reads two such outputs (two arms, or
the code before and after) and prints the differences, paired by scene and trial.

    actowl generate home0.yaml --owners 20 --objects 1000 --seed 0
    python benchmarks/bench_weight_move.py home0.yaml --trials 30 --json > after.jsonl
    PYTHONPATH=/path/to/the/code/before/src python benchmarks/bench_weight_move.py \\
        home0.yaml --trials 30 --json > before.jsonl
    python benchmarks/bench_weight_move.py --compare before.jsonl after.jsonl
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from contextlib import contextmanager
from pathlib import Path

METRICS = ("accuracy_last", "accuracy_mean", "ari_mean", "cpu_s", "moves", "rebuilds")
ARMS = ("as-is", "reweight", "reweight-ess")


@contextmanager
def arm(name: str):
    """The rule of one arm for a move of the weights on the incremental path."""
    from actowl.engine import update as up

    if name == "as-is":
        yield
        return
    from actowl.core import filter as pf
    from actowl.core.streams import Stream, generator

    move = up.move_weights

    def reweight(work, before, particles, obs):
        rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
        moved, info = pf.retarget(rng, before, work.spec, particles)
        if name == "reweight-ess" and info.ess < 0.5 * particles.n_particles:
            return up._rebuild(work, obs)[0]
        return moved

    up.move_weights = reweight
    try:
        yield
    finally:
        up.move_weights = move


@contextmanager
def counting():
    """Counts the re-fits that moved the weights and the rebuilds that followed a move."""
    from actowl.engine import update as up

    counts = {"moves": 0, "rebuilds": 0}
    relearn, absorb, rebuild = up._relearn, up._absorb, up._rebuild
    inside = [False]

    def counted_relearn(work, particles, obs):
        moved = relearn(work, particles, obs)
        counts["moves"] += bool(moved and inside[0])
        return moved

    def counted_absorb(work, n):
        inside[0] = True
        try:
            return absorb(work, n)
        finally:
            inside[0] = False

    def counted_rebuild(work, obs):
        counts["rebuilds"] += inside[0]  # a rebuild inside an incremental update: a move's
        return rebuild(work, obs)

    up._relearn, up._absorb, up._rebuild = counted_relearn, counted_absorb, counted_rebuild
    try:
        yield counts
    finally:
        up._relearn, up._absorb, up._rebuild = relearn, absorb, rebuild


def mean_se(values: list[float]) -> tuple[float, float]:
    m = statistics.fmean(values)
    se = statistics.stdev(values) / len(values) ** 0.5 if len(values) > 1 else float("nan")
    return m, se


def run(
    path: Path, trials: int, seed: int, questions: int, rule: str = "as-is"
) -> tuple[dict, list[dict]]:
    """The simulate summary of one scene file and one row per trial."""
    import numpy as np

    from actowl.engine.settings import PRESETS
    from actowl.experiments.simulation import class_priors, run_trial, summarise, trial_seeds
    from actowl.scenes.scene import load_scene

    scene = load_scene(path)
    priors = class_priors(scene)
    results, rows = [], []
    for trial, s in enumerate(trial_seeds(seed, trials)):
        with arm(rule), counting() as counts:
            t0 = time.process_time()
            result = run_trial(
                scene,
                "actowl",
                s,
                PRESETS["recommended"],
                max_questions=questions,
                priors=priors,
            )
            cpu = time.process_time() - t0
        results.append(result)
        asked = [st for st in result.steps if st.step >= 1]
        rows.append(
            {
                "scene": str(path),
                "arm": rule,
                "trial": trial,
                "seed": s,
                "accuracy_last": result.steps[-1].accuracy,
                "accuracy_mean": float(np.mean([st.accuracy for st in asked])),
                "ari_mean": float(np.mean([st.ari for st in asked])),
                "cpu_s": round(cpu, 2),
                **counts,
            }
        )
    summary = {"scene": scene.name, "method": "actowl", "trials": trials, "seed": seed}
    return {**summary, "steps": summarise(results)}, rows


def report(rows: list[dict]) -> None:
    for scene in dict.fromkeys(r["scene"] for r in rows):
        mine = [r for r in rows if r["scene"] == scene]
        cells = "  ".join(
            "{} {:.4f} ± {:.4f}".format(k, *mean_se([r[k] for r in mine])) for k in METRICS
        )
        print(f"{scene} ({len(mine)} trials): {cells}")


def compare(before: list[dict], after: list[dict]) -> None:
    key = {(r["scene"], r["trial"]): r for r in before}
    pairs = [(key[(r["scene"], r["trial"])], r) for r in after if (r["scene"], r["trial"]) in key]
    for scene in dict.fromkeys(b["scene"] for b, _ in pairs):
        mine = [(b, a) for b, a in pairs if b["scene"] == scene]
        print(f"{scene}: {len(mine)} paired trials, mean ± standard error")
        for k in METRICS:
            b, a = mean_se([p[0][k] for p in mine]), mean_se([p[1][k] for p in mine])
            d = mean_se([p[1][k] - p[0][k] for p in mine])
            print(
                f"  {k:14s} before {b[0]:8.4f} ± {b[1]:.4f}   after {a[0]:8.4f} ± {a[1]:.4f}"
                f"   after − before {d[0]:+8.4f} ± {d[1]:.4f}"
            )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", type=Path, help="Scene files (actowl generate).")
    parser.add_argument("--trials", type=int, default=30)
    parser.add_argument("--seed", type=int, default=0, help="Master seed, as simulate's.")
    parser.add_argument("--max-questions", type=int, default=40)
    parser.add_argument("--arm", default="as-is", choices=ARMS, help="The rule for a move.")
    parser.add_argument("--json", action="store_true", help="Print every trial's row too.")
    parser.add_argument(
        "--summary", type=Path, help="Write each scene's simulate summary (JSON lines) here."
    )
    parser.add_argument("--compare", nargs=2, type=Path, metavar=("BEFORE", "AFTER"))
    args = parser.parse_args()
    if args.compare:
        before, after = (
            [json.loads(line) for line in p.read_text().splitlines() if line.startswith("{")]
            for p in args.compare
        )
        compare(before, after)
        return
    if not args.scenes:
        parser.error("give scene files, or --compare BEFORE AFTER")
    rows: list[dict] = []
    for path in args.scenes:
        summary, mine = run(path, args.trials, args.seed, args.max_questions, args.arm)
        rows.extend(mine)
        if args.summary:
            with args.summary.open("a") as fh:
                fh.write(json.dumps(summary) + "\n")
        if args.json:
            for row in mine:
                print(json.dumps(row), flush=True)
    if not args.json:
        report(rows)
    else:
        print("# " + " ".join(sys.argv), flush=True)


if __name__ == "__main__":
    main()

"""What a move of the learned weights costs on the incremental path, and what it does to
owner accuracy and ARI.

Runs the sessions of ``actowl simulate FILE --preset recommended --max-questions Q --trials T``
(the same trial seeds, the same summary) on each scene file given, and prints per scene the
mean ± standard error over the trials of the owner accuracy after the last question, the mean
over questions 1..Q of the accuracy and of the ARI, the CPU seconds of a trial, and how many
answers moved the weights and how many of those rebuilt the particles from every object
(on the incremental path, above ``update.MOVE_REBUILD_MAX_OBJECTS`` = 200 objects, every
move reweights the particles to the new weights' target, ``filter.retarget``, and puts the
unanswered objects back around the answers, ``rejuvenation.reinsert``; none rebuilds).
``--arm`` runs another rule for the moves of the incremental path instead of the code's:

- ``rebuild``: every move rebuilds the particles from every observation with the new weights
  (the rule up to 2 000 objects before ``reinsert``);
- ``reweight``: every move reweights the particles (the rule beyond the limit, everywhere);
- ``reweight-ess``: a move reweights the particles while their ESS stays ≥ R/2 and rebuilds
  them otherwise;
- ``gibbs``: a move reweights the particles, then one Gibbs sweep over every object (in
  UPDATE-MODEL's order) re-places them under the new weights;
- ``temper``: a move goes only as far as the particles carry it: the largest fraction
  1, 1/2, 1/4 or 1/8 of the way to the new weights whose reweighted particles keep ESS ≥ R/2
  (none: the weights stay);
- ``sweep:B[:S]``: a move reweights the particles, then S (default 1) vectorised sweeps re-place
  every unanswered object's concept in B batches (``rejuvenation.sweep_concepts``);
- ``reinsert:B``: a move reweights the particles, then takes every unanswered object out and
  puts it back in batches of 1, 2, 4, … up to 1/B of them (``rejuvenation.reinsert``).

With ``--json`` every trial's row too; ``--compare A B`` reads two such outputs (two arms, or
the code before and after) and prints the differences, paired by scene and trial.

    actowl generate home0.yaml --owners 20 --objects 1000 --seed 0
    python benchmarks/bench_weight_move.py home0.yaml --trials 30 --json --arm rebuild > rebuild.jsonl
    python benchmarks/bench_weight_move.py home0.yaml --trials 30 --json > reinsert.jsonl
    python benchmarks/bench_weight_move.py --compare rebuild.jsonl reinsert.jsonl

(``PYTHONPATH=/path/to/the/code/before/src`` runs the code before a change the same way.)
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
ARMS = ("as-is", "rebuild", "reweight", "reweight-ess", "gibbs", "temper")


@contextmanager
def arm(name: str):
    """The rule of one arm for a move of the weights on the incremental path."""
    from actowl.engine import update as up

    if name == "as-is":
        yield
        return
    import numpy as np

    from actowl.core import filter as pf
    from actowl.core.streams import Stream, generator

    move = up.move_weights

    def reweight(work, before, particles, obs):
        rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
        moved, info = pf.retarget(rng, before, work.spec, particles)
        if name == "reweight-ess" and info.ess < 0.5 * particles.n_particles:
            return up._rebuild(work, obs)[0]
        return moved

    def rebuild(work, before, particles, obs):
        return up._rebuild(work, obs)[0]

    def gibbs(work, before, particles, obs):
        rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
        moved, _ = pf.retarget(rng, before, work.spec, particles)
        order = work.record.order(work.model.n_objects)
        return pf.gibbs_sweep(rng, work.spec, moved, obs, order)

    def temper(work, before, particles, obs):
        rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
        old = np.concatenate([[before.w_position], before.block_weights])
        new, t = work.weights, 1.0
        while t >= 1.0 / 8:
            weights = old + t * (new - old)
            spec = up._with_weights(work.model.spec, weights)
            moved, info = pf.retarget(rng, before, spec, particles)
            if info.ess >= 0.5 * particles.n_particles:
                work.weights, work.spec = weights, spec
                return moved
            t /= 2
        work.weights, work.spec = old, before
        return particles

    def sweep(work, before, particles, obs):
        from actowl.core.rejuvenation import sweep_concepts, sweepable

        rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
        moved, _ = pf.retarget(rng, before, work.spec, particles)
        idx = rng.permutation(sweepable(work.spec, obs, moved))
        parts = name.split(":")
        size = max(1, -(-idx.size // int(parts[1])))
        for _ in range(int(parts[2]) if len(parts) > 2 else 1):
            moved = sweep_concepts(rng, work.spec, moved, obs, idx, size)
        return moved

    def reinserted(work, before, particles, obs):
        from actowl.core.rejuvenation import reinsert, sweepable

        rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
        moved, _ = pf.retarget(rng, before, work.spec, particles)
        idx = sweepable(work.spec, obs, moved)
        largest = max(1, -(-idx.size // int(name.split(":")[1])))
        return reinsert(rng, work.spec, moved, obs, idx, largest)

    rules = {"rebuild": rebuild, "gibbs": gibbs, "temper": temper}
    if name.startswith("sweep:"):
        up.move_weights = sweep
    elif name.startswith("reinsert:"):
        up.move_weights = reinserted
    else:
        up.move_weights = rules.get(name, reweight)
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
    parser.add_argument(
        "--arm",
        default="as-is",
        help="The rule for a move: " + ", ".join(ARMS) + ", sweep:B[:S] or reinsert:B.",
    )
    parser.add_argument("--json", action="store_true", help="Print every trial's row too.")
    parser.add_argument(
        "--summary", type=Path, help="Write each scene's simulate summary (JSON lines) here."
    )
    parser.add_argument("--compare", nargs=2, type=Path, metavar=("BEFORE", "AFTER"))
    args = parser.parse_args()
    counts = args.arm.split(":")[1:]
    if args.arm not in ARMS and not (
        args.arm.split(":")[0] in ("sweep", "reinsert")
        and 0 < len(counts) <= (2 if args.arm.startswith("sweep:") else 1)
        and all(c.isdigit() and int(c) > 0 for c in counts)
    ):
        parser.error(
            f"--arm: {args.arm!r} is not one of {', '.join(ARMS)}, sweep:B[:S], reinsert:B"
        )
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

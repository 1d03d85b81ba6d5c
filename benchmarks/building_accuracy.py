"""Accuracy after K questions on generated households: the code as it is against the code
before the large-scene changes of docs/method.md ("Every setting at the paper's size, and a
building").

Two arms, paired on the same households and seeds, both with the recommended settings:

- ``every-answer``: the weights (``weights="auto"``) re-fitted after every answer on the
  incremental path too, and each object's answer predictive computed on its own (the code
  before);
- ``kinds-only``: the weights re-fitted after every answer, alike objects sharing one
  predictive (the two changes apart);
- ``as-is``: the code as it is — on the incremental path the weights are re-fitted after an
  answer naming an owner another answer names (``learner.relearn_due``), and objects alike
  in every particle share one predictive (``predictive.distinct_objects``).

Printed per arm: the owner accuracy after each K of ``--at`` (mean ± standard error over
the households), how many answers moved the weights, and the CPU seconds of a trial; then the
paired difference (as-is − every-answer) with its standard error.

    python benchmarks/building_accuracy.py --objects 1000 --owners 50 --households 8 --questions 40
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from contextlib import contextmanager

import numpy as np

from actowl.core import predictive
from actowl.engine import learner as learner_module
from actowl.engine.settings import PRESETS
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

ARMS = ("every-answer", "kinds-only", "as-is")


@contextmanager
def arm(name: str):
    """The code of one arm (``every-answer`` puts back the former rules for the block)."""
    due, distinct = learner_module.relearn_due, predictive.distinct_objects
    if name in ("every-answer", "kinds-only"):
        learner_module.relearn_due = lambda answers, n: True
    if name == "every-answer":
        predictive.distinct_objects = lambda *args: None
    try:
        yield
    finally:
        learner_module.relearn_due, predictive.distinct_objects = due, distinct


@contextmanager
def counting_moves():
    """Counts the re-fits that moved the weights (``Learner._relearn`` returning True)."""
    moves = [0]
    relearn = learner_module.Learner._relearn

    def counted(self, state, obs):
        moved = relearn(self, state, obs)
        moves[0] += bool(moved)
        return moved

    learner_module.Learner._relearn = counted  # type: ignore[method-assign]
    try:
        yield moves
    finally:
        learner_module.Learner._relearn = relearn  # type: ignore[method-assign]


def trial(objects: int, owners: int, household: int, seed: int, questions: int, at: list[int]):
    scene = load_scene(generate_scene("household", owners=owners, objects=objects, seed=household))
    with counting_moves() as moves:
        t0 = time.process_time()
        steps = run_trial(
            scene,
            "actowl",
            seed,
            PRESETS["recommended"],
            max_questions=questions,
            priors=class_priors(scene),
        ).steps
        cpu = time.process_time() - t0
    by_asked = {s.asked: s.accuracy for s in steps}
    return {
        "accuracy": {k: by_asked[k] for k in at if k in by_asked},
        "moves": moves[0],
        "cpu_s": cpu,
        "asked": [s.object_id for s in steps if s.step >= 1],
    }


def mean_se(values: list[float]) -> tuple[float, float]:
    m = statistics.fmean(values)
    se = statistics.stdev(values) / np.sqrt(len(values)) if len(values) > 1 else float("nan")
    return m, se


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=1000)
    parser.add_argument("--owners", type=int, default=50)
    parser.add_argument("--households", type=int, default=8, help="Generated households (seeds).")
    parser.add_argument("--questions", type=int, default=40)
    parser.add_argument("--at", default="10,20,40", help="K: accuracy after K questions.")
    parser.add_argument("--first", type=int, default=0, help="The first household's seed.")
    parser.add_argument("--arms", default=",".join(ARMS), help=f"Some of {', '.join(ARMS)}.")
    parser.add_argument("--json", action="store_true", help="Print every trial's JSON too.")
    args = parser.parse_args()
    at = [int(k) for k in args.at.split(",")]
    arms = args.arms.split(",")
    if not set(arms) <= set(ARMS):
        parser.error(f"--arms: each of {', '.join(ARMS)}")
    seeds = trial_seeds(0, args.first + args.households)[args.first :]
    rows: dict[str, list[dict]] = {a: [] for a in arms}
    for h, seed in enumerate(seeds, start=args.first):
        for name in arms:
            with arm(name):
                row = trial(args.objects, args.owners, h, seed, args.questions, at)
            rows[name].append(row)
            if args.json:
                print(json.dumps({"arm": name, "household": h, **row}), flush=True)
    print(
        f"{args.households} generated households of {args.objects} objects and {args.owners} "
        f"owners, recommended settings, {args.questions} questions, mean ± standard error"
    )
    print(
        f"{'arm':<14} "
        + " ".join(f"{'acc@' + str(k):>15}" for k in at)
        + f" {'weights moved':>14} {'CPU s/trial':>12}"
    )
    for name in arms:
        cells = [mean_se([r["accuracy"][k] for r in rows[name]]) for k in at]
        moves = mean_se([r["moves"] for r in rows[name]])
        cpu = statistics.fmean(r["cpu_s"] for r in rows[name])
        print(
            f"{name:<14} "
            + " ".join(f"{m:7.3f} ± {se:5.3f}" for m, se in cells)
            + f" {moves[0]:8.1f} ± {moves[1]:3.1f} {cpu:12.1f}"
        )
    if "every-answer" not in rows:
        return
    for name in (a for a in arms if a != "every-answer"):
        pairs = list(zip(rows["every-answer"], rows[name], strict=True))
        diffs = [mean_se([b["accuracy"][k] - a["accuracy"][k] for a, b in pairs]) for k in at]
        print(f"{name + ' − every':<14} " + " ".join(f"{m:+7.3f} ± {se:5.3f}" for m, se in diffs))
        same = sum(a["asked"] == b["asked"] for a, b in pairs)
        print(f"  households where {name} asked every-answer's questions: {same} of {len(pairs)}")


if __name__ == "__main__":
    main()

"""One trial of the benchmark, step by step: which object is asked, the answer, accuracy, ARI.

Run:  python benchmarks/trace_trial.py SCENE [--trial 0] [--steps 8] [--selector S]
          [--weights auto] [--elimination 3] [--calibration deviation]

SCENE is a benchmark scene key (e.g. ``household-weak-b``; ``actowl benchmark``'s report lists
them); the trial seed is the benchmark's, so the steps are the ones its report counts.
"""

from __future__ import annotations

import argparse

from actowl.engine.learner import LearnerConfig
from actowl.experiments import benchmark as B
from actowl.experiments.simulation import class_priors, run_trial
from actowl.scenes.scene import load_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--trial", type=int, default=0)
    parser.add_argument("--steps", type=int, default=8)
    parser.add_argument("--selector", default="paper-ig")
    parser.add_argument("--weights", default=None)
    parser.add_argument("--elimination", type=float, default=None)
    parser.add_argument("--calibration", default="none")
    args = parser.parse_args()
    specs = {s.key: s for s in B.suite()}
    if args.scene not in specs:
        parser.error(f"unknown scene {args.scene!r} (expected one of {', '.join(specs)})")
    spec = specs[args.scene]
    seed = B.scene_trial_seeds(0, spec.index, spec.trials)[args.trial]
    config = LearnerConfig(
        selector=args.selector,
        weights=args.weights,
        elimination=args.elimination,
        calibration=args.calibration,
    )
    scene = load_scene(spec.data())
    result = run_trial(scene, "actowl", seed, config, priors=class_priors(scene))
    print(f"{'step':>4} {'object':<20} {'answer':<10} {'accuracy':>8} {'ARI':>6}")
    for s in result.steps[: args.steps + 2]:
        print(f"{s.step:>4} {s.object_id or '-':<20} {s.answer or '-':<10} "
              f"{s.accuracy:8.2f} {s.ari:6.2f}")  # fmt: skip


if __name__ == "__main__":
    main()

"""Calibration of the read-out on the three experiment scenes.

Run:  python benchmarks/calibration_experiments.py [--trials 3]

For each configuration, pools the most probable owner and its probability at every step
t >= 0 of every trial, and prints the expected calibration error (the library's 10 equal-width bins) per
scene and pooled, twice: over every object (answered ones included) and over the objects not
asked yet (the hard pre-classification's Shared objects left out: they are never asked).
"""

from __future__ import annotations

import argparse

from rejuvenation_calibration import ece

from actowl.engine.learner import LearnerConfig
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

CONFIGS = {
    "paper": LearnerConfig(),
    "paper+deviation": LearnerConfig(calibration="deviation"),
    "soft+auto": LearnerConfig(sharedness="soft", weights="auto"),
    "soft+auto+deviation": LearnerConfig(
        sharedness="soft", weights="auto", calibration="deviation"
    ),
}
SCENES = ("exp1-small-house", "exp2-small-house", "exp3-laboratory")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=3)
    args = parser.parse_args()
    print(f"{'configuration':<22} {'scene':<18} {'ECE all':>8} {'ECE unasked':>12}")
    for label, config in CONFIGS.items():
        pooled: dict[str, tuple[list[float], list[bool]]] = {"all": ([], []), "open": ([], [])}
        for name in SCENES:
            scene = load_scene(bundled_scene_path(name))
            priors = class_priors(scene)
            hard = {o.id for o in scene.objects if priors.get(o.class_, 1.0) < 0.5}
            excluded = hard if config.sharedness == "hard" else set()
            mine: dict[str, tuple[list[float], list[bool]]] = {"all": ([], []), "open": ([], [])}
            for seed in trial_seeds(0, args.trials):
                result = run_trial(
                    scene, "actowl", seed, config, priors=priors, record_beliefs=True
                )
                asked: set[str] = set()
                for step in result.steps:
                    if step.object_id:
                        asked.add(step.object_id)
                    if step.step < 0 or step.beliefs is None:
                        continue
                    for obj, _owner, p, right in step.beliefs:
                        keys = ["all"] if obj in asked or obj in excluded else ["all", "open"]
                        for key in keys:
                            mine[key][0].append(p)
                            mine[key][1].append(right)
            for key in mine:
                pooled[key][0].extend(mine[key][0])
                pooled[key][1].extend(mine[key][1])
            print(f"{label:<22} {name:<18} {ece(*mine['all']):8.3f} {ece(*mine['open']):12.3f}")
        print(f"{label:<22} {'pooled':<18} {ece(*pooled['all']):8.3f} {ece(*pooled['open']):12.3f}")


if __name__ == "__main__":
    main()

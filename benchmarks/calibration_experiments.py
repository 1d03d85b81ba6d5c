"""Calibration of the read-out on the three experiment scenes.

Run:  python benchmarks/calibration_experiments.py [--trials 3]

For the paper's settings and for ``sharedness="soft", weights="auto"``, pools every object's
most probable owner and its probability at every step t >= 0 of every trial, and prints the
expected calibration error (10 equal-width bins) per scene and pooled.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from actowl.learner import LearnerConfig
from actowl.scene import load_scene
from actowl.scenes import bundled_scene_path
from actowl.simulation import class_priors, run_trial, trial_seeds

sys.path.insert(0, str(Path(__file__).parent))
from rejuvenation_calibration import ece

CONFIGS = {"paper": LearnerConfig(), "soft+auto": LearnerConfig(sharedness="soft", weights="auto")}
SCENES = ("exp1-small-house", "exp2-small-house", "exp3-laboratory")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=3)
    args = parser.parse_args()
    for label, config in CONFIGS.items():
        pooled_p: list[float] = []
        pooled_ok: list[bool] = []
        for name in SCENES:
            scene = load_scene(bundled_scene_path(name))
            priors = class_priors(scene)
            ps: list[float] = []
            ok: list[bool] = []
            for seed in trial_seeds(0, args.trials):
                result = run_trial(
                    scene, "actowl", seed, config, priors=priors, record_beliefs=True
                )
                for step in result.steps:
                    if step.step < 0 or step.beliefs is None:
                        continue
                    for _object, _owner, p, right in step.beliefs:
                        ps.append(p)
                        ok.append(right)
            print(f"{label:<10} {name:<18} ECE {ece(ps, ok):.3f}")
            pooled_p += ps
            pooled_ok += ok
        print(f"{label:<10} {'pooled':<18} ECE {ece(pooled_p, pooled_ok):.3f}")


if __name__ == "__main__":
    main()

"""Does a Gibbs sweep after each update (rejuvenation) make the read-out better calibrated?

Run:  python benchmarks/rejuvenation_calibration.py

Four generated scenes (households and laboratories, 4-8 owners, 30-60 objects, weak to no
colour preference), 2 trials each, learned weights, with and without one Gibbs sweep over
(C, i) after every UPDATE-MODEL. Prints the expected calibration error of the beliefs about
objects not asked yet (the library's 10 bins, every step t >= 0) and the mean questions to owner accuracy 0.9.
"""

from __future__ import annotations

import numpy as np
from joblib import Parallel, delayed

from actowl.engine.learner import LearnerConfig
from actowl.experiments.benchmark import (
    calibration_counts,
    expected_calibration_error,
    questions_to_accuracy,
)
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

SCENES = [
    ("household", 4, 30, 0.5, 1),
    ("household", 6, 50, 0.8, 2),
    ("laboratory", 5, 40, 0.5, 3),
    ("laboratory", 8, 60, 0.2, 4),
]
CONFIGS = {
    "auto": LearnerConfig(weights="auto"),
    "auto+rejuvenation": LearnerConfig(weights="auto", rejuvenation=1),
}


def ece(probabilities: list[float], right: list[bool]) -> float:
    """The library's ECE (10 equal-width bins [b/10, (b+1)/10), the last one closed)."""
    value = expected_calibration_error(calibration_counts(zip(probabilities, right)))
    return float("nan") if value is None else value


def one(spec: tuple, name: str, seed: int) -> tuple[str, list[float], list[bool], int]:
    kind, owners, objects, colour, scene_seed = spec
    scene = load_scene(
        generate_scene(kind, owners=owners, objects=objects, seed=scene_seed, color_strength=colour)
    )
    result = run_trial(
        scene, "actowl", seed, CONFIGS[name], priors=class_priors(scene), record_beliefs=True
    )
    asked: set[str] = set()
    probabilities: list[float] = []
    right: list[bool] = []
    for step in result.steps:
        if step.object_id:
            asked.add(step.object_id)
        if step.step < 0 or step.beliefs is None:
            continue
        for object_id, _owner, p, ok in step.beliefs:
            if object_id not in asked:
                probabilities.append(p)
                right.append(ok)
    to_09 = questions_to_accuracy(result.steps, 0.9)
    return name, probabilities, right, result.steps[-1].asked if to_09 is None else to_09


def main() -> None:
    jobs = [(spec, name, seed) for spec in SCENES for name in CONFIGS for seed in trial_seeds(1, 2)]
    results = Parallel(n_jobs=2)(delayed(one)(*job) for job in jobs)
    for name in CONFIGS:
        mine = [r for r in results if r[0] == name]
        probabilities = [p for r in mine for p in r[1]]
        right = [ok for r in mine for ok in r[2]]
        questions = np.mean([r[3] for r in mine])
        print(
            f"{name:<20} ECE of unasked objects {ece(probabilities, right):.3f}   "
            f"questions to accuracy 0.9 {questions:.1f}"
        )


if __name__ == "__main__":
    main()

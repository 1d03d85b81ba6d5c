"""Learned modality weights against hand-set ones on the three experiment scenes.

Run:  python benchmarks/weights_study.py [--trials 10] [--out FILE]

For each experiment scene, the paper's method (pre-classification, then the paper's IG) with
the scene's hand-set weights (the paper's; Exp 3 sets attribute 0.1), with each of the paper's
ablations (colour only, position only, attribute only: hand-picked feature sets), and with
``--weights auto`` (position and per-block attribute weights learned from the answers,
starting from the paper's). The table gives the mean ARI over the steps 1..T, the ARI and the
owner accuracy after U questions (U = owners), and the questions to owner accuracy 0.9, as
means over the trials (paired seeds).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from _table import emit

from actowl.engine.learner import LearnerConfig
from actowl.experiments.benchmark import questions_to_accuracy
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

SCENES = ("exp1-small-house", "exp2-small-house", "exp3-laboratory")
CONFIGS = {
    "hand-set (scene)": LearnerConfig(),
    "colour only": LearnerConfig(ablation="color-only"),
    "position only": LearnerConfig(ablation="position-only"),
    "attribute only": LearnerConfig(ablation="attribute-only"),
    "auto": LearnerConfig(weights="auto"),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--out", type=Path, default=None, help="Also write the table here.")
    args = parser.parse_args()
    lines = [
        f"{args.trials} trials per cell, paired seeds",
        f"{'scene':<18} {'weights':<17} {'mean ARI':>9} {'ARI@U':>6} {'acc@U':>6} {'q->0.9':>7}",
    ]
    for name in SCENES:
        scene = load_scene(bundled_scene_path(name))
        priors = class_priors(scene)
        U = len(scene.owners)
        for label, config in CONFIGS.items():
            mean_ari, ari_u, acc_u, q09 = [], [], [], []
            for seed in trial_seeds(0, args.trials):
                steps = run_trial(scene, "actowl", seed, config, priors=priors).steps
                asked = [s for s in steps if s.step >= 1]
                mean_ari.append(np.mean([s.ari for s in asked]))
                at_u = next((s for s in steps if s.asked >= U), steps[-1])
                ari_u.append(at_u.ari)
                acc_u.append(at_u.accuracy)
                q = questions_to_accuracy(steps, 0.9)
                q09.append(steps[-1].asked if q is None else q)
            lines.append(
                f"{name:<18} {label:<17} {np.mean(mean_ari):9.3f} {np.mean(ari_u):6.3f} "
                f"{np.mean(acc_u):6.3f} {np.mean(q09):7.1f}"
            )
    emit(lines, args.out)


if __name__ == "__main__":
    main()

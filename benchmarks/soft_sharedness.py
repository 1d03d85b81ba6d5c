"""Soft shared/owned priors against the paper's hard filter and against asking everything.

Run:  python benchmarks/soft_sharedness.py [--trials 20]

Prints mean ARI per step (20 trials, the experiments' paired seeds) on Experiments 1 and 2 for
the paper's ``actowl`` (hard pre-classification), ``no-llm`` (no pre-classification) and
``actowl`` with ``sharedness="soft"`` (alone, and with ``weights="auto"``), all with the
paper's IG selector and the other defaults, and checks the targets: on Exp 2 soft ≥ no-llm at every step from step 3; on Exp 1
soft ≥ actowl at every step. A variant that has run out of candidates keeps its last value.
"""

from __future__ import annotations

import argparse

import numpy as np

from actowl.engine.learner import LearnerConfig
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene


def curve(scene, method, config, seeds, priors):
    runs = [
        [s.ari for s in run_trial(scene, method, seed, config, priors=priors).steps]
        for seed in seeds
    ]
    T = max(len(r) for r in runs)
    return np.array([r + [r[-1]] * (T - len(r)) for r in runs]).mean(axis=0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    seeds = trial_seeds(args.seed, args.trials)
    for name, baseline in (("exp1-small-house", "actowl"), ("exp2-small-house", "no-llm")):
        scene = load_scene(bundled_scene_path(name))
        priors = class_priors(scene)
        curves = {
            "actowl (hard)": curve(scene, "actowl", LearnerConfig(), seeds, priors),
            "no-llm": curve(scene, "no-llm", LearnerConfig(), seeds, priors),
            "soft": curve(scene, "actowl", LearnerConfig(sharedness="soft"), seeds, priors),
            "soft+auto": curve(
                scene, "actowl", LearnerConfig(sharedness="soft", weights="auto"), seeds, priors
            ),
        }
        T = max(len(c) for c in curves.values())
        padded = {k: np.concatenate([c, np.full(T - len(c), c[-1])]) for k, c in curves.items()}
        print(f"\n{name}: mean ARI per step ({args.trials} trials)")
        print("step  " + "  ".join(f"{k:>14}" for k in padded))
        for j in range(T):
            print(f"{j - 1:>4}  " + "  ".join(f"{padded[k][j]:14.3f}" for k in padded))
        base = padded["actowl (hard)" if baseline == "actowl" else "no-llm"]
        start = 3 if baseline == "no-llm" else 1
        for variant in ("soft", "soft+auto"):
            ok = np.all(padded[variant][start + 1 :] >= base[start + 1 :] - 1e-12)
            worst = np.min(padded[variant][start + 1 :] - base[start + 1 :])
            print(
                f"target {variant} >= {baseline} at every step from step {start}: "
                f"{'met' if ok else 'NOT met'} (worst difference {worst:+.3f})"
            )


if __name__ == "__main__":
    main()

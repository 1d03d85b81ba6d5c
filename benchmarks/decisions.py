"""Measurements behind the decisions in docs/method.md.

Run:  python benchmarks/decisions.py [--trials 10]

For each bundled experiment scene and the ``actowl`` method, compares
- the ARI point estimate: the particle with the highest joint probability vs the highest
  importance weight;
- UPDATE-MODEL: rebuilding from every observation vs absorbing each answer incrementally;
- rejuvenation: 0 vs 1 Gibbs sweep after each rebuild;
printing the mean ARI and owner accuracy over steps 1..T (T = questions until no candidate
is left), the ARI after U questions (U = owners), and the wall time per trial.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from actowl.engine.learner import LearnerConfig
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

VARIANTS = {
    "paper defaults (joint MAP, rebuild)": {},
    "MAP by importance weight": {"map_rule": "weight"},
    "incremental UPDATE-MODEL": {"update": "incremental"},
    "rebuild + 1 Gibbs sweep": {"rejuvenation": 1},
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    print(
        f"{'scene':<18} {'variant':<38} {'ARI 1..T':>9} {'acc 1..T':>9} {'ARI@U':>7} {'s/trial':>8}"
    )
    for name in ("exp1-small-house", "exp2-small-house", "exp3-laboratory"):
        scene = load_scene(bundled_scene_path(name))
        priors = class_priors(scene)
        u = len(scene.owners)
        for label, change in VARIANTS.items():
            config = LearnerConfig(**change)
            aris, accs, at_u, times = [], [], [], []
            for seed in trial_seeds(args.seed, args.trials):
                t0 = time.perf_counter()
                result = run_trial(scene, "actowl", seed, config, priors=priors)
                times.append(time.perf_counter() - t0)
                steps = [s for s in result.steps if s.step >= 1]
                aris.append(np.mean([s.ari for s in steps]))
                accs.append(np.mean([s.accuracy for s in steps]))
                at_u.append(steps[min(u, len(steps)) - 1].ari)
            print(
                f"{name:<18} {label:<38} {np.mean(aris):9.3f} {np.mean(accs):9.3f} "
                f"{np.mean(at_u):7.3f} {np.mean(times):8.2f}"
            )


if __name__ == "__main__":
    main()

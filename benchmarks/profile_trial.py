"""Where an Experiment 3 trial spends its time: the share of the rebuilds, the per-step read-out
and the question selection in the CPU time of ``run_trial`` under cProfile.

Run:  python benchmarks/profile_trial.py [--trials 3] [--scene exp3-laboratory]

Prints the CPU seconds per trial (inflated by the profiler) and each part's share of it.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time

from actowl.experiments.simulation import class_priors, run_trial
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

#: part -> (file suffix, function) whose cumulative time is that part's
PARTS = {
    "rebuilds (Learner._rebuild)": ("engine/learner.py", "_rebuild"),
    "read-out after each step (owner_marginals)": ("core/predictive.py", "owner_marginals"),
    "question selection (Learner.ask)": ("engine/learner.py", "ask"),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=3)
    parser.add_argument("--scene", default="exp3-laboratory")
    args = parser.parse_args()
    scene = load_scene(bundled_scene_path(args.scene))
    priors = class_priors(scene)
    run_trial(scene, "actowl", 0, priors=priors)  # warm-up
    profile = cProfile.Profile()
    c0 = time.process_time()
    profile.enable()
    for seed in range(1, args.trials + 1):
        run_trial(scene, "actowl", seed, priors=priors)
    profile.disable()
    cpu = time.process_time() - c0
    stats = pstats.Stats(profile).stats  # type: ignore[attr-defined]
    total = sum(v[3] for (f, _, name), v in stats.items() if name == "run_trial")
    print(
        f"{args.scene}, method actowl, {args.trials} trials: {cpu / args.trials:.2f} CPU-s a trial (profiled)"
    )
    for label, (suffix, func) in PARTS.items():
        part = sum(v[3] for (f, _, name), v in stats.items() if name == func and f.endswith(suffix))
        print(f"  {label:<46} {100 * part / total:5.1f} %")


if __name__ == "__main__":
    main()

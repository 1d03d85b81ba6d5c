"""Does observed use (who was seen using what) cut the questions needed?

Run:  python benchmarks/observed_use.py [--scenes 6] [--trials 3] [--out docs/results/use]

Generated households (5 owners, 40 objects, weak colour preference) get sightings: every
object is seen used twice; an owned object by its owner with probability 1 − noise, else by
someone else; a shared object by anyone. For usage noise 0.3 and 0.5 the same trials run
with and without the sightings (``LearnerConfig(use_observations=...)``) and the table gives
the questions needed to reach owner accuracy 0.9 (mean over trials; trials that never reach
it count as every question) and the mean accuracy over the first U questions.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from actowl.engine.learner import LearnerConfig
from actowl.experiments.benchmark import questions_to_accuracy
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene


def with_sightings(data: dict, noise: float, seed: int, per_object: int = 2) -> dict:
    rng = np.random.default_rng(seed)
    owners = list(data["owners"])
    out = {**data, "objects": []}
    for obj in data["objects"]:
        seen = []
        for _ in range(per_object):
            owner = obj.get("owner")
            if owner in owners and rng.random() >= noise:
                seen.append(owner)
            else:
                seen.append(owners[int(rng.integers(len(owners)))])
        out["objects"].append({**obj, "seen": seen})
    return out


def questions_to(steps, threshold=0.9):
    """Questions to owner accuracy ``threshold``; a trial that never gets there counts all."""
    q = questions_to_accuracy(steps, threshold)
    return steps[-1].asked if q is None else q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=6)
    parser.add_argument("--trials", type=int, default=3)
    parser.add_argument("--out", default=None, help="write observed_use.png and table.md here")
    args = parser.parse_args()
    rows = []
    for noise in (0.3, 0.5):
        res = {True: [], False: []}
        early = {True: [], False: []}
        for k in range(args.scenes):
            data = generate_scene(
                "household", owners=5, objects=40, seed=100 + k, color_strength=0.5
            )
            scene = load_scene(with_sightings(data, noise, seed=200 + k))
            priors = class_priors(scene)
            for use in (True, False):
                config = LearnerConfig(use_observations=use)
                for seed in trial_seeds(k, args.trials):
                    steps = run_trial(scene, "actowl", seed, config, priors=priors).steps
                    res[use].append(questions_to(steps))
                    early[use].append(np.mean([s.accuracy for s in steps if 1 <= s.step <= 5]))
        rows.append(
            (
                noise,
                np.mean(res[True]),
                np.mean(res[False]),
                np.mean(early[True]),
                np.mean(early[False]),
            )
        )
    header = "| usage noise | questions to accuracy 0.9, with use | without | accuracy over steps 1-5, with use | without |"
    lines = [header, "|---|---|---|---|---|"]
    for noise, qa, qb, ea, eb in rows:
        lines.append(f"| {noise:.1f} | {qa:.1f} | {qb:.1f} | {ea:.3f} | {eb:.3f} |")
    table = "\n".join(lines)
    print(table)
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "table.md").write_text(table + "\n")
        fig, ax = plt.subplots(figsize=(5, 3.2), dpi=100)
        x = np.arange(len(rows))
        ax.bar(x - 0.2, [r[1] for r in rows], 0.4, label="with observed use")
        ax.bar(x + 0.2, [r[2] for r in rows], 0.4, label="without")
        ax.set_xticks(x, [f"usage noise {r[0]:.1f}" for r in rows])
        ax.set_ylabel("questions to owner accuracy 0.9")
        ax.legend()
        fig.tight_layout()
        fig.savefig(out / "observed_use.png")


if __name__ == "__main__":
    main()

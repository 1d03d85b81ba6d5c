"""Answers that are sometimes wrong: the trusting model against reliability-aware ones.

Run:  python benchmarks/reliability.py [--trials 5] [--wrong 0.1] [--out docs/results/reliability]

The simulated user names a wrong owner with probability ``--wrong``. Every variant may ask
(1 + 0.2) × the candidates (re-asks of contradicted objects and of "I don't know" come out
of those 20 % extra questions). Prints, per scene and variant, the owner accuracy when every
candidate has been asked once (step = number of candidates) and at the end of the budget;
with ``--out`` also writes accuracy-per-step curves (reliability.png) and table.md.
Scenes: the three experiment scenes and six generated ones (households and laboratories).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from joblib import Parallel, delayed

from actowl.engine.learner import Learner, LearnerConfig
from actowl.experiments.simulation import UserModel, class_priors, run_trial, trial_seeds
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

IMPROVED = {"sharedness": "soft", "weights": "auto"}
VARIANTS = {
    "trust (paper)": {},
    "fixed 0.9": {"reliability": "fixed"},
    "learn": {"reliability": "learn"},
    "trust + soft + auto": dict(IMPROVED),
    "learn + soft + auto": {"reliability": "learn", **IMPROVED},
}


def scenes():
    out = {
        name: load_scene(bundled_scene_path(name))
        for name in ("exp1-small-house", "exp2-small-house", "exp3-laboratory")
    }
    for k, (kind, owners, objects) in enumerate(
        [
            ("household", 3, 20),
            ("household", 4, 30),
            ("household", 5, 40),
            ("laboratory", 4, 30),
            ("laboratory", 6, 40),
            ("laboratory", 3, 24),
        ]
    ):
        data = generate_scene(kind, owners=owners, objects=objects, seed=300 + k)
        out[f"gen-{kind}-{owners}x{objects}"] = load_scene(data)
    return out


def one(scene, variant, seed, wrong):
    config = LearnerConfig(**VARIANTS[variant])
    priors = class_priors(scene)
    learner = Learner(scene, config, seed)
    learner.preclassify(priors)
    n_candidates = len(learner.candidates())
    result = run_trial(
        scene,
        "actowl",
        seed,
        config,
        priors=priors,
        reask_budget=0.2,
        user=UserModel(free_text=True, wrong_answer_rate=wrong),
    )
    return n_candidates, [s.accuracy for s in result.steps]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--wrong", type=float, default=0.1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    all_scenes = scenes()
    jobs = [
        (name, v, s) for name in all_scenes for v in VARIANTS for s in trial_seeds(0, args.trials)
    ]
    curves = Parallel(n_jobs=args.workers)(
        delayed(one)(all_scenes[n], v, s, args.wrong) for n, v, s in jobs
    )
    table: dict[str, dict[str, tuple[float, float]]] = {}
    per_curve: dict[tuple[str, str], list[list[float]]] = {}
    n_cand: dict[tuple[str, str], int] = {}
    for (name, v, _), (k, c) in zip(jobs, curves, strict=True):
        per_curve.setdefault((name, v), []).append(c)
        n_cand[(name, v)] = k
    lines = ["| scene | " + " | ".join(VARIANTS) + " |", "|---|" + "---|" * len(VARIANTS)]
    for name in all_scenes:
        cells = []
        for v in VARIANTS:
            cs = per_curve[(name, v)]
            T = max(len(c) for c in cs)
            padded = np.array([c + [c[-1]] * (T - len(c)) for c in cs])
            once = padded[:, min(T - 1, n_cand[(name, v)] + 1)].mean()  # index = step + 1
            end = padded[:, -1].mean()
            table.setdefault(name, {})[v] = (once, end)
            cells.append(f"{once:.3f} / {end:.3f}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    text = "\n".join(lines)
    print(
        f"owner accuracy with a wrong-owner rate of {args.wrong:.0%}: after every candidate once / at the end of the 20 % budget"
    )
    print(text)
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "table.md").write_text(text + "\n")
        names = list(all_scenes)[:3]
        fig, axes = plt.subplots(1, len(names), figsize=(4 * len(names), 3.2), dpi=100)
        for ax, name in zip(axes, names, strict=True):
            for v in VARIANTS:
                cs = per_curve[(name, v)]
                T = max(len(c) for c in cs)
                padded = np.array([c + [c[-1]] * (T - len(c)) for c in cs])
                ax.plot(np.arange(T) - 1, padded.mean(0), label=v)
            ax.set_title(name)
            ax.set_xlabel("step")
            ax.set_ylim(0, 1.02)
        axes[0].set_ylabel("owner accuracy")
        axes[-1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "reliability.png")


if __name__ == "__main__":
    main()

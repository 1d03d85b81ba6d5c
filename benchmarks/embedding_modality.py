"""Do visual embeddings cut the questions needed, and cost nothing when they carry no owner?

Run:  python benchmarks/embedding_modality.py [--scenes 8] [--trials 2] [--objects 60]

Generated households (4 owners, ``--objects`` objects, weak colour preference 0.5) are given
embeddings by ``generate_scene(embeddings=...)``: ``owner`` (each owner's style plus unit
noise, spread ``--signal``, 64 numbers) or ``noise`` (unit noise only). The same trials run
with the embeddings and with the embedding field removed (the model without the modality),
under the paper's settings (``paper``: every modality weight 1, the answers 5) and with the
weights learned from the answers (``auto``: ``Settings(weights="auto")``, the embedding weight
among them). The table gives the questions to owner
accuracy 0.9 (a trial that never reaches it counts every question it asked), mean ± standard
error over scenes × trials, and the mean paired difference with its standard error.
"""

from __future__ import annotations

import argparse

import numpy as np

from actowl.engine.settings import Settings
from actowl.experiments.benchmark import questions_to_accuracy
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

SETTINGS = {"paper": Settings(), "auto": Settings(weights="auto")}


def questions_to(steps, threshold=0.9):
    """Questions to owner accuracy ``threshold``; a trial that never gets there counts all."""
    q = questions_to_accuracy(steps, threshold)
    return steps[-1].asked if q is None else q


def without_embeddings(data: dict) -> dict:
    return {
        **data,
        "objects": [{k: v for k, v in o.items() if k != "embedding"} for o in data["objects"]],
    }


def mean_se(values) -> str:
    v = np.asarray(values, dtype=float)
    return f"{v.mean():.2f} ± {v.std(ddof=1) / np.sqrt(v.size):.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=8)
    parser.add_argument("--trials", type=int, default=2)
    parser.add_argument("--objects", type=int, default=60)
    parser.add_argument("--signal", type=float, default=0.5)
    parser.add_argument("--settings", default="paper,auto", help="paper and/or auto")
    args = parser.parse_args()
    print(
        f"households: 4 owners, {args.objects} objects, colour strength 0.5; embeddings of 64 "
        f"numbers; {args.scenes} scenes x {args.trials} trials per cell"
    )
    print()
    print(
        "| embeddings | settings | questions to accuracy 0.9, with embeddings | without | "
        "difference (with - without) | relative |"
    )
    print("|---|---|---|---|---|---|")
    for kind in ("owner", "noise"):
        for preset in args.settings.split(","):
            config = SETTINGS[preset]
            with_e, without = [], []
            for k in range(args.scenes):
                data = generate_scene(
                    "household",
                    owners=4,
                    objects=args.objects,
                    seed=300 + k,
                    color_strength=0.5,
                    embeddings=kind,
                    embedding_signal=args.signal if kind == "owner" else None,
                )
                scenes = load_scene(data), load_scene(without_embeddings(data))
                priors = class_priors(scenes[1])
                for seed in trial_seeds(k, args.trials):
                    for scene, out in zip(scenes, (with_e, without), strict=True):
                        steps = run_trial(scene, "actowl", seed, config, priors=priors).steps
                        out.append(questions_to(steps))
            diff = np.array(with_e, dtype=float) - np.array(without, dtype=float)
            rel = diff.mean() / np.mean(without)
            print(
                f"| {kind} | {preset} | {mean_se(with_e)} | {mean_se(without)} | "
                f"{mean_se(diff)} | {100 * rel:+.0f} % |",
                flush=True,
            )


if __name__ == "__main__":
    main()

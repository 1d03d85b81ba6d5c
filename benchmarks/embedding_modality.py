"""Do visual embeddings cut the questions needed, and cost nothing when they carry no owner?

Run:  python benchmarks/embedding_modality.py [--scenes 8] [--trials 2] [--owners 4,8]
          [--dims 16,64] [--signals 0.3,0.5,1.0] [--settings paper,auto,recommended]
          [--workers 2]

Generated households (``--owners`` owners, ``--objects`` objects, weak colour preference 0.5)
are given embeddings by ``generate_scene(embeddings=...)``: ``owner`` (each owner's style,
spread s = ``--signals``, plus unit noise, ``--dims`` numbers) or ``noise`` (unit noise only).
The same trials run with the embeddings and with the embedding field removed (the model
without the modality) under each of ``--settings``: ``paper`` (every modality weight 1, the
answers 5, the paper's IG), ``auto`` (``Settings(weights="auto")``: the weights, the
embedding weight among them, learned from the answers) and ``recommended`` (the preset ``ask``
and ``serve`` use: hybrid selector, learned weights, elimination, deviation calibration). Each
row gives the questions to owner accuracy 0.9 (a trial that never reaches it counts every
question it asked), mean ± standard error over scenes × trials, the mean paired difference
with its standard error, the relative difference, and the dimensions d the projection kept
(their mean over the scenes; ``--no-threshold``: the ablation that keeps min(4, rank)
directions whatever the noise, ``features.signal_rank`` replaced) and the mean seconds per trial with and without them (wall
time of each trial in its worker; with ``--workers`` > 1 or other load on the machine these
are slower than alone). The scene without embeddings is the same for every embedding
kind, dimension and signal, so its trials run once per owner count and settings.
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np
from joblib import Parallel, delayed

from actowl.core import features as feature_module
from actowl.core.features import build_features
from actowl.engine.settings import PRESETS, Settings
from actowl.experiments.benchmark import questions_to_accuracy
from actowl.experiments.simulation import class_priors, run_trial, trial_seeds
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

SETTINGS = {
    "paper": PRESETS["paper"],
    "auto": Settings(weights="auto"),
    "recommended": PRESETS["recommended"],
}
OBJECTS_SEED = 300
SIGNAL_RANK = feature_module.signal_rank


def every_direction(singular_values, shape) -> int:
    """The ablation ``--no-threshold``: every direction counts as signal (d = min(4, rank))."""
    return min(shape)


def questions_to(steps, threshold=0.9):
    """Questions to owner accuracy ``threshold``; a trial that never gets there counts all."""
    q = questions_to_accuracy(steps, threshold)
    return steps[-1].asked if q is None else q


def without_embeddings(data: dict) -> dict:
    return {
        **data,
        "objects": [{k: v for k, v in o.items() if k != "embedding"} for o in data["objects"]],
    }


def home(owners: int, objects: int, k: int, kind: str | None, dim: int, signal: float) -> dict:
    return generate_scene(
        "household",
        owners=owners,
        objects=objects,
        seed=OBJECTS_SEED + k,
        color_strength=0.5,
        embeddings=kind,
        embedding_dim=dim if kind else None,
        embedding_signal=signal if kind == "owner" else None,
    )


def trial(owners, objects, k, kind, dim, signal, preset, seed, threshold=True):
    """(questions to accuracy 0.9, the projection's d, seconds) of one trial."""
    feature_module.signal_rank = SIGNAL_RANK if threshold else every_direction
    data = home(owners, objects, k, kind, dim, signal)
    plain = load_scene(without_embeddings(data))
    scene = load_scene(data) if kind else plain
    features = build_features(scene)
    d = 0 if features.embeddings is None else features.embeddings.shape[1]
    start = time.perf_counter()
    steps = run_trial(scene, "actowl", seed, SETTINGS[preset], priors=class_priors(plain)).steps
    return questions_to(steps), d, time.perf_counter() - start


def mean_se(values) -> str:
    v = np.asarray(values, dtype=float)
    return f"{v.mean():.2f} ± {v.std(ddof=1) / np.sqrt(v.size):.2f}"


def numbers(text: str, kind=float) -> list:
    return [kind(t) for t in text.split(",") if t]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=8)
    parser.add_argument("--trials", type=int, default=2)
    parser.add_argument("--objects", type=int, default=60)
    parser.add_argument("--owners", default="4", help="owner counts, comma-separated")
    parser.add_argument("--dims", default="64", help="embedding dimensions, comma-separated")
    parser.add_argument("--signals", default="0.5", help="owner signals s, comma-separated")
    parser.add_argument("--settings", default="paper,auto,recommended")
    parser.add_argument("--kinds", default="owner,noise")
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument(
        "--no-threshold",
        action="store_true",
        help="ablation: keep min(4, rank) directions, noise or not (no signal_rank)",
    )
    args = parser.parse_args()
    owners_list, dims = numbers(args.owners, int), numbers(args.dims, int)
    signals, presets = numbers(args.signals), args.settings.split(",")
    for p in presets:
        if p not in SETTINGS:
            parser.error(f"--settings: {p!r} is not one of {', '.join(SETTINGS)}")
    cells = []  # (owners, dim, kind, signal)
    for owners, dim, kind in itertools.product(owners_list, dims, args.kinds.split(",")):
        for signal in signals if kind == "owner" else [0.0]:
            cells.append((owners, dim, kind, signal))
    tasks = {}
    for owners, preset, k in itertools.product(owners_list, presets, range(args.scenes)):
        for seed in trial_seeds(k, args.trials):
            tasks[(owners, 0, None, 0.0, preset, k, seed)] = None
            for o, dim, kind, signal in cells:
                if o == owners:
                    tasks[(owners, dim, kind, signal, preset, k, seed)] = None
    keys = list(tasks)
    run = Parallel(n_jobs=args.workers)(
        delayed(trial)(o, args.objects, k, kind, dim, s, preset, seed, not args.no_threshold)
        for o, dim, kind, s, preset, k, seed in keys
    )
    result = dict(zip(keys, run, strict=True))
    print(
        f"households: {args.objects} objects, colour strength 0.5; {args.scenes} scenes x "
        f"{args.trials} trials per row; questions to owner accuracy 0.9; directions kept: "
        + ("min(4, rank), noise or not" if args.no_threshold else "those above the noise, <= 4")
    )
    print()
    print(
        "| owners | dim | embeddings | settings | with embeddings | without | "
        "with - without (paired) | relative | d kept | s per trial, with / without |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (owners, dim, kind, signal), preset in itertools.product(cells, presets):
        with_e, without, ds, secs = [], [], [], [[], []]
        for k in range(args.scenes):
            for seed in trial_seeds(k, args.trials):
                q, d, t = result[(owners, dim, kind, signal, preset, k, seed)]
                q0, _, t0 = result[(owners, 0, None, 0.0, preset, k, seed)]
                with_e.append(q)
                without.append(q0)
                ds.append(d)
                secs[0].append(t)
                secs[1].append(t0)
        diff = np.array(with_e, dtype=float) - np.array(without, dtype=float)
        label = f"owner s={signal:g}" if kind == "owner" else "noise"
        print(
            f"| {owners} | {dim} | {label} | {preset} | {mean_se(with_e)} | {mean_se(without)} "
            f"| {mean_se(diff)} | {100 * diff.mean() / np.mean(without):+.0f} % "
            f"| {np.mean(ds):.1f} | {np.mean(secs[0]):.1f} / {np.mean(secs[1]):.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()

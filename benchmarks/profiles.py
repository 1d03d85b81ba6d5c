"""Owner profiles as a prior: questions to owner accuracy 0.9, ARI and subset accuracy, with
and without profiles, on generated households whose profiles are informative, uninformative
or misleading (docs/profiles.md).

Each household is ``actowl generate``'s (household, ``--owners``, ``--objects``, seed s)
with ``--profiles KIND``; the run without profiles is the same scene with its ``profiles``
removed (the same objects, places and colours). A simulated user answers from the ground
truth; every trial asks until no candidate is left, and records after each question the MAP
owner accuracy, the ARI and the subset accuracy. Printed per kind and settings: the mean
number of questions until accuracy first reaches 0.9 (a trial that never does counts all
its questions), and the mean ARI and subset accuracy over the first ``--budget`` questions.

    python benchmarks/profiles.py --seeds 6 --trials 1
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from actowl.engine.settings import PRESETS, replace
from actowl.experiments.simulation import run_trial, trial_seeds
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import scene_from_data


def questions_to(steps: list, target: float) -> int:
    """Questions asked when the accuracy first reached ``target`` (all asked when never)."""
    for s in steps:
        if s.step >= 0 and s.accuracy >= target:
            return s.asked
    return steps[-1].asked


def run(args: argparse.Namespace) -> dict:
    out: dict = {}
    settings = {
        "learned": PRESETS[args.preset],
        "fixed": replace(PRESETS[args.preset], weights=None),
    }
    for kind in args.kinds.split(","):
        rows: dict = {}
        for seed in range(args.seeds):
            data = generate_scene(
                "household",
                owners=args.owners,
                objects=args.objects,
                seed=seed,
                profiles=kind,
                profile_break=args.profile_break,
                color_strength=args.color_strength,
                inconsistency=args.inconsistency,
            )
            with_p = scene_from_data(data)
            without = scene_from_data({k: v for k, v in data.items() if k != "profiles"})
            for name, base in settings.items():
                for label, scene, cfg in (
                    ("without", without, base),
                    ("with", with_p, replace(base, profile_weight=args.weight)),
                ):
                    key = f"{name}/{label}"
                    for t_seed in trial_seeds(seed, args.trials):
                        res = run_trial(scene, "actowl", t_seed, cfg)
                        steps = [s for s in res.steps if s.step >= 0]
                        budget = [s for s in steps if s.asked <= args.budget]
                        r = rows.setdefault(key, {"q90": [], "ari": [], "subset": []})
                        r["q90"].append(questions_to(steps, 0.9))
                        r["ari"].append(float(np.mean([s.ari for s in budget])))
                        r["subset"].append(float(np.mean([s.set_accuracy for s in budget])))
        out[kind] = rows
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=6, help="households per kind")
    ap.add_argument("--trials", type=int, default=1, help="trials per household and setting")
    ap.add_argument("--owners", type=int, default=3)
    ap.add_argument("--objects", type=int, default=20)
    ap.add_argument("--profile-break", type=float, default=0.2)
    # homes where place and colour say less than in the paper's scenes: objects stray
    # from their owner's room and take their owner's colour only sometimes
    ap.add_argument("--color-strength", type=float, default=0.4)
    ap.add_argument("--inconsistency", type=float, default=0.5)
    ap.add_argument("--weight", type=float, default=None, help="profile_weight (default: preset)")
    ap.add_argument("--preset", default="recommended")
    ap.add_argument("--budget", type=int, default=8, help="questions the ARI/subset means cover")
    ap.add_argument("--kinds", default="informative,uninformative,misleading")
    ap.add_argument("--json", action="store_true", help="print the raw figures as JSON")
    args = ap.parse_args()
    if args.weight is None:
        args.weight = PRESETS[args.preset].profile_weight
    t0 = time.perf_counter()
    out = run(args)
    if args.json:
        print(json.dumps(out, indent=1))
    print(
        f"households: {args.seeds} per kind x {args.trials} trial(s); u{args.owners} "
        f"n{args.objects}; break {args.profile_break}; profile_weight {args.weight}; "
        f"preset {args.preset}; ARI/subset averaged over the first {args.budget} questions"
    )
    print("| kind | weights | questions to 0.9 without → with (change) | ARI without → with "
          "| subset acc. without → with |")  # fmt: skip
    print("|---|---|---|---|---|")
    for kind, rows in out.items():
        for name in ("learned", "fixed"):
            a, b = rows[f"{name}/without"], rows[f"{name}/with"]
            qa, qb = np.mean(a["q90"]), np.mean(b["q90"])
            diff = np.asarray(b["q90"]) - np.asarray(a["q90"])
            se = diff.std(ddof=1) / np.sqrt(diff.size) if diff.size > 1 else float("nan")
            print(
                f"| {kind} | {name} | {qa:.2f} → {qb:.2f} ({(qb - qa) / qa:+.0%}, "
                f"±{se:.2f} q) | {np.mean(a['ari']):.3f} → {np.mean(b['ari']):.3f} | "
                f"{np.mean(a['subset']):.3f} → {np.mean(b['subset']):.3f} |"
            )
    print(f"({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()

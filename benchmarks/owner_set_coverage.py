"""Coverage of the 90 % owner sets of ``actowl status`` on the benchmark's generated scenes.

For every scene of the benchmark suite (``actowl benchmark``'s scenes), a simulated session
answers from the ground truth; at several points of the session (after 0 %, 25 %, 50 % and
75 % of the questions a full session asks) every object not answered so far gets its owner
set (:func:`actowl.app.status.owner_set`: the smallest set of labels, in probability order,
holding ≥ 90 %). Coverage is how often the true owner is in the set; the mean set size says
how much the set narrows it down. A set that means what it says covers about 90 %.

    python benchmarks/owner_set_coverage.py                 # the whole suite (35 scenes)
    python benchmarks/owner_set_coverage.py --quick         # the benchmark's two quick scenes
    python benchmarks/owner_set_coverage.py --out docs/results/owner_sets.md
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from actowl.app.status import OWNER_SET_MASS, owner_set
from actowl.engine.learner import Learner
from actowl.experiments.benchmark import VARIANTS, _priors, _scene, scene_trial_seeds, suite

POINTS = (0.0, 0.25, 0.5, 0.75)


def session_sets(
    spec, variant: str, seed: int, particles: int
) -> dict[float, list[tuple[bool, int]]]:
    """(true owner in the set, set size) of every unanswered object at every point."""
    scene = _scene(spec)
    priors = dict(_priors(spec))
    truth = scene.ground_truth()
    learner = Learner(scene, VARIANTS[variant].learner_config(particles), seed)
    learner.preclassify(priors)
    planned = len(learner.candidates())
    stops = {p: math.floor(p * planned) for p in POINTS}
    out: dict[float, list[tuple[bool, int]]] = {}
    asked = 0
    while True:
        for p, k in stops.items():
            if k == asked and p not in out:
                answered = set(learner.answers)
                own = learner.ownership()
                out[p] = [
                    (truth[o] in (s := owner_set(own[o].probabilities, OWNER_SET_MASS)), len(s))
                    for o in scene.object_ids
                    if o in truth and o not in answered
                ]
        if len(out) == len(POINTS):
            return out
        q = learner.ask()
        if q is None:
            return out
        learner.tell(q.object_id, truth[q.object_id])
        asked += 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="the benchmark's two quick scenes")
    ap.add_argument("--variants", default="recommended,paper")
    ap.add_argument("--particles", type=int, default=100)
    ap.add_argument("--trials", type=int, default=1, help="trials per scene (benchmark seeds)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    from _table import emit

    specs = suite(quick=args.quick)
    t0 = time.perf_counter()
    lines = [
        f"# Owner-set coverage (mass {OWNER_SET_MASS:g}), {len(specs)} benchmark scenes, "
        f"{args.trials} trial(s) each, R = {args.particles}",
        "",
        "| settings | point of the session | objects | coverage | ± s.e. | mean set size |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for variant in args.variants.split(","):
        pooled: dict[float, list[tuple[bool, int]]] = {p: [] for p in POINTS}
        for spec in specs:
            for seed in scene_trial_seeds(args.seed, spec.index, args.trials):
                for p, rows in session_sets(spec, variant, seed, args.particles).items():
                    pooled[p].extend(rows)
        for p in POINTS:
            rows = pooled[p]
            if not rows:
                continue
            hit = np.array([r[0] for r in rows], dtype=float)
            se = math.sqrt(hit.mean() * (1 - hit.mean()) / len(hit))
            size = float(np.mean([r[1] for r in rows]))
            lines.append(
                f"| {variant} | {p:.0%} of the questions | {len(rows)} | {hit.mean():.3f} | "
                f"{se:.3f} | {size:.2f} |"
            )
    lines += ["", f"{time.perf_counter() - t0:.0f} s on this machine."]
    emit(lines, args.out)


if __name__ == "__main__":
    main()

"""Selectors and settings on the benchmark's small and medium scenes (one trial each).

Run:  python benchmarks/selector_study.py [--trials 1] [--workers 2] [--out FILE]

Each configuration runs the 32 small and medium scenes of ``actowl benchmark`` with the
benchmark's paired trial seeds, and the table gives what the benchmark reports: questions to
owner accuracy 0.9 (mean over scenes), the mean per-scene saving against the paper's settings,
the share of scenes where the τ = 0.9 stop has accuracy ≥ 0.9, and the ECE of the remaining
candidates. Besides the library's selectors it tries selectors that are not built in, registered
through :func:`actowl.policies.selection.register_selector` to show how the choices were
made: the total entropy of the answer predictive, and the hybrid selector with its
information term weighted 0.5 and 2 instead of 1.
"""

from __future__ import annotations

import argparse
import multiprocessing
from pathlib import Path

import numpy as np
from _table import emit

from actowl.experiments import benchmark as B
from actowl.policies.selection import Hybrid, SelectionContext, UtilitySelector, register_selector


class PredictiveEntropy(UtilitySelector):
    """The total entropy of the answer predictive, H(p̄(w_a)) (not a library selector)."""

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        mix = np.einsum("r,raw->aw", context.weights, context.pred)
        return -np.sum(mix * np.log(np.maximum(mix, 1e-300)), axis=1)


# the study's own selectors, registered under names of their own (fork workers inherit them)
register_selector("study-entropy", PredictiveEntropy())
register_selector("study-hybrid-0.5", Hybrid(ig_weight=0.5))
register_selector("study-hybrid-2", Hybrid(ig_weight=2.0))

BEST = {"weights": "auto", "elimination": 3.0, "calibration": "deviation"}
CONFIGS: dict[str, dict] = {
    "paper": {},
    "auto-weights": {"weights": "auto"},
    "exact-ig + auto": {"weights": "auto", "selector": "exact-ig"},
    "lookahead + auto": {"weights": "auto", "selector": "lookahead"},
    "exact-ig + auto + elim + dev": {**BEST, "selector": "exact-ig"},
    "lookahead + auto + elim + dev": {**BEST, "selector": "lookahead"},
    "expected-accuracy + auto + elim + dev": {**BEST, "selector": "expected-accuracy"},
    "entropy + auto + elim + dev": {**BEST, "selector": "study-entropy"},
    "hybrid(0.5) + auto + elim + dev": {**BEST, "selector": "study-hybrid-0.5"},
    "hybrid + auto + elim + dev": {**BEST, "selector": "hybrid"},
    "hybrid(2) + auto + elim + dev": {**BEST, "selector": "study-hybrid-2"},
}


def run(job: tuple[B.BenchTask, B.Variant]) -> dict:
    task, variant = job
    return B.run_benchmark_task(task, variant)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scenes", type=int, default=None, help="Only the first N scenes.")
    parser.add_argument("--out", type=Path, default=None, help="Also write the table here.")
    args = parser.parse_args()
    specs = [s for s in B.suite() if s.family != "large"][: args.scenes]
    jobs = []
    for name, fields in CONFIGS.items():
        variant = B.Variant(name, name, tuple(fields.items()))
        for task in B.make_tasks(specs, [name], trials=args.trials):
            jobs.append((task, variant))
    with multiprocessing.get_context("fork").Pool(args.workers) as pool:
        records = pool.map(run, jobs, chunksize=1)
    by: dict[str, dict[str, list[dict]]] = {}
    for r in records:
        by.setdefault(r["variant"], {}).setdefault(r["scene"], []).append(r)

    def q09(rs: list[dict]) -> float:
        return float(np.mean([r["metrics"]["q_0.9"] or r["metrics"]["questions"] for r in rs]))

    lines = [
        f"{len(specs)} small and medium scenes x {args.trials} trial(s), paired seeds, tau = 0.9",
        f"{'configuration':<40} {'q->0.9':>7} {'saving':>8} {'stop>=0.9':>10} {'ECE':>6}",
    ]
    for name in CONFIGS:
        scenes = by[name]
        saving = np.mean([1 - q09(rs) / q09(by["paper"][k]) for k, rs in scenes.items()])
        stops = [np.mean([r["metrics"]["stop_accuracy"] for r in rs]) for rs in scenes.values()]
        cal = B.merge_calibration(r["calibration"] for rs in scenes.values() for r in rs)
        lines.append(
            f"{name:<40} {np.mean([q09(rs) for rs in scenes.values()]):7.1f} "
            f"{100 * saving:+7.1f}% {100 * np.mean([s >= 0.9 for s in stops]):9.1f}% "
            f"{B.expected_calibration_error(cal):6.3f}"
        )
    emit(lines, args.out)


if __name__ == "__main__":
    main()

"""How the deviation rate ε is learned: three estimators on the benchmark's small/medium scenes.

Run:  python benchmarks/calibration_study.py [--trials 1] [--workers 2] [--out FILE]

All three use the benchmark's ``recommended`` settings (hybrid selector, learned weights,
elimination, ``calibration="deviation"``) and the same read-out mixture; only where ε comes
from differs (questions and accuracy are the same for all three):

- ``guess right?`` (the library's): whether each out-of-sample top guess was right;
- ``answer probability``: the likelihood of each answer under the mixture,
  (1 − ε) p + ε (1 − p)/(W − 1) with p the probability the model gave the answer;
- ``leave-one-out``: the answer probability from the current leave-one-out predictions of
  every answered object, next to the out-of-sample record.

The table gives the ECE of the remaining candidates and the share of scenes where the
τ = 0.9 stop ends with accuracy ≥ 0.9.
"""

from __future__ import annotations

import argparse
import multiprocessing
import sys
from pathlib import Path

import numpy as np

from actowl.engine import learner as L
from actowl.experiments import benchmark as B

sys.path.insert(0, str(Path(__file__).parent))
from _table import emit

RECOMMENDED = B.VARIANTS["recommended"]
ESTIMATORS = ("guess right?", "answer probability", "leave-one-out")
_LIBRARY = L.Learner.deviation


def _answer_em(p: np.ndarray, n_words: int, prior: tuple[float, float]) -> float:
    mean, strength = prior
    d = (1.0 - p) / (n_words - 1)
    eps = mean
    for _ in range(500):
        r = eps * d / np.maximum((1.0 - eps) * p + eps * d, 1e-300)
        eps = float((r.sum() + mean * strength) / (p.size + strength))
    return eps


def _from_answers(self: L.Learner) -> float:
    p = np.array([r[2] for r in self._prequential])
    return _answer_em(p, len(self._words), self.config.deviation_prior)


def _with_loo(self: L.Learner) -> float:
    loo = self._loo_predictive()
    p = [r[2] for r in self._prequential]
    p += [float(loo[n, hist[-1][0]]) for n, hist in self._history.items()]
    return _answer_em(np.array(p), len(self._words), self.config.deviation_prior)


PATCHES = {
    "guess right?": _LIBRARY,
    "answer probability": property(_from_answers),
    "leave-one-out": property(_with_loo),
}


def run(job: tuple[B.BenchTask, str]) -> dict:
    task, estimator = job
    L.Learner.deviation = PATCHES[estimator]  # this job's estimator, in this worker
    record = B.run_benchmark_task(task, RECOMMENDED)
    record["estimator"] = estimator
    return record


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=None, help="Also write the table here.")
    args = parser.parse_args()
    specs = [s for s in B.suite() if s.family != "large"]
    tasks = B.make_tasks(specs, ["recommended"], trials=args.trials)
    jobs = [(t, e) for e in ESTIMATORS for t in tasks]
    with multiprocessing.get_context("fork").Pool(args.workers) as pool:
        records = pool.map(run, jobs, chunksize=1)
    lines = [
        f"{len(specs)} small and medium scenes x {args.trials} trial(s), recommended settings",
        f"{'epsilon learned from':<22} {'ECE':>6} {'stop>=0.9':>10}",
    ]
    for e in ESTIMATORS:
        mine = [r for r in records if r["estimator"] == e]
        cal = B.merge_calibration(r["calibration"] for r in mine)
        by: dict[str, list[float]] = {}
        for r in mine:
            by.setdefault(r["scene"], []).append(r["metrics"]["stop_accuracy"])
        right = np.mean([np.mean(v) >= 0.9 for v in by.values()])
        lines.append(f"{e:<22} {B.expected_calibration_error(cal):6.3f} {100 * right:9.1f}%")
    emit(lines, args.out)


if __name__ == "__main__":
    main()

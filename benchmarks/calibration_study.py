"""How the deviation rate ε is learned: three estimators on the benchmark's small/medium scenes.

Run:  python benchmarks/calibration_study.py [--trials 1] [--workers 2] [--out FILE]

All three use the benchmark's ``recommended`` settings (hybrid selector, learned weights,
elimination, ``calibration="deviation"``) and the same read-out mixture
(:func:`actowl.policies.calibration.calibrate`); only where ε comes from differs (the
questions do not depend on it, so each trial is run once and read out three ways):

- ``guess right?`` (the library's, ``Learner.deviation``): whether each out-of-sample top
  guess was right;
- ``answer probability``: the likelihood of each answer under the mixture,
  (1 − ε) p + ε (1 − p)/(W − 1) with p the probability the model gave the answer;
- ``leave-one-out``: the answer probability from the current leave-one-out predictions of
  every answered object, next to the out-of-sample record.

The trial is the benchmark's (same scene, seed, pre-classification and answers), driven
through the learner's public ask/tell. The table gives the ECE of the remaining candidates
and the share of scenes where the τ = 0.9 stop ends with accuracy ≥ 0.9.
"""

from __future__ import annotations

import argparse
import multiprocessing
from pathlib import Path

import numpy as np
from _table import emit

from actowl.core.predictive import loo_answer_predictive, owner_marginals
from actowl.engine.learner import Learner
from actowl.experiments import benchmark as B
from actowl.experiments.metrics import owner_accuracy
from actowl.experiments.simulation import class_priors
from actowl.policies.calibration import calibrate
from actowl.scenes.scene import load_scene

RECOMMENDED = B.VARIANTS["recommended"]
ESTIMATORS = ("guess right?", "answer probability", "leave-one-out")


def _answer_em(p: np.ndarray, n_words: int, prior: tuple[float, float]) -> float:
    mean, strength = prior
    d = (1.0 - p) / (n_words - 1)
    eps = mean
    for _ in range(500):
        r = eps * d / np.maximum((1.0 - eps) * p + eps * d, 1e-300)
        eps = float((r.sum() + mean * strength) / (p.size + strength))
    return eps


def deviations(learner: Learner) -> dict[str, float]:
    """ε of each estimator for the learner as it is now."""
    words = learner.scene.answer_words
    prior = learner.config.deviation_prior
    first = [p for _, _, p, _, _ in learner.prequential]
    history = learner.answer_history
    loo = []
    if history:
        idx = np.array([learner.scene.index_of(o) for o in history])
        state = learner.state
        pred = loo_answer_predictive(learner.spec, state, learner.observations(), idx)
        mix = np.einsum("r,raw->aw", state.weights(), pred)
        loo = [float(mix[j, words.index(h[-1][0])]) for j, h in enumerate(history.values())]
    eps = learner.deviation
    assert eps is not None
    return {
        "guess right?": eps,
        "answer probability": _answer_em(np.array(first), len(words), prior),
        "leave-one-out": _answer_em(np.array(first + loo), len(words), prior),
    }


def run(task: B.BenchTask) -> dict[str, dict]:
    """One trial read out with every estimator: calibration counts and the stop's accuracy."""
    scene = load_scene(task.scene.data())
    truth = scene.ground_truth()
    ids = scene.object_ids
    words = scene.answer_words
    priors = class_priors(scene)
    excluded = set(B.hard_shared(scene, priors)) if RECOMMENDED.sharedness == "hard" else set()
    learner = Learner(scene, RECOMMENDED.settings(task.particles), task.seed)
    learner.preclassify(priors)
    asked: set[str] = set()
    rows: dict[str, list[tuple[float, bool]]] = {e: [] for e in ESTIMATORS}
    steps: dict[str, list[dict]] = {e: [] for e in ESTIMATORS}
    step = 0
    while True:
        model = owner_marginals(learner.spec, learner.state, learner.observations())
        unanswered = np.array([o not in learner.answer_history for o in ids])
        for name, eps in deviations(learner).items():
            probs = calibrate(model, eps, unanswered)
            top = probs.argmax(axis=1)
            predicted = {o: words[top[n]] for n, o in enumerate(ids)}
            mine = [
                (round(float(probs[n, top[n]]), 6), predicted[o] == truth[o])
                for n, o in enumerate(ids)
                if o in truth and o not in asked and o not in excluded
            ]
            rows[name] += mine
            steps[name].append(
                {
                    "step": step,
                    "asked": step,
                    "accuracy": owner_accuracy(truth, predicted),
                    "min_confidence": min((p for p, _ in mine), default=1.0),
                }
            )
        question = learner.ask()
        if question is None:
            break
        learner.tell(question.object_id, truth[question.object_id])
        asked.add(question.object_id)
        step += 1
    out = {}
    for name in ESTIMATORS:
        j = B.stop_index(steps[name], task.tau)
        stop = None if j is None else steps[name][j]["accuracy"]
        out[name] = {"calibration": B.calibration_counts(rows[name]), "stop_accuracy": stop}
    return {"scene": task.scene.key, "by": out}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scenes", type=int, default=None, help="Only the first N scenes.")
    parser.add_argument("--out", type=Path, default=None, help="Also write the table here.")
    args = parser.parse_args()
    specs = [s for s in B.suite() if s.family != "large"][: args.scenes]
    tasks = B.make_tasks(specs, ["recommended"], trials=args.trials)
    with multiprocessing.get_context("fork").Pool(args.workers) as pool:
        records = pool.map(run, tasks, chunksize=1)
    lines = [
        f"{len(specs)} small and medium scenes x {args.trials} trial(s), recommended settings",
        f"{'epsilon learned from':<22} {'ECE':>6} {'stop>=0.9':>10}",
    ]
    for e in ESTIMATORS:
        cal = B.merge_calibration(r["by"][e]["calibration"] for r in records)
        by: dict[str, list[float]] = {}
        for r in records:
            by.setdefault(r["scene"], []).append(r["by"][e]["stop_accuracy"])
        right = np.mean([np.mean(v) >= 0.9 for v in by.values()])
        lines.append(f"{e:<22} {B.expected_calibration_error(cal):6.3f} {100 * right:9.1f}%")
    emit(lines, args.out)


if __name__ == "__main__":
    main()

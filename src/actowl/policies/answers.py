"""How far a person's answer is believed: the answer model (docs/people.md).

``trust`` (the paper): every answer is right and a new answer about an object replaces the
old one; the model's answer term is the paper's Dirichlet-categorical of the answer word.
``fixed``: an answer is right with probability ρ, else any word at random, so the answers
about one object are evidence L(z) = Π_answers [ρ·1(w = z) + (1 − ρ)/W] about its true owner
z. ``learn``: as ``fixed`` with one ρ per responder, learned by EM from how their answers
agree with the rest of the model (a Beta prior of :data:`PRIOR_ANSWERS` answers at the
configured ρ).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

RELIABILITIES = ("trust", "fixed", "learn")
#: Weight of the Beta prior of ``learn``, in answers.
PRIOR_ANSWERS = 5.0
#: EM iterations of ``learn`` (converged to < 1e-6 on the benchmark's sessions).
EM_ITERATIONS = 20
#: A learned reliability that moves by more than this calls for a rebuild.
CHANGE = 0.02

History = Mapping[int, Sequence[tuple[int, str | None]]]


@dataclass(frozen=True)
class AnswerModel:
    """The answer model of :mod:`actowl.policies.answers`.

    Attributes
    ----------
    kind : {"trust", "fixed", "learn"}
    value : float
        ρ of ``fixed``; the prior mean of ``learn``.
    """

    kind: str = "trust"
    value: float = 0.9

    @property
    def trusting(self) -> bool:
        """Answers are taken as they are (the paper's term, no evidence vector)."""
        return self.kind == "trust"

    def reliability_of(self, responder: str | None, learned: Mapping[str | None, float]) -> float:
        """How likely an answer from ``responder`` is to be right (1 with ``trust``)."""
        if self.kind == "trust":
            return 1.0
        if self.kind == "fixed":
            return self.value
        return learned.get(responder, self.value)

    def evidence(
        self,
        history: History,
        n_objects: int,
        n_words: int,
        learned: Mapping[str | None, float],
    ) -> np.ndarray:
        """L(z) of every object, shape (N, W), each row scaled to a maximum of 1.

        Objects without answers get 1 everywhere (no evidence).
        """
        evidence = np.ones((n_objects, n_words))
        words = np.arange(n_words)
        for n, hist in history.items():
            row = np.ones(n_words)
            for w, who in hist:
                rho = self.reliability_of(who, learned)
                row *= rho * (words == w) + (1.0 - rho) / n_words
            evidence[n] = row / row.max()
        return evidence

    def learn(
        self,
        predictive: np.ndarray,
        answered: Sequence[int],
        history: History,
        learned: Mapping[str | None, float],
    ) -> dict[str | None, float]:
        """EM for one reliability per responder (``learn``).

        Parameters
        ----------
        predictive : ndarray of shape (A, W)
            P(owner = w | everything but the object's own answers) of the answered objects.
        answered : sequence of int
            The object of each row of ``predictive``.

        Returns
        -------
        dict
            Responder → ρ, the posterior mean under the Beta prior.
        """
        n_words = predictive.shape[1]
        prior_a = PRIOR_ANSWERS * self.value
        prior_b = PRIOR_ANSWERS * (1.0 - self.value)
        rows = [
            (who, float(predictive[j, w]))
            for j, n in enumerate(answered)
            for w, who in history[int(n)]
        ]
        rho = {who: self.reliability_of(who, learned) for who, _ in rows}
        for _ in range(EM_ITERATIONS):
            sums: dict[str | None, list[float]] = {who: [] for who in rho}
            for who, p in rows:
                r = rho[who]
                sums[who].append(r * p / (r * p + (1.0 - r) / n_words))
            rho = {
                who: (prior_a + sum(g)) / (prior_a + prior_b + len(g)) for who, g in sums.items()
            }
        return rho

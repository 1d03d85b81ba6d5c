"""How the language's owned/shared pre-classification enters the model (Prompt 1).

``hard`` (the paper): a class with P(owned) < 0.5 is shared; its objects get a full
``Shared`` pseudo-answer (weight ω, count 1) and are never asked. ``soft``: the pseudo-answer
is a fraction of an answer (in its weight and its count) that grows with P(shared)
(:func:`soft_fraction`), the language's confidence becomes a prior, and the objects stay
candidates.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

SHAREDNESS = ("hard", "soft")
#: How reliable a person's answer is taken to be when weighing the language's guess against it.
ANSWER_RELIABILITY = 0.99
#: P(owned) below this makes a class shared under ``hard``.
THRESHOLD = 0.5


def soft_fraction(p_shared: float) -> float:
    """How much of an answer a soft ``Shared`` pseudo-answer is worth.

    Evidence of different reliabilities is weighed by its log-odds (as naive Bayes does):
    the language's P(shared) carries logit(P(shared)) nats against a person's
    logit(ANSWER_RELIABILITY), so the fraction is their ratio, clipped to [0, 1]. P(shared)
    = 0.5 is no evidence; 0.65 (a leaning, like "Box") is 0.13 of an answer; 0.9 is 0.48;
    0.99 and above is a full answer.
    """
    p = min(max(float(p_shared), 1e-12), 1.0 - 1e-12)
    ratio = np.log(p / (1.0 - p)) / np.log(ANSWER_RELIABILITY / (1.0 - ANSWER_RELIABILITY))
    return float(min(1.0, max(0.0, ratio)))


@dataclass(frozen=True)
class Sharedness:
    """The pre-classification rule (``kind`` is ``hard`` or ``soft``)."""

    kind: str = "hard"

    @property
    def asks_shared(self) -> bool:
        """Pre-classified objects stay candidates."""
        return self.kind == "soft"

    def fractions(
        self,
        classes: Sequence[tuple[str, str]],
        p_owned: Mapping[str, float],
        threshold: float = THRESHOLD,
    ) -> dict[str, float]:
        """Object id → the fraction of a ``Shared`` answer it gets (objects with none left out).

        Parameters
        ----------
        classes : sequence of (object id, class)
        p_owned : mapping of class -> P(owned)
            From a language backend's ``classify``; a class it does not list counts as owned.
        """
        if self.kind == "hard":
            return {oid: 1.0 for oid, c in classes if p_owned.get(c, 1.0) < threshold}
        out = {}
        for oid, c in classes:
            fraction = soft_fraction(1.0 - p_owned.get(c, 1.0))
            if fraction > 0.0:
                out[oid] = fraction
        return out

"""Ties among candidates' utilities: the one tolerance and the two rules every selector and
question kind uses (:mod:`actowl.policies.selection`, :mod:`actowl.policies.kinds`).

Kept apart from both so that neither imports the other back: selection builds on the kinds'
EPIG, and the kinds choose with these rules.
"""

from __future__ import annotations

import numpy as np

#: Utilities within this of each other are a tie.
TIE_TOLERANCE = 1e-9


def rand_argmax(
    rng: np.random.Generator, values: np.ndarray, tol: float = TIE_TOLERANCE
) -> tuple[int, int]:
    """Index of a maximum of ``values``, ties (within ``tol``) broken uniformly at random.

    Returns
    -------
    (index, number of tied maxima)
    """
    if values.size == 0:
        raise ValueError("no candidates to choose from")
    best = np.flatnonzero(values >= values.max() - tol)
    return int(best[rng.integers(best.size)]) if best.size > 1 else int(best[0]), int(best.size)


def tie_count(utilities: np.ndarray, index: int, tol: float = TIE_TOLERANCE) -> int:
    """How many candidates share the chosen candidate's utility (within ``tol``).

    For a chosen maximum this is the count :func:`rand_argmax` reports, for a chosen minimum
    the same count of minima; otherwise the candidates within ``tol`` of the chosen one.
    """
    best = utilities[index]
    if best >= utilities.max():
        return int(np.count_nonzero(utilities >= best - tol))
    if best <= utilities.min():
        return int(np.count_nonzero(utilities <= best + tol))
    return int(np.count_nonzero(np.abs(utilities - best) <= tol))

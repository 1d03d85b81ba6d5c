"""Named random streams, all derived from one seed.

Every stochastic step takes a ``numpy.random.Generator``; the learner and the simulations
make theirs here, from the session's seed, the stream's name and the counters that make a
step's draws a pure function of what happened before it (so a store replays byte for byte).
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np


class Stream(IntEnum):
    """The learner's and the simulations' random streams (the value is the stream's tag)."""

    #: UPDATE-MODEL's rebuild, counted by (answers, pseudo-answers).
    REBUILD = 0
    #: The question selector's tie-breaks and pseudo-answers, counted by (questions, answers).
    SELECT = 1
    #: The incremental update's redraw of an answered object, counted by answers.
    ABSORB = 2
    #: The LLM-only baseline's order of questions.
    LLM_ONLY_ORDER = 3
    #: The resampling after a move of the learned weights (incremental path), counted by answers.
    RETARGET = 4
    #: The simulated user's answers.
    USER = 7


def generator(seed: int, stream: Stream, *counters: int) -> np.random.Generator:
    """The generator of ``stream`` for ``seed`` at the given counters."""
    return np.random.default_rng([int(seed), int(stream), *(int(c) for c in counters)])

"""``least-confident``: ask about the candidate whose answer the model is least sure of.

The classic uncertainty-sampling rule of active learning, as an actowl selector plugin
(docs/selectors.md). For candidate a the particles' mixture predicts the answer

    p̄(w_a = w) = Σ_r ω_r p_r(w_a = w)

and the utility is U_a = 1 − max_w p̄(w_a = w): the chance that the most probable answer
(an owner, ``shared`` or a group) is not the one given. Unlike information gain it ignores
whether the particles disagree, so it also asks about objects the model is unsure of for
reasons an answer cannot settle.
"""

from __future__ import annotations

import numpy as np

from actowl.policies.selection import SelectionContext, rand_argmax


class LeastConfident:
    """U_a = 1 − max_w Σ_r ω_r p_r(w_a = w); the largest wins, ties broken with ``rng``."""

    #: Each utility comes from one predictive row alone, so a context that holds one row per
    #: kind of alike candidates (``context.kinds``) is fine: ``per_candidate`` maps it back.
    by_kind = True

    def query(
        self, rng: np.random.Generator, context: SelectionContext, return_utilities: bool = False
    ) -> int | tuple[int, np.ndarray]:
        """The chosen candidate's position in ``context.candidates`` and, with
        ``return_utilities``, every candidate's utility, shape (A,)."""
        mixture = np.einsum("r,raw->aw", context.weights, context.pred)  # (A or G, W)
        utilities = context.per_candidate(1.0 - mixture.max(axis=1))  # (A,)
        index, _ = rand_argmax(rng, utilities)  # ties: uniformly, with the seeded generator
        return (index, utilities) if return_utilities else index

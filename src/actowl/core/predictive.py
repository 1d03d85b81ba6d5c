"""Leave-one-out predictive distributions, vectorised over particles and objects.

For particle r and object a, the exact conditional of a's concept given everything else in
the particle is

    p(C_a = l | Z^r without a, x_a, o_a[, w_a])
        ∝ p(C_a = l | C_-a) · Σ_k p(i_a = k | l) p(x_a | k)^ω_p · p(o_a | l)^ω_o [· p(e_a | l)^ω_e]
          [· p(w_a | l)^ω_w]

and the predictive of an answer about a is p_r(w) = Σ_l p(C_a = l | ...) p(w | l). These feed
question selection (the paper's IG, with the answer unknown) and the ownership read-out (with
the answer, when there is one). Shapes: R particles, A objects, L concepts, K components,
W answer words.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from actowl.core.filter import (
    NO_ANSWER,
    ModelSpec,
    Observations,
    ParticleState,
    block_totals,
    embedding_log_predictive,
    logsumexp,
)
from actowl.core.model import (
    block_log_predictive,
    log_component_given_concept,
    log_concept_prior,
    log_factorial,
    log_rising,
    niw_log_predictive,
    sighting_log_predictive,
)
from actowl.core.reduce import max_last, sum_last

#: Elements of the largest temporary array a chunk of objects may build: the conditionals are
#: computed a chunk of objects at a time, so memory stays flat in N (docs/method.md, "Speed").
_CHUNK_ELEMENTS = 2_000_000


def _chunks(idx: np.ndarray, per_object: int) -> list[np.ndarray]:
    size = max(1, _CHUNK_ELEMENTS // max(1, per_object))
    return [idx[i : i + size] for i in range(0, idx.size, size)] or [idx]


@dataclass(frozen=True)
class StateTables:
    """Per-particle tables of one state that every object's conditional reads.

    Leaving object a out changes only the counts of its own concept C_a, so each term is
    read from a table over the full counts, shape (R, L, ...), and replaced at l = C_a by the
    value with a taken out. Built once per call instead of once per object.

    Attributes
    ----------
    prior : (R, L)             log p(C = l | all assigned objects but one)
    phi : (R, K, L) or None    log p(i = k | l) over the full counts, components first
    block_dim : (R, D + 1, L) or None  the per-dimension block term (row D, the padding, is 0)
    block_total : (R, L, B) or None    attribute tokens per concept and block
    """

    prior: np.ndarray
    phi: np.ndarray | None
    block_dim: np.ndarray | None
    block_total: np.ndarray | None


def state_tables(spec: ModelSpec, s: ParticleState) -> StateTables:
    """The :class:`StateTables` of a state."""
    h = spec.hyper
    prior = log_concept_prior(s.n_l, s.n_assigned - 1.0, h.gamma)
    phi = None
    if spec.use_position:
        phi = np.ascontiguousarray(
            np.moveaxis(log_component_given_concept(s.n_lk, s.n_l, h.lam), 2, 1)
        )
    block_dim = block_total = None
    if spec.block_weights is not None:
        assert spec.block_of_dim is not None
        D = spec.n_dims
        sizes = np.bincount(spec.block_of_dim, minlength=spec.block_weights.size).astype(float)
        block_total = block_totals(spec, s.n_ld)
        per_dim = block_log_predictive(
            s.n_ld[:, :, :D],
            block_total[:, :, spec.block_of_dim],
            h.alpha,
            sizes[spec.block_of_dim],
        )  # (R, L, D)
        block_dim = np.zeros((s.n_particles, D + 1, spec.n_concepts))
        block_dim[:, :D] = np.moveaxis(per_dim, 2, 1)
    return StateTables(prior=prior, phi=phi, block_dim=block_dim, block_total=block_total)


def _per_object(spec: ModelSpec, state: ParticleState, obs: Observations) -> int:
    """Elements per object of the largest temporary of a chunk (for :func:`_chunks`)."""
    widths = [obs.active.shape[1], 1]
    if spec.block_weights is not None:
        widths.append(spec.block_weights.size)
    if spec.use_position and np.any(obs.fixed_area < 0):
        widths.append(spec.n_components)
    if obs.sightings is not None:
        widths.append(obs.sightings.shape[1])
    if state.see is not None:
        widths.append(spec.embedding_dims * (spec.embedding_dims + 1))
    return state.n_particles * spec.n_concepts * max(widths)


def concept_logit_chunks(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray, *, with_answer: bool
) -> Iterator[tuple[slice, np.ndarray]]:
    """:func:`concept_logits` a chunk of objects at a time: (positions in ``idx``, logits).

    For callers that reduce over the objects as they go, so that no (R, A, L) array of every
    object is ever held.
    """
    idx = np.asarray(idx, dtype=int)
    if np.any(state.C[:, idx] < 0):
        raise ValueError("concept_logits needs objects the filter has processed")
    tables = state_tables(spec, state)
    base = signature_logits(spec, state, obs, idx, tables)
    start = 0
    for part in _chunks(idx, _per_object(spec, state, obs)):
        where = slice(start, start + part.size)
        if base is None:
            logits = _concept_logits_chunk(spec, state, obs, part, with_answer, tables)
        else:
            logits = _concept_logits_from_signatures(
                spec, state, obs, part, with_answer, tables, base, where
            )
        yield where, logits
        start += part.size


def concept_logits(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray, *, with_answer: bool
) -> np.ndarray:
    """Unnormalised log p(C_a = l | Z^r without a, x_a, o_a[, w_a]).

    Parameters
    ----------
    idx : array of shape (A,) of int
        Objects; every one must have been processed by the filter.
    with_answer : bool
        Include a's own answer term (for the read-out); the IG leaves it out.

    Returns
    -------
    array of shape (R, A, L)
    """
    idx = np.asarray(idx, dtype=int)
    out = np.empty((state.n_particles, idx.size, spec.n_concepts))
    for part, logits in concept_logit_chunks(spec, state, obs, idx, with_answer=with_answer):
        out[:, part] = logits
    return out


def _distinct_rows(rows: np.ndarray, bound: int) -> tuple[np.ndarray, np.ndarray]:
    """``np.unique(rows, axis=0, return_inverse=True)`` for rows of whole numbers in
    [0, bound]: each row read as one number in base bound + 1 (one sort of numbers instead of
    one of rows), when that number fits in 62 bits."""
    width = rows.shape[1]
    if rows.shape[0] == 0 or width == 0 or (bound + 1) ** width >= 2**62:
        uniq, inv = np.unique(rows, axis=0, return_inverse=True)
        return uniq, inv.reshape(-1)
    key = rows.astype(np.int64) @ (np.int64(bound + 1) ** np.arange(width, dtype=np.int64))
    _, first, inv = np.unique(key, return_index=True, return_inverse=True)
    return rows[first], inv.reshape(-1)


def _own(table: np.ndarray, c_a: np.ndarray, own: np.ndarray) -> np.ndarray:
    """``table`` (R, A, L) with the entry at l = C_a replaced by ``own`` (R, A), in place."""
    if not table.flags.c_contiguous:
        np.put_along_axis(table, c_a[:, :, None], own[:, :, None], axis=2)
        return table
    R, A, L = table.shape
    at = (np.arange(R * A).reshape(R, A) * L + c_a).reshape(-1)
    table.reshape(-1)[at] = np.broadcast_to(own, (R, A)).reshape(-1)
    return table


def leave_one_out(
    spec: ModelSpec, s: ParticleState, idx: np.ndarray, tables: StateTables | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Each object's concept and log p(C_a = l | C_-a), the prior with a left out.

    Returns
    -------
    c_a : (R, A) int       C_a in every particle
    prior : (R, A, L)      :func:`actowl.core.model.log_concept_prior` of the counts without a
    """
    idx = np.asarray(idx, dtype=int)
    c_a = s.C[:, idx]  # (R, A)
    if np.any(c_a < 0):
        raise ValueError("concept_logits needs objects the filter has processed")
    tab = tables if tables is not None else state_tables(spec, s)
    full = np.repeat(tab.prior[:, None, :], idx.size, axis=1)
    own_n = np.take_along_axis(s.n_l, c_a, axis=1) - 1.0
    own = log_concept_prior(
        own_n[:, :, None], s.n_assigned - 1.0, spec.hyper.gamma, spec.n_concepts
    )[:, :, 0]
    return c_a, _own(full, c_a, own)


@dataclass(frozen=True)
class SignatureLogits:
    """The terms of the conditional that depend on an object only through its area or its
    attribute vector.

    With fixed areas (or no positions) and per-block attributes, the prior and the position
    term φ over the full counts depend on object a only through its area, and the weighted
    attribute blocks only through its attribute vector: each is summed once per area and per
    attribute vector that occurs, in the order :func:`_concept_logits_chunk` adds them, so
    that each object's row is two gathers and one sum, corrected at l = C_a — the same
    numbers, fewer passes over (R, A, L).

    Attributes
    ----------
    by_area : (R, K', L)           prior + ω_p φ of each area (one row without positions)
    area : (A,) int                the row of ``by_area`` of each object of ``idx``
    by_vector : (R, V, L) or None  Σ_b w_b (block term) of each attribute vector
    vector : (A,) int or None      the row of ``by_vector`` of each object
    """

    by_area: np.ndarray
    area: np.ndarray
    by_vector: np.ndarray | None
    vector: np.ndarray | None


def signature_logits(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, tables: StateTables
) -> SignatureLogits | None:
    """The :class:`SignatureLogits` of objects ``idx``, or None where they do not apply.

    None with latent areas among ``idx`` or with the plain (not per-block) attribute model,
    whose terms are not per area or attribute vector.
    """
    if spec.use_position and np.any(obs.fixed_area[idx] < 0):
        return None
    if spec.block_weights is None and spec.n_dims and spec.w_attribute != 0.0:
        return None
    if spec.use_position:
        assert tables.phi is not None
        areas, area = np.unique(obs.fixed_area[idx], return_inverse=True)
        by_area = tables.prior[:, None, :] + spec.w_phi * tables.phi[:, areas, :]
    else:
        area = np.zeros(idx.size, dtype=int)
        by_area = tables.prior[:, None, :]
    by_vector = vector = None
    if spec.block_weights is not None:
        assert tables.block_dim is not None
        vectors, vector = np.unique(_block_dims(spec, obs, idx), axis=0, return_inverse=True)
        by_vector = np.zeros((s.n_particles, vectors.shape[0], spec.n_concepts))
        for b, w in enumerate(spec.block_weights):
            if w != 0.0:
                by_vector += w * np.take(tables.block_dim, vectors[:, b], axis=1)
        vector = vector.reshape(-1)
    return SignatureLogits(
        by_area=by_area, area=area.reshape(-1), by_vector=by_vector, vector=vector
    )


def _concept_logits_from_signatures(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    with_answer: bool,
    tables: StateTables,
    base: SignatureLogits,
    where: slice,
) -> np.ndarray:
    """:func:`_concept_logits_chunk` from the per-area and per-vector tables: the same numbers."""
    c_a = s.C[:, idx]
    logits = np.take(base.by_area, base.area[where], axis=1)  # (R, A, L), full counts
    if base.by_vector is not None:
        assert base.vector is not None
        logits += np.take(base.by_vector, base.vector[where], axis=1)
    own_n = np.take_along_axis(s.n_l, c_a, axis=1) - 1.0
    own = log_concept_prior(
        own_n[:, :, None], s.n_assigned - 1.0, spec.hyper.gamma, spec.n_concepts
    )[:, :, 0]
    if spec.use_position:
        own = own + spec.w_phi * _own_phi(spec, s, obs.fixed_area[idx], c_a)
    if spec.block_weights is not None:
        dims = _block_dims(spec, obs, idx)
        own = own + _own_block_terms(spec, s, dims, c_a, tables) @ spec.block_weights
    _own(logits, c_a, own)
    return _later_terms(spec, s, obs, idx, c_a, with_answer, logits)


def _own_phi(spec: ModelSpec, s: ParticleState, k0: np.ndarray, c_a: np.ndarray) -> np.ndarray:
    """log p(i_a = k0 | C_a) with a taken out of its own concept, (R, A), for fixed areas k0."""
    own_lk = s.n_lk[np.arange(s.n_particles)[:, None], c_a, k0[None, :]] - 1.0
    own_l = np.take_along_axis(s.n_l, c_a, axis=1) - 1.0
    return log_component_given_concept(own_lk[..., None], own_l, spec.hyper.lam, spec.n_components)[
        ..., 0
    ]


def _concept_logits_chunk(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    with_answer: bool,
    tables: StateTables,
) -> np.ndarray:
    c_a, logits = leave_one_out(spec, s, idx, tables)

    if spec.use_position:
        logits = logits + position_term(spec, s, obs, idx, c_a, tables)

    if spec.block_weights is not None:
        logits = logits + weighted_block_term(spec, s, obs, idx, c_a, tables)
    elif spec.n_dims and spec.w_attribute != 0.0:
        logits = logits + spec.w_attribute * _attribute_term(spec, s, obs, idx, c_a)
    return _later_terms(spec, s, obs, idx, c_a, with_answer, logits)


def _later_terms(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    c_a: np.ndarray,
    with_answer: bool,
    logits: np.ndarray,
) -> np.ndarray:
    """``logits`` with the sightings, the embeddings and (``with_answer``) the answer terms
    added."""
    if obs.sightings is not None and spec.w_use != 0.0:
        logits = logits + spec.w_use * _sighting_term(spec, s, obs, idx, c_a)
    if s.n_le is not None and obs.embeddings is not None and spec.w_embedding != 0.0:
        logits = logits + spec.w_embedding * embedding_term(spec, s, obs, idx, c_a)

    if with_answer:
        answered = np.flatnonzero(obs.answers[idx] != NO_ANSWER)
        if answered.size:
            sub = idx[answered]
            weight = obs.answer_weight[sub]
            log_pw = answer_log_likelihood(
                spec, s, obs, sub, onehot_concepts(spec, c_a[:, answered])
            )
            logits[:, answered] = logits[:, answered] + weight[None, :, None] * log_pw
    return logits


def onehot_concepts(spec: ModelSpec, c_a: np.ndarray) -> np.ndarray:
    """onehot(C_a) of concepts c_a (R, A), shape (R, A, L)."""
    return (c_a[:, :, None] == np.arange(spec.n_concepts)).astype(float)


def _block_dims(spec: ModelSpec, obs: Observations, idx: np.ndarray) -> np.ndarray:
    """The active dimension of every object in every block, (A, B); D where it has none."""
    assert spec.block_of_dim is not None and spec.block_weights is not None
    D = spec.n_dims
    active = obs.active[idx]  # (A, M)
    dims = np.full((idx.size, spec.block_weights.size), D, dtype=int)
    rows, cols = np.nonzero(active < D)
    dims[rows, spec.block_of_dim[active[rows, cols]]] = active[rows, cols]
    return dims


def _own_block_terms(
    spec: ModelSpec, s: ParticleState, dims: np.ndarray, c_a: np.ndarray, tab: StateTables
) -> np.ndarray:
    """The block terms at l = C_a with a's own tokens taken out, (R, A, B); 0 where a has none."""
    assert spec.block_of_dim is not None and spec.block_weights is not None
    assert tab.block_total is not None
    D = spec.n_dims
    B = spec.block_weights.size
    sizes = np.bincount(spec.block_of_dim, minlength=B).astype(float)
    rows = np.arange(s.n_particles)[:, None, None]
    has = dims[None] < D
    own_count = s.n_ld[rows, c_a[:, :, None], dims[None]] - 1.0  # (R, A, B)
    own_total = np.take_along_axis(tab.block_total, c_a[:, :, None], axis=1) - 1.0  # (R, A, B)
    # a block a has no value in: any positive count keeps the log finite, then 0
    own_count = np.where(has, own_count, 1.0)
    own = block_log_predictive(own_count, own_total, spec.hyper.alpha, sizes)
    return np.where(has, own, 0.0)


def block_attribute_terms(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    c_a: np.ndarray,
    tables: StateTables | None = None,
) -> np.ndarray:
    """log p(o_ab | concept l without a) per block, unweighted, shape (R, A, L, B).

    One Dirichlet-multinomial per block (one active dimension at most per block,
    :func:`actowl.core.model.block_log_predictive`); a block the object has no value in
    contributes 0. For the weight learning, which re-weighs the blocks many times; the
    conditionals use :func:`weighted_block_term`.
    """
    tab = tables if tables is not None else state_tables(spec, s)
    assert tab.block_dim is not None
    dims = _block_dims(spec, obs, idx)
    own = _own_block_terms(spec, s, dims, c_a, tab)
    out = np.empty((s.n_particles, idx.size, spec.n_concepts, dims.shape[1]))
    for b in range(dims.shape[1]):
        out[..., b] = _own(np.take(tab.block_dim, dims[:, b], axis=1), c_a, own[:, :, b])
    return out


def weighted_block_term(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    c_a: np.ndarray,
    tables: StateTables | None = None,
) -> np.ndarray:
    """Σ_b w_b log p(o_ab | concept l without a), shape (R, A, L).

    :func:`block_attribute_terms` summed with the block weights, without the (R, A, L, B)
    array: the weighted per-dimension table is gathered once per block and corrected at C_a.
    """
    assert spec.block_weights is not None
    tab = tables if tables is not None else state_tables(spec, s)
    assert tab.block_dim is not None
    dims = _block_dims(spec, obs, idx)
    own = _own_block_terms(spec, s, dims, c_a, tab) @ spec.block_weights  # (R, A)
    out = np.zeros((s.n_particles, idx.size, spec.n_concepts))
    for b, w in enumerate(spec.block_weights):
        if w != 0.0:
            out += w * np.take(tab.block_dim, dims[:, b], axis=1)
    return _own(out, c_a, own)


def _sighting_term(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, c_a: np.ndarray
) -> np.ndarray:
    """log p(sightings of a | concept l without a), shape (R, A, L).

    :func:`actowl.core.model.sighting_log_predictive` against each concept's sightings with
    a's own taken out of C_a; exactly 0 for an object nobody was seen using.
    """
    assert obs.sightings is not None
    out = np.zeros((s.n_particles, idx.size, spec.n_concepts))
    seen = np.flatnonzero(obs.sightings[idx].any(axis=1))
    if seen.size:
        c = obs.sightings[idx[seen]][None, :, None, :]  # (1, S, 1, U)
        one_l = onehot_concepts(spec, c_a[:, seen])
        counts = s.n_lu[:, None] - one_l[..., None] * c  # (R, S, L, U)
        out[:, seen] = sighting_log_predictive(c, counts)
    return out


def embedding_term(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, c_a: np.ndarray
) -> np.ndarray:
    """log p(e_a | embeddings of concept l without a), unweighted, shape (R, A, L).

    :func:`actowl.core.filter.embedding_log_predictive` (the NIW Student-t predictive the
    positions use) against each concept's statistics with a's own embedding taken out of
    C_a; exactly 0 for an object without an embedding.
    """
    out = np.zeros((s.n_particles, idx.size, spec.n_concepts))
    if s.n_le is None or s.se is None or s.see is None or obs.embeddings is None:
        return out
    has = np.flatnonzero(np.isfinite(obs.embeddings[idx, 0]))
    if has.size:
        e = obs.embeddings[idx[has]]  # (S, d)
        one_l = onehot_concepts(spec, c_a[:, has])  # (R, S, L)
        n = s.n_le[:, None] - one_l
        se = s.se[:, None] - one_l[..., None] * e[None, :, None, :]
        outer = e[:, :, None] * e[:, None, :]  # (S, d, d)
        see = s.see[:, None] - one_l[..., None, None] * outer[None, :, None]
        out[:, has] = embedding_log_predictive(spec, e[None, :, None, :], n, se, see)
    return out


def answer_log_likelihood(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, one_l: np.ndarray
) -> np.ndarray:
    """log Σ_z p(z | l, counts without a) L_a(z) for answered objects, shape (R, A, L).

    With one trusted answer (L_a = onehot) this is log p(w_a | l) without a's own count.
    """
    h = spec.hyper
    W = spec.n_words
    if obs.evidence is None:
        w_a = obs.answers[idx]
        own = one_l * obs.counts(idx)[None, :, None]
        n_w = np.moveaxis(s.n_lw[:, :, w_a], 1, 2) - own  # (R, A, L)
        tot = sum_last(s.n_lw)[:, None, :] - own
        return np.log(n_w + h.beta) - np.log(tot + W * h.beta)
    counts = _own_answer_counts(spec, s, obs, idx)  # (R, A, L, W)
    p_z = (counts + h.beta) / (sum_last(counts)[..., None] + W * h.beta)
    with np.errstate(divide="ignore"):
        return np.log(np.einsum("ralw,aw->ral", p_z, obs.likelihood(idx, W)))


def _attribute_term(
    spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray, c_a: np.ndarray
) -> np.ndarray:
    """log p(o_a | concept l without a), shape (R, A, L) (:func:`multihot_log_predictive`).

    Computed for every concept from the full counts, then corrected at l = C_a, the one
    concept whose counts contain a itself: the big (R, A, L, M) gather needs no logs.
    """
    h = spec.hyper
    D = spec.n_dims
    active = obs.active[idx]  # (A, M)
    n_tok = obs.n_tokens[idx].astype(float)  # (A,)
    valid = (active < D).astype(float)
    log_c = np.log(h.alpha + s.n_ld)  # (R, L, D + 1); the padding column gives log 1 = 0
    # objects often share an attribute vector: gather once per distinct vector
    uniq, inv = _distinct_rows(active, D)
    act_sum = np.moveaxis(sum_last(log_c[:, :, uniq])[:, :, inv], 1, 2)  # (R, A, L)
    big_a = s.tok_l + h.alpha * D  # (R, L)
    # Γ(A + m) − Γ(A) for the few distinct token counts m
    m_values, m_inv = np.unique(n_tok, return_inverse=True)
    gam = np.stack([log_rising(big_a, m) for m in m_values], axis=1)  # (R, V, L)
    out = log_factorial(n_tok)[None, :, None] + act_sum - gam[:, m_inv.reshape(-1), :]
    # correction at the object's own concept
    rows = np.arange(s.n_particles)[:, None]
    flat = (rows * s.n_ld.shape[1] + c_a) * s.n_ld.shape[2]  # (R, A): row (r, C_a) of n_ld
    own_counts = s.n_ld.reshape(-1)[flat[:, :, None] + active[None]] - valid[None]  # (R, A, M)
    own_a = big_a[rows, c_a] - n_tok[None, :]  # (R, A)
    own = (
        log_factorial(n_tok)[None, :]
        + sum_last(np.log(h.alpha + own_counts))
        - log_rising(own_a, n_tok[None, :])
    )
    out = _own(out, c_a, own)
    return np.where(n_tok[None, :, None] > 0, out, 0.0)


def position_term(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    c_a: np.ndarray,
    tables: StateTables | None = None,
) -> np.ndarray:
    """log Σ_k p(i_a = k | l) p(x_a | k)^ω_p without a, shape (R, A, L).

    With a fixed i_a the position likelihood is the same for every concept and drops out of
    the conditional; only φ (which areas a concept uses) remains.
    """
    h = spec.hyper
    K = spec.n_components
    R, A, L = s.n_particles, idx.size, spec.n_concepts
    out = np.empty((R, A, L))
    fixed = obs.fixed_area[idx]
    f = np.flatnonzero(fixed >= 0)
    if f.size:
        tab = tables if tables is not None else state_tables(spec, s)
        assert tab.phi is not None
        k0 = fixed[f]
        c_f = c_a[:, f]
        table = tab.phi[:, k0, :]  # (R, F, L), full counts
        out[:, f] = spec.w_phi * _own(table, c_f, _own_phi(spec, s, k0, c_f))
    z = np.flatnonzero(fixed < 0)
    if z.size:
        sub = idx[z]
        one_l = onehot_concepts(spec, c_a[:, z])
        n_l = s.n_l[:, None, :] - one_l
        i_a = s.I[:, sub]
        one_k = (i_a[:, :, None] == np.arange(K)).astype(float)  # (R, Z, K)
        n_lk = s.n_lk[:, None] - one_l[..., None] * one_k[:, :, None, :]  # (R, Z, L, K)
        log_phi = spec.w_phi * log_component_given_concept(n_lk, n_l, h.lam)
        x = obs.positions[sub]  # (Z, 2)
        n_k = s.n_k[:, None] - one_k
        sx = s.sx[:, None] - one_k[..., None] * x[None, :, None, :]
        sxx = (
            s.sxx[:, None] - one_k[..., None, None] * (x[:, :, None] * x[:, None, :])[None, :, None]
        )
        log_px = niw_log_predictive(
            x[None, :, None, :], n_k, sx, sxx, spec.m0, h.kappa0, spec.v0, h.nu0
        )
        out[:, z] = logsumexp(log_phi + spec.w_position * log_px[:, :, None, :], axis=3)
    return out


def concept_posterior_chunks(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray, *, with_answer: bool
) -> Iterator[tuple[slice, np.ndarray]]:
    """:func:`concept_posterior` a chunk of objects at a time: (positions in ``idx``, q)."""
    for part, logits in concept_logit_chunks(spec, state, obs, idx, with_answer=with_answer):
        yield part, _softmax_in_place(logits)


def _softmax_in_place(logits: np.ndarray) -> np.ndarray:
    """exp(logits − logsumexp(logits)) over the last axis, written into ``logits``.

    :func:`actowl.core.filter.logsumexp` step by step (the same numbers) with one temporary.
    """
    m = max_last(logits, keepdims=True)
    m = np.where(np.isfinite(m), m, 0.0)
    e = np.subtract(logits, m)
    np.exp(e, out=e)
    with np.errstate(divide="ignore"):
        lse = np.log(sum_last(e)[..., None]) + m
    logits -= lse
    return np.exp(logits, out=logits)


def concept_posterior(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray, *, with_answer: bool
) -> np.ndarray:
    """Normalised p(C_a = l | ...) per particle, shape (R, A, L)."""
    idx = np.asarray(idx, dtype=int)
    out = np.empty((state.n_particles, idx.size, spec.n_concepts))
    for part, q in concept_posterior_chunks(spec, state, obs, idx, with_answer=with_answer):
        out[:, part] = q
    return out


def concept_claims(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The word each concept claims under the elimination prior, from counts (..., L, W).

    A concept with an answer claims its most frequent word, the first on ties; one without
    claims nothing. Returns ``top`` (..., L), the most frequent word (0 without answers),
    ``has`` (..., L), whether the concept has an answer, and ``claim`` (..., L, W), whether
    it claims each word. :func:`word_probabilities` and the look-ahead's
    :func:`~actowl.policies.selection.claim_events` both read the claims from here.
    """
    top = np.argmax(counts, axis=-1)
    has = np.take_along_axis(counts, top[..., None], axis=-1)[..., 0] > 0
    claim = (top[..., None] == np.arange(counts.shape[-1])) & has[..., None]
    return top, has, claim


def word_probabilities(spec: ModelSpec, counts: np.ndarray) -> np.ndarray:
    """p(w | l) = (n_lw + β_lw) / (n_l + Σ_w β_lw) from answer counts of shape (..., L, W).

    The paper's Eqs. (6) and (11), η_l ~ Dir(β) and w_n ~ Mult(η_{C_n}), with η integrated
    out (METHOD.md, "Generative model"). Without elimination β_lw = β. With elimination
    strength s > 0 the concept → owner map is treated as a matching: a word that another
    concept already claims (its most frequent answer) gets β_lw = β·e^(−s), so a concept with
    no answer of its own leans towards the words nobody has claimed yet. A soft prior, not a
    rule: with evidence the counts win, and an owner who owns nothing only costs a little mass.
    """
    beta = spec.hyper.beta
    if spec.elimination <= 0.0:
        return (counts + beta) / (sum_last(counts)[..., None] + counts.shape[-1] * beta)
    _, _, claim = concept_claims(counts)
    # how many concepts claim each word, and whether one other than l does
    claimed = claim.sum(axis=-2, keepdims=True, dtype=np.int16)  # (..., 1, W)
    by_other = claimed > claim
    b = np.where(by_other, beta * np.exp(-spec.elimination), beta)
    return (counts + b) / (sum_last(counts)[..., None] + sum_last(b)[..., None])


def word_given_concept(spec: ModelSpec, state: ParticleState) -> np.ndarray:
    """p(w | l) in every particle from its answer counts, shape (R, L, W)."""
    return word_probabilities(spec, state.n_lw)


def _own_answer_counts(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> np.ndarray:
    """Answer counts without object a's own answer, shape (R, A, L, W), for answered a."""
    one_l = (state.C[:, idx][:, :, None] == np.arange(spec.n_concepts)).astype(float)
    own = obs.count_vectors(idx, spec.n_words)  # (A, W)
    return state.n_lw[:, None] - one_l[..., None] * own[None, :, None, :]


def own_answer_mix(
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    q: np.ndarray,
    *,
    add_back: bool,
) -> np.ndarray:
    """Σ_l q[r, a, l] p(w | l) with each answered object's own answer taken out, (R, A, W).

    p(w | l) is :func:`word_probabilities` of the counts without a's own answer — plus that
    answer at every concept with ``add_back`` (the read-out). The table depends on a only
    through its own count vector and C_a, so objects with the same answer (every ``Shared``
    pseudo-answer, every answer naming one owner) share one table per (particle, C_a) pair
    (:func:`_shared_answer_mix`).

    Parameters
    ----------
    idx : array of shape (A,) of int
        Objects with an answer.
    q : array of shape (R, A, L)
        The concept posterior of those objects.
    """
    idx = np.asarray(idx, dtype=int)
    out = np.empty((state.n_particles, idx.size, spec.n_words))
    own = obs.count_vectors(idx, spec.n_words)  # (A, W)
    uniq, inv = np.unique(own, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    for g in range(uniq.shape[0]):
        members = np.flatnonzero(inv == g)
        out[:, members] = _shared_answer_mix(
            spec, state, q[:, members], state.C[:, idx[members]], uniq[g], add_back
        )
    return out


def _shared_answer_mix(
    spec: ModelSpec,
    state: ParticleState,
    q: np.ndarray,
    c: np.ndarray,
    own: np.ndarray,
    add_back: bool,
) -> np.ndarray:
    """:func:`own_answer_mix` for objects that all gave the answer counts ``own`` (W,).

    The word table of object a in particle r depends only on the pair (r, C_a): it is built
    once per pair that occurs, and each pair is one matrix product over its objects (the
    pairs of as many objects stacked into one call).

    Parameters
    ----------
    q : (R, A, L)    concept posteriors
    c : (R, A)       C_a in every particle
    """
    R, A, L = q.shape
    key = (np.arange(R)[:, None] * L + c).reshape(-1)  # (R·A,)
    pairs, slot = np.unique(key, return_inverse=True)
    r_p, c_p = pairs // L, pairs % L
    rows = np.arange(pairs.size)
    # the counts without a's answer at C_a (and, for the read-out, with it at every concept)
    counts = state.n_lw[r_p] + own if add_back else state.n_lw[r_p].copy()  # (P, L, W)
    removed = state.n_lw[r_p, c_p] - own
    counts[rows, c_p] = removed + own if add_back else removed
    table = word_probabilities(spec, counts)  # (P, L, W)
    order = np.argsort(slot.reshape(-1), kind="stable")
    keys = slot.reshape(-1)[order]
    flat_q = q.reshape(R * A, L)[order]
    cuts = np.flatnonzero(np.diff(keys)) + 1
    starts, sizes = np.r_[0, cuts], np.diff(np.r_[0, cuts, keys.size])
    W = table.shape[2]
    out = np.empty((R * A, W))
    # the pairs with the same number of objects go through one stacked product: each is the
    # matrix product it would be alone (the same shapes, so the same numbers)
    for size in np.unique(sizes):
        group = np.flatnonzero(sizes == size)
        at = (starts[group][:, None] + np.arange(size)).reshape(-1)
        stacked = flat_q[at].reshape(group.size, size, L) @ table[keys[starts[group]]]
        out[order[at]] = stacked.reshape(-1, W)
    return out.reshape(R, A, -1)


def distinct_objects(
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    *,
    answered: bool = False,
) -> tuple[np.ndarray, np.ndarray] | None:
    """Objects of ``idx`` whose conditionals are the same in every particle.

    With a fixed area (or no positions), the conditional of an unanswered object a,
    p(C_a = l | Z^r without a, x_a, o_a), reads a only through its area, its attribute
    tokens, its sightings, its embedding and its concept C_a in each particle — the position
    likelihood of a fixed area drops out. Objects alike in all of these are one object to
    every particle, so their conditionals and answer predictives are computed once: a building with thousands
    of candidates holds a few thousand distinct ones (many objects of a kind in one room, the
    same concept in every particle). With ``answered`` every object of ``idx`` has an answer
    (a building's pre-classified shared objects: one pseudo-answer per class), and its
    conditional with the answer and its own-answer mix read it through its answer word, the
    answer's weight and count, and its evidence row too: objects alike in all of these as
    well are alike.

    Returns
    -------
    (reps, inverse) or None
        ``idx[inverse]`` and ``reps[inverse]`` are alike object by object (``reps`` the first
        of each kind, in the order of ``idx``); None when no two are alike, when an object
        has a latent area (its conditional reads more of it), or when an object has an answer
        (without ``answered``) or none (with it).
    """
    idx = np.asarray(idx, dtype=int)
    if idx.size < 2 or np.any((obs.answers[idx] != NO_ANSWER) != answered):
        return None
    if spec.use_position and np.any(obs.fixed_area[idx] < 0):
        return None
    cols = [
        obs.fixed_area[idx, None].astype(np.int64),
        obs.active[idx].astype(np.int64),
        obs.n_tokens[idx, None].astype(np.int64),
        state.C[:, idx].T.astype(np.int64),
    ]
    if obs.sightings is not None and spec.w_use != 0.0:
        cols.append(np.ascontiguousarray(obs.sightings[idx], dtype=np.float64).view(np.int64))
    if state.n_le is not None and obs.embeddings is not None and spec.w_embedding != 0.0:
        cols.append(np.ascontiguousarray(obs.embeddings[idx], dtype=np.float64).view(np.int64))
    if answered:  # floats by their bits: alike means the same numbers
        cols.append(obs.answers[idx, None].astype(np.int64))
        cols.append(np.ascontiguousarray(obs.answer_weight[idx, None], np.float64).view(np.int64))
        if obs.answer_count is not None:
            cols.append(
                np.ascontiguousarray(obs.answer_count[idx, None], np.float64).view(np.int64)
            )
        if obs.evidence is not None:
            cols.append(np.ascontiguousarray(obs.evidence[idx], np.float64).view(np.int64))
    rows = np.ascontiguousarray(np.concatenate(cols, axis=1))
    keys = rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).reshape(-1)
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    if first.size == idx.size:
        return None
    # representatives in the order of idx: kind g is the object first[g]
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return idx[first[order]], rank[inverse.reshape(-1)]


def answer_predictive(
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    *,
    posterior: np.ndarray | None = None,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """p_r(w_a = w): what a person would answer about each object a, shape (R, A, W).

    The paper's Eq. (16), p(w_a | Z^r, x_a, o_a) = Σ_{C_a, i_a} p(w_a | C_a) p(C_a, i_a | ...).
    For an object without an answer this is the paper's predictive. For an object that
    carries a (pseudo-)answer — a soft pre-classification — the answer is part of what is
    known: the conditional includes it, and p(w | l) is computed without its own count.
    Uses the untempered p(w | l): the modality weight shapes the posterior over concepts,
    but the predictive of a single answer is a distribution over words.

    ``posterior``, an (R, A, L) array, receives the concept posterior of the objects (with
    their answers: :func:`concept_posterior` with ``with_answer=True``), for a caller that
    reads it too. ``out``, a C-ordered (R, A, W) array, receives the result (memory the
    caller keeps between calls).
    """
    idx = np.asarray(idx, dtype=int)
    has = obs.answers[idx] != NO_ANSWER
    shape = (state.n_particles, idx.size, spec.n_words)
    if out is None:
        out = np.empty(shape)
    elif out.shape != shape or not out.flags.c_contiguous:
        raise ValueError(f"answer_predictive: out must be a C-ordered array of shape {shape}")
    by_kind = answer_predictive_by_kind(spec, state, obs, idx, posterior=posterior)
    if by_kind is not None:  # each kind of object once, copied to every object of its kind
        pred, kind = by_kind
        return np.take(pred, kind, axis=1, out=out)
    plain = np.flatnonzero(~has)
    if plain.size:
        pw = word_given_concept(spec, state)
        for part, q in concept_posterior_chunks(spec, state, obs, idx[plain], with_answer=False):
            if posterior is not None:  # no answer: the same with it
                posterior[:, plain[part]] = q
            if plain.size == idx.size:  # no answer among idx: written in place
                np.matmul(q, pw, out=out[:, part])
            else:
                out[:, plain[part]] = q @ pw
    hinted = np.flatnonzero(has)
    if hinted.size:
        sub = idx[hinted]
        q = concept_posterior(spec, state, obs, sub, with_answer=True)
        if posterior is not None:
            posterior[:, hinted] = q
        out[:, hinted] = own_answer_mix(spec, state, obs, sub, q, add_back=False)
    return out


def answer_predictive_by_kind(
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    *,
    memory: np.ndarray | None = None,
    posterior: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray] | None:
    """:func:`answer_predictive` with one row per kind of alike objects, or None.

    Objects that are alike to every particle (:func:`distinct_objects`: without an answer,
    or with the same (pseudo-)answer) have the same predictive row; each kind's row is
    computed once and not copied. ``pred[:, kind]`` is :func:`answer_predictive` of
    ``idx``, which reads it so. ``memory``, a flat float array the caller keeps between
    calls, receives ``pred`` in its first R·G·W numbers when it holds that many;
    ``posterior``, an (R, A, L) array, receives the concept posterior of every object of
    ``idx`` (as in :func:`answer_predictive`).

    Returns
    -------
    (pred, kind) or None
        ``pred`` of shape (R, G, W), one row per kind; ``kind`` (A,) the kind of each object
        of ``idx``. None when no two objects of ``idx`` are alike.
    """
    idx = np.asarray(idx, dtype=int)
    has = obs.answers[idx] != NO_ANSWER
    plain, hinted = np.flatnonzero(~has), np.flatnonzero(has)
    alike_plain = distinct_objects(spec, state, obs, idx[plain])
    alike_hinted = distinct_objects(spec, state, obs, idx[hinted], answered=True)
    if alike_plain is None and alike_hinted is None:
        return None
    reps, plain_kind = alike_plain or (idx[plain], np.arange(plain.size))
    subs, hinted_kind = alike_hinted or (idx[hinted], np.arange(hinted.size))
    G = reps.size
    shape = (state.n_particles, G + subs.size, spec.n_words)
    size = shape[0] * shape[1] * shape[2]
    if memory is not None and memory.ndim == 1 and memory.size >= size:
        pred = memory[:size].reshape(shape)
    else:
        pred = np.empty(shape)
    q_kinds = None if posterior is None else np.empty((*shape[:2], spec.n_concepts))
    if G:
        pw = word_given_concept(spec, state)
        for part, q in concept_posterior_chunks(spec, state, obs, reps, with_answer=False):
            if q_kinds is not None:  # no answer: the same with it
                q_kinds[:, part] = q
            np.matmul(q, pw, out=pred[:, part])
    if subs.size:
        q = concept_posterior(spec, state, obs, subs, with_answer=True)
        if q_kinds is not None:
            q_kinds[:, G:] = q
        pred[:, G:] = own_answer_mix(spec, state, obs, subs, q, add_back=False)
    kind = np.empty(idx.size, dtype=np.intp)
    kind[plain] = plain_kind
    kind[hinted] = G + hinted_kind
    if q_kinds is not None:
        np.take(q_kinds, kind, axis=1, out=posterior)
    return pred, kind


def loo_answer_predictive(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray
) -> np.ndarray:
    """P(owner_a = z | everything but a's own answers), per particle, shape (R, A, W).

    What the rest of the evidence says about each object: used to check answers against
    it (reliability learning, contradictions).
    """
    idx = np.asarray(idx, dtype=int)
    has = obs.answers[idx] != NO_ANSWER
    out = np.empty((state.n_particles, idx.size, spec.n_words))
    pw = word_given_concept(spec, state)
    hinted = np.flatnonzero(has)
    q_hinted = np.empty((state.n_particles, hinted.size, spec.n_concepts))
    slot = np.full(idx.size, -1)
    slot[hinted] = np.arange(hinted.size)
    for part, q in concept_posterior_chunks(spec, state, obs, idx, with_answer=False):
        out[:, part] = q @ pw
        mine = slot[part] >= 0
        q_hinted[:, slot[part][mine]] = q[:, mine]
    if hinted.size:
        out[:, hinted] = own_answer_mix(spec, state, obs, idx[hinted], q_hinted, add_back=False)
    return out


def owner_marginals(
    spec: ModelSpec, state: ParticleState, obs: Observations, idx: np.ndarray | None = None
) -> np.ndarray:
    """P(owner_n = w) = Σ_r ω_r Σ_l p(C_n = l | r) p(w | l, r), shape (A, W).

    For the objects ``idx`` (default every object, A = N); each row is computed from that
    object alone, so the rows of a subset are those of the whole read-out. For an answered
    object, p(w | l) counts its own answer at l whichever l it takes. Streams over chunks of
    objects: no (R, A, L) array is held.
    """
    idx = np.arange(obs.positions.shape[0]) if idx is None else np.asarray(idx, dtype=int)
    weights = state.weights()
    pw = word_given_concept(spec, state)  # (R, L, W)
    out = np.empty((idx.size, spec.n_words))
    answered = np.flatnonzero(obs.answers[idx] != NO_ANSWER)
    unanswered = np.flatnonzero(obs.answers[idx] == NO_ANSWER)
    alike = distinct_objects(spec, state, obs, idx[unanswered])
    if alike is not None:  # each kind of unanswered object once (distinct_objects)
        reps, kind = alike
        rows = np.empty((reps.size, spec.n_words))
        for part, q in concept_posterior_chunks(spec, state, obs, reps, with_answer=True):
            rows[part] = np.einsum("r,raw->aw", weights, q @ pw)
        out[unanswered] = rows[kind]
        if answered.size:
            sub = idx[answered]
            # each kind of answered object once too
            alike = distinct_objects(spec, state, obs, sub, answered=True)
            reps, kind = (sub, np.arange(sub.size)) if alike is None else alike
            q = concept_posterior(spec, state, obs, reps, with_answer=True)
            mix = own_answer_mix(spec, state, obs, reps, q, add_back=True)
            out[answered] = np.einsum("r,raw->aw", weights, mix)[kind]
        return out / out.sum(axis=1, keepdims=True)
    q_answered = np.empty((state.n_particles, answered.size, spec.n_concepts))
    slot = np.full(idx.size, -1)
    slot[answered] = np.arange(answered.size)
    for part, q in concept_posterior_chunks(spec, state, obs, idx, with_answer=True):
        out[part] = np.einsum("r,raw->aw", weights, q @ pw)
        mine = slot[part] >= 0
        q_answered[:, slot[part][mine]] = q[:, mine]
    if answered.size:
        mix = own_answer_mix(spec, state, obs, idx[answered], q_answered, add_back=True)
        out[answered] = np.einsum("r,raw->aw", weights, mix)
    return out / out.sum(axis=1, keepdims=True)

"""Re-placing many objects at once: a blocked Gibbs move over the concepts, vectorised.

After the particles' target moved (:func:`actowl.core.filter.retarget`: new modality weights),
their assignments are still the ones the old weights proposed. :func:`actowl.core.filter.gibbs_sweep`
re-places them one object at a time, exactly, at the cost of a rebuild (one sequential step per
object). :func:`sweep_concepts` re-places a batch of objects at a time instead: every object of
a batch draws C_a from its exact conditional given the rest of its particle
(:func:`actowl.core.predictive.concept_logits`, the read-out's leave-one-out conditional, computed
a kind of alike objects at a time), all of the batch against the same statistics, and the
statistics then move by the batch's differences at once. One object per batch is the Gibbs step;
with several the move is approximate (an object does not see the moves of the others in its
batch), and the error shrinks with the batch against the concepts' sizes.

A sweep moves objects one at a time within the concepts the old weights made; the rebuild it
stands in for makes new ones, placing the answered objects first and the rest around them.
:func:`reinsert` does that for the same objects: it takes them out of every particle and puts
them back in batches of doubling size (1, 2, 4, … up to ``largest``), each object drawn from
its predictive given the answered objects and the batches before it, the particles weighted by
the batch's predictive and resampled when ESS < R/2, as the sequential filter is.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from actowl.core.filter import (
    NO_ANSWER,
    ModelSpec,
    Observations,
    ParticleState,
    _resampled,
    modality_log_marginals,
)
from actowl.core.model import polya_log_marginal
from actowl.core.predictive import concept_logits, signature_logits, state_tables
from actowl.core.reduce import max_last


def sweepable(spec: ModelSpec, obs: Observations, state: ParticleState) -> np.ndarray:
    """The objects :func:`sweep_concepts` re-places: processed, without an answer or
    pseudo-answer, without sightings and without an embedding, and with a fixed area (or no
    positions), so that a move changes only their concept. Shape (M,), in scene order."""
    ok = (state.C[0] >= 0) & (obs.answers == NO_ANSWER)
    if spec.use_position:
        ok &= obs.fixed_area >= 0
    if obs.sightings is not None:
        ok &= ~obs.sightings.any(axis=1)
    if state.n_le is not None and obs.embeddings is not None:
        # the sweeps' tables and statistics carry no embedding term: objects with one stay
        ok &= ~np.isfinite(obs.embeddings[:, 0])
    return np.flatnonzero(ok)


def sweep_concepts(
    rng: np.random.Generator,
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    objects: np.ndarray,
    batch: int,
) -> ParticleState:
    """Redraw C_a of ``objects`` in every particle, ``batch`` objects at a time.

    Parameters
    ----------
    objects : array of shape (M,) of int
        Objects of :func:`sweepable`, in the order they are redrawn.
    batch : int
        Objects redrawn against the same statistics (1: a Gibbs sweep).

    Returns a new state; the weights are unchanged, the log joint moves by each redrawn
    object's conditional (as :func:`~actowl.core.filter.gibbs_sweep`).
    """
    if batch < 1:
        raise ValueError("the batch must hold at least one object")
    objects = np.asarray(objects, dtype=int)
    s = state.copy()
    for start in range(0, objects.size, batch):
        _redraw(rng, spec, s, obs, objects[start : start + batch])
    return s


def _redraw(
    rng: np.random.Generator, spec: ModelSpec, s: ParticleState, obs: Observations, idx: np.ndarray
) -> None:
    """One batch, in place."""
    R = s.n_particles
    logits = concept_logits(spec, s, obs, idx, with_answer=False)  # (R, A, L)
    A = idx.size
    top = logits.max(axis=2, keepdims=True)
    cdf = np.cumsum(np.exp(logits - top), axis=2)
    u = rng.random((R, A, 1)) * cdf[:, :, -1:]
    new = np.argmin(cdf < u, axis=2)  # the first cell whose cdf reaches u
    old = s.C[:, idx]
    pick = np.take_along_axis
    s.log_joint[:] += (
        pick(logits, new[:, :, None], axis=2) - pick(logits, old[:, :, None], axis=2)
    )[:, :, 0].sum(axis=1)
    _shift(spec, s, obs, idx, new, old)
    s.C[:, idx] = new


def _moved(flat_new, flat_old, size: int, weights=None) -> np.ndarray:
    """Counts at ``flat_new`` minus counts at ``flat_old`` (either may be None), length size."""
    out = np.zeros(size)
    if flat_new is not None:
        out += np.bincount(flat_new, weights=weights, minlength=size)
    if flat_old is not None:
        out -= np.bincount(flat_old, weights=weights, minlength=size)
    return out


def _shift(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    idx: np.ndarray,
    new: np.ndarray | None,
    old: np.ndarray | None,
) -> None:
    """Move objects ``idx`` of :func:`sweepable` from concepts ``old`` to ``new`` (R, A) in
    every particle's statistics, in place; None: not in the statistics (before or after)."""
    R, L = s.n_l.shape
    rows = np.arange(R)[:, None]
    f_new = None if new is None else (rows * L + new).reshape(-1)
    f_old = None if old is None else (rows * L + old).reshape(-1)
    s.n_l.reshape(-1)[:] += _moved(f_new, f_old, R * L)
    m = np.tile(obs.n_tokens[idx].astype(float), R)
    s.tok_l.reshape(-1)[:] += _moved(f_new, f_old, R * L, m)
    if spec.use_position:
        K = s.n_lk.shape[2]
        k = np.tile(np.maximum(obs.fixed_area[idx], 0), R)
        s.n_lk.reshape(-1)[:] += _moved(
            None if f_new is None else f_new * K + k,
            None if f_old is None else f_old * K + k,
            R * L * K,
        )
    if spec.n_dims:
        width = s.n_ld.shape[2]
        tokens = obs.active[idx]  # (A, T)
        valid = np.arange(tokens.shape[1])[None, :] < obs.n_tokens[idx][:, None]
        t = np.broadcast_to(tokens, (R,) + tokens.shape)[:, valid]
        owner = np.broadcast_to(np.nonzero(valid)[0], t.shape)  # the token's object in idx

        def at(c):
            if c is None:
                return None
            return ((rows * L + np.take_along_axis(c, owner, axis=1)) * width + t).reshape(-1)

        s.n_ld.reshape(-1)[:] += _moved(at(new), at(old), s.n_ld.size)


def reinsert(
    rng: np.random.Generator,
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    objects: np.ndarray,
    largest: int,
) -> ParticleState:
    """Take ``objects`` (of :func:`sweepable`) out of every particle and put them back in
    batches of 1, 2, 4, … objects (at most ``largest``), in the order given.

    Each object of a batch is drawn from its predictive given the statistics before the batch
    (the sequential step's table without the position term, which a fixed area makes the same
    in every particle and for every concept); the particles' log-weights restart at 0 and
    add each batch's log predictive, and they are resampled when ESS < R/2. The log joint is
    then :func:`pseudo_joint`. One object a batch is the sequential filter's proposal for them.
    Needs per-block attributes (``spec.blockwise``).
    """
    if largest < 1:
        raise ValueError("the batch must hold at least one object")
    if spec.block_weights is None:
        raise ValueError("reinsert needs per-block attributes")
    objects = np.asarray(objects, dtype=int)
    s = state.copy()
    _shift(spec, s, obs, objects, None, s.C[:, objects])
    s.C[:, objects] = -1
    s = replace(s, n_assigned=s.n_assigned - objects.size)
    s.log_w[:] = 0.0
    start, size = 0, 1
    R = s.n_particles
    while start < objects.size:
        idx = objects[start : start + size]
        # the prior reads the objects assigned besides the one drawn: all of them here
        tables = state_tables(spec, replace(s, n_assigned=s.n_assigned + 1))
        sig = signature_logits(spec, s, obs, idx, tables)
        assert sig is not None and sig.by_vector is not None and sig.vector is not None
        # objects alike in area and attribute vector have the same predictive: one row each
        width = sig.by_vector.shape[1]
        kinds, kind = np.unique(sig.area * width + sig.vector, return_inverse=True)
        kind = kind.reshape(-1)
        logits = np.take(sig.by_area, kinds // width, axis=1)
        logits += np.take(sig.by_vector, kinds % width, axis=1)  # (R, kinds, L)
        # logsumexp and the cumulative sum of one exponential (filter.logsumexp's steps)
        top = max_last(logits, keepdims=True)
        top = np.where(np.isfinite(top), top, 0.0)
        np.subtract(logits, top, out=logits)
        cdf = np.cumsum(np.exp(logits, out=logits), axis=2)
        with np.errstate(divide="ignore"):
            lse = np.log(cdf[:, :, -1]) + top[:, :, 0]  # (R, kinds)
        new = _draw(cdf, kind, rng.random((R, idx.size)))
        _shift(spec, s, obs, idx, new, None)
        s.C[:, idx] = new
        s.I[:, idx] = np.maximum(obs.fixed_area[idx], 0)
        s.log_w[:] += lse[:, kind].sum(axis=1)
        s = replace(s, n_assigned=s.n_assigned + idx.size)
        s, *_ = _resampled(rng, s)
        start += idx.size
        size = min(2 * size, largest)
    s.log_joint[:] = pseudo_joint(spec, s, obs)
    return s


def _draw(cdf: np.ndarray, kind: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The cell of every (particle, object): the first whose cdf reaches u × the row's total,
    from ``cdf`` (R, kinds, L), cumulative sums of terms in [0, 1], by the object's ``kind``
    (A,), u (R, A) uniform — the filter's rule (``_sample_cells``), by a search per object
    rather than a pass over its row."""
    R, n_kinds, L = cdf.shape
    # every row shifted by (L + 1) times its number (a row's sums stay below L + 1): one
    # ascending array through all the rows
    row = np.arange(R)[:, None] * n_kinds + kind[None, :]  # (R, A)
    shift = float(L + 1)
    flat = (cdf + shift * np.arange(R * n_kinds).reshape(R, n_kinds, 1)).reshape(-1)
    target = shift * row + u * cdf[np.arange(R)[:, None], kind[None, :], -1]
    # searched in ascending order (the objects by kind): each search starts near the last
    by_kind = np.argsort(kind, kind="stable")
    found = np.searchsorted(flat, target[:, by_kind].reshape(-1), side="left")
    cell = np.empty_like(row)
    cell[:, by_kind] = found.reshape(R, -1)
    return cell - row * L


def pseudo_joint(spec: ModelSpec, s: ParticleState, obs: Observations) -> np.ndarray:
    """A particle's log joint from its statistics, shape (R,): the concept prior, φ, the
    positions and each attribute block as their exact marginals (times their weights), and
    each answer as its weighted predictive given the other answers of its concept.

    The filter's own log joint adds each answer's predictive given the answers before it
    (answers weigh differently, so the order counts); this one does not depend on an order,
    and every particle of :func:`reinsert` gets it, so that the MAP particle compares like
    with like.
    """
    h = spec.hyper
    out = polya_log_marginal(s.n_l, h.gamma / spec.n_concepts)
    marg = modality_log_marginals(spec, s)
    weights = [spec.w_phi, spec.w_position]
    if spec.block_weights is not None:
        weights.extend(spec.block_weights)
    if s.n_le is not None:
        weights.append(spec.w_embedding)  # modality_log_marginals' last column
    out = out + marg @ np.asarray(weights, dtype=float)
    answered = np.flatnonzero(obs.answers != NO_ANSWER)
    if answered.size:
        c = s.C[:, answered]  # (R, A)
        w = obs.answers[answered]
        count = obs.count_vectors(answered, spec.n_words)[np.arange(answered.size), w]
        rows = np.arange(s.n_particles)[:, None]
        own = s.n_lw[rows, c, w[None, :]] - count  # (R, A)
        total = s.n_lw.sum(axis=2)[rows, c] - count
        W = spec.n_words
        log_p = np.log(own + h.beta) - np.log(total + W * h.beta)
        out = out + log_p @ obs.answer_weight[answered]
    return out

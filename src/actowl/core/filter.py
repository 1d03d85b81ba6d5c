"""Rao-Blackwellised particle filter over concepts C_n and position components i_n.

Each particle holds C_{1:N}, i_{1:N} and the sufficient statistics of every collapsed
distribution (counts, Σx, Σxxᵀ per component), updated object by object — never recomputed
from raw history. The sequential step for object n (docs/method.md, the paper's weight equation):

    T[r, l, k] = log p(C=l) + log p(i=k | l) + ω_p log p(x_n | k) + ω_o log p(o_n | l)
                 + ω_w log p(w_n | l)
    log w_r   += logsumexp_{l,k} T[r]          (the joint sum, not a product of sums)
    (C_n, i_n) ~ softmax(T[r])

followed by systematic resampling when ESS < R/2. All arrays are shaped (R, ...) and every
operation is vectorised over particles.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from actowl.core.features import Features
from actowl.core.model import (
    Hyperparameters,
    block_log_predictive,
    categorical_log_predictive,
    embedding_prior,
    log_component_given_concept,
    log_component_marginal,
    log_concept_prior,
    multihot_log_predictive,
    niw_log_marginal,
    niw_log_predictive,
    polya_log_marginal,
    sighting_log_predictive,
)
from actowl.core.reduce import max_last, sum_last

NO_ANSWER = -1


def logsumexp(
    a: np.ndarray, axis: int | None = None, b: np.ndarray | None = None, keepdims: bool = False
) -> np.ndarray:
    """log Σ exp(a) (optionally weighted by b) — a lean version of scipy's for the hot path.

    All −∞ slices give −∞, never NaN. Over the last axis, the maximum and the sum are taken
    slice by slice (:mod:`actowl.core.reduce`: the same numbers, faster for short axes).
    """
    a = np.asarray(a, dtype=float)
    if axis is not None and a.ndim and axis in (-1, a.ndim - 1):
        m = max_last(a, keepdims=True)
        m = np.where(np.isfinite(m), m, 0.0)
        e = np.exp(a - m)
        if b is not None:
            e = e * b
        with np.errstate(divide="ignore"):
            out = np.log(sum_last(e)) + m[..., 0]
        return out[..., None] if keepdims else out
    m = np.max(a, axis=axis, keepdims=True)
    m = np.where(np.isfinite(m), m, 0.0)
    e = np.exp(a - m)
    if b is not None:
        e = e * b
    with np.errstate(divide="ignore"):
        out = np.log(np.sum(e, axis=axis, keepdims=True)) + m
    if keepdims:
        return out
    return out.squeeze(axis=axis) if axis is not None else out.reshape(())


class FilterError(RuntimeError):
    """The particle filter cannot go on (for example: every particle weight vanished)."""


@dataclass(frozen=True)
class ModelSpec:
    """Everything fixed about the model for one scene: sizes, hyperparameters, weights.

    Attributes
    ----------
    n_concepts, n_components, n_words, n_dims : int
        L, K, W = U + 1 and D.
    hyper : Hyperparameters
    m0 : array of shape (2,)
    v0 : array of shape (2, 2)
    w_position, w_attribute, w_answer : float
        Modality weights: exponents on the log-likelihoods.
    use_position : bool
        False when positions are ablated (then K = 1 and i_n carries nothing).
    elimination : float
        Strength of the concept → owner matching prior of the read-out (0 = off; see
        :func:`actowl.core.predictive.word_probabilities`).
    block_of_dim : array of shape (D,) of int, optional
        The attribute block (class, colour, size, shape) of every dimension.
    block_weights : array of shape (B,), optional
        Per-block weights. None (the paper): o_n is one Dirichlet-multinomial over all D
        dimensions with weight ``w_attribute``. Given: each block is its own
        Dirichlet-multinomial (one active dimension at most) with its own weight.
    w_use : float
        Weight of observed use (who was seen using an object), a weak modality.
    w_phi : float
        Exponent on log p(i_n | C_n) (1 in the paper; learned weights scale the whole
        position modality, which with fixed areas acts only through this term).
    embedding_dims : int
        d, the dimension of the projected embeddings (0: the model has no embeddings).
    w_embedding : float
        Weight of the embeddings: a Normal-inverse-Wishart per concept (not in the paper).
    """

    n_concepts: int
    n_components: int
    n_words: int
    n_dims: int
    hyper: Hyperparameters
    m0: np.ndarray
    v0: np.ndarray
    w_position: float = 1.0
    w_attribute: float = 1.0
    w_answer: float = 5.0
    w_use: float = 1.0
    use_position: bool = True
    elimination: float = 0.0
    n_users: int = 0
    block_of_dim: np.ndarray | None = None
    block_weights: np.ndarray | None = None
    w_phi: float = 1.0
    embedding_dims: int = 0
    w_embedding: float = 1.0

    @property
    def blockwise(self) -> bool:
        """Attributes as one Dirichlet-multinomial per block, each with its own weight."""
        return self.block_weights is not None

    @property
    def embedding_prior(self) -> tuple[np.ndarray, float, np.ndarray, float]:
        """(m0, κ0, V0, ν0) of the concepts' embeddings (:func:`~actowl.core.model.embedding_prior`)."""
        return embedding_prior(self.embedding_dims)


@dataclass(frozen=True)
class Observations:
    """The observations of all N objects, as arrays.

    Attributes
    ----------
    positions : array of shape (N, 2)
    active : array of shape (N, M) of int
        Active attribute dimensions of o_n, padded with D.
    n_tokens : array of shape (N,) of int
        Number of active dimensions of o_n.
    fixed_area : array of shape (N,) of int
        Fixed i_n, or −1 when latent.
    answers : array of shape (N,) of int
        Answer word index w_n, or −1 (NO_ANSWER) when unknown.
    answer_weight : array of shape (N,)
        Per-object ω_answer (the scene weight, or another for pseudo-answers).
    answer_count : array of shape (N,) or None
        How much an answer adds to its concept's word counts: 1 for a real answer, a fraction
        for a soft pseudo-answer; None means 1 everywhere.
    evidence : array of shape (N, W) or None
        The likelihood L_n(z) of object n's answers given that its true owner word is z —
        for answers that may be wrong, or several answers about one object:
        L_n(z) = Π_j (ρ_j [z = w_j] + (1 − ρ_j) / W). None: one trusted answer per object,
        L_n = onehot(w_n) (the paper). The answer term is then ω_n log Σ_z p(z | l) L_n(z),
        and the object adds count × L_n / Σ L_n to its concept's word counts.
    sightings : array of shape (N, U) or None
        How often each owner was seen using each object (observed use); None: never.
    embeddings : array of shape (N, d) or None
        The projected embedding e_n of every object, a row of NaN where it has none (its
        embedding is not observed: the modality gives it no factor); None: no object has one.
    """

    positions: np.ndarray
    active: np.ndarray
    n_tokens: np.ndarray
    fixed_area: np.ndarray
    answers: np.ndarray
    answer_weight: np.ndarray
    answer_count: np.ndarray | None = None
    evidence: np.ndarray | None = None
    sightings: np.ndarray | None = None
    embeddings: np.ndarray | None = None

    def likelihood(self, idx: np.ndarray, n_words: int) -> np.ndarray:
        """L_a(z) for objects ``idx`` (rows of objects without an answer are meaningless), (A, W)."""
        idx = np.asarray(idx, dtype=int)
        if self.evidence is not None:
            return self.evidence[idx]
        return np.eye(n_words)[np.where(self.answers[idx] >= 0, self.answers[idx], 0)]

    def count_vectors(self, idx: np.ndarray, n_words: int) -> np.ndarray:
        """What each object's answers add to its concept's word counts, shape (A, W)."""
        idx = np.asarray(idx, dtype=int)
        like = self.likelihood(idx, n_words)
        total = like.sum(axis=1, keepdims=True)
        vec = like / np.where(total > 0, total, 1.0)
        return vec * self.counts(idx)[:, None]

    def count(self, n: int) -> float:
        """The count object n's answer adds (0 when it has none)."""
        if self.answers[n] == NO_ANSWER:
            return 0.0
        return 1.0 if self.answer_count is None else float(self.answer_count[n])

    def counts(self, idx: np.ndarray) -> np.ndarray:
        """:meth:`count` for several objects, shape (A,)."""
        base = np.ones(len(idx)) if self.answer_count is None else self.answer_count[idx]
        return np.where(self.answers[idx] != NO_ANSWER, base, 0.0)

    @classmethod
    def from_features(
        cls, features: Features, n_objects_answers: np.ndarray, weight: np.ndarray
    ) -> Observations:
        active, n_tokens = features.active
        return cls(
            positions=features.positions,
            active=active,
            n_tokens=n_tokens,
            fixed_area=features.fixed_area,
            answers=np.asarray(n_objects_answers, dtype=int),
            answer_weight=np.asarray(weight, dtype=float),
            embeddings=features.embeddings,
        )

    def with_answers(
        self,
        answers: np.ndarray,
        weight: np.ndarray,
        count: np.ndarray | None = None,
        evidence: np.ndarray | None = None,
    ) -> Observations:
        return replace(
            self,
            answers=np.asarray(answers, dtype=int),
            answer_weight=np.asarray(weight, dtype=float),
            answer_count=None if count is None else np.asarray(count, dtype=float),
            evidence=None if evidence is None else np.asarray(evidence, dtype=float),
        )

    def without_answer(self, n: int) -> Observations:
        """The same observations with object n's answers removed."""
        answers = self.answers.copy()
        answers[n] = NO_ANSWER
        return replace(self, answers=answers)


@dataclass(frozen=True)
class ParticleState:
    """R weighted particles with their assignments and sufficient statistics.

    A value: the kernels of this module (:func:`step`, :func:`run`, :func:`absorb_answer`,
    :func:`retarget`, :func:`gibbs_sweep`) copy the state they are given once at entry
    (:meth:`copy`, :meth:`take`, :func:`init_state`), update that copy in place while they
    own it, and return it; the state given is never written. The engine makes the arrays of
    every state it keeps read-only (:func:`actowl.engine.update.published`).

    Attributes
    ----------
    log_w : array of shape (R,)
        Unnormalised log-weights.
    C, I : arrays of shape (R, N) of int
        Concept and position component of each object (−1: not yet processed).
    n_l : (R, L)           objects per concept
    n_lk : (R, L, K)       objects per concept and component
    n_ld : (R, L, D + 1)   attribute tokens per concept; column D is padding, held at 1 − α
    tok_l : (R, L)         attribute tokens per concept
    n_lw : (R, L, W)       answers per concept and word
    n_lu : (R, L, U)       sightings per concept and user (observed use)
    n_k : (R, K)           objects per component
    sx : (R, K, 2)         Σ x per component
    sxx : (R, K, 2, 2)     Σ x xᵀ per component
    log_joint : (R,)       log p(C, i, x, o, w) of the particle's own assignments (tempered)
    n_assigned : int       objects processed so far
    n_le : (R, L) or None           objects with an embedding per concept (None: no embeddings)
    se : (R, L, d) or None          Σ e per concept
    see : (R, L, d, d) or None      Σ e eᵀ per concept
    """

    log_w: np.ndarray
    C: np.ndarray
    I: np.ndarray
    n_l: np.ndarray
    n_lk: np.ndarray
    n_ld: np.ndarray
    tok_l: np.ndarray
    n_lw: np.ndarray
    n_lu: np.ndarray
    n_k: np.ndarray
    sx: np.ndarray
    sxx: np.ndarray
    log_joint: np.ndarray
    n_assigned: int
    n_le: np.ndarray | None = None
    se: np.ndarray | None = None
    see: np.ndarray | None = None

    @property
    def n_particles(self) -> int:
        return int(self.log_w.shape[0])

    def weights(self) -> np.ndarray:
        """Normalised weights ω_r, shape (R,)."""
        return normalised_weights(self.log_w)

    def copy(self) -> ParticleState:
        return ParticleState(
            **{
                name: (
                    getattr(self, name).copy()
                    if isinstance(getattr(self, name), np.ndarray)
                    else getattr(self, name)
                )
                for name in self.__dataclass_fields__
            }
        )

    def take(self, index: np.ndarray) -> ParticleState:
        """The particles at ``index`` (every statistic copied with its particle)."""
        fields: dict[str, Any] = {
            name: None if getattr(self, name) is None else getattr(self, name)[index]
            for name in self.__dataclass_fields__
            if name != "n_assigned"
        }
        return ParticleState(n_assigned=self.n_assigned, **fields)


@dataclass(frozen=True)
class StepInfo:
    """Diagnostics of one sequential step.

    Attributes
    ----------
    ess : float
        Effective sample size after the weight update, before resampling.
    resampled : bool
    increment : array of shape (R,)
        Δ_r, the log-weight increment of every particle.
    prior : array of shape (R,)
        ω_r, the normalised weights before the step.
    """

    ess: float
    resampled: bool
    increment: np.ndarray = field(repr=False)
    prior: np.ndarray = field(repr=False)

    @property
    def log_evidence(self) -> float:
        """log Σ_r ω_r exp(Δ_r): the increment of the log marginal likelihood estimate.

        Computed when asked for: UPDATE-MODEL does not read it, so the rebuild does not pay
        for it at every step.
        """
        with np.errstate(divide="ignore"):
            return float(logsumexp(self.increment, b=self.prior))


# -- weights ------------------------------------------------------------------------------
def normalised_weights(log_w: np.ndarray) -> np.ndarray:
    """Normalise log-weights; an all −∞ (or NaN) vector is an error, not NaN."""
    # logsumexp(log_w) with its arithmetic, without its generality (a per-step cost)
    top = log_w.max()
    if not np.isfinite(top):
        top = 0.0
    mass = np.exp(log_w - top).sum()
    total = np.log(mass) + top if mass > 0.0 else -np.inf
    if not np.isfinite(total):
        raise FilterError(
            "every particle weight vanished (all log-weights are -inf or NaN): the observations "
            "have zero probability under every particle; check the scene's weights and answers"
        )
    return np.exp(log_w - total)


def map_particle(state: ParticleState, rule: str = "joint") -> int:
    """Index of the particle whose C_{1:N} is reported as the point estimate (for ARI).

    Parameters
    ----------
    rule : {"joint", "weight"}
        ``joint`` (default): the particle whose own assignment has the highest joint
        probability p(C, i, x, o, w) — the posterior mode among the particles. ``weight``:
        the highest importance weight (docs/method.md's reading of the paper); ties after
        resampling are broken by the joint. docs/method.md compares the two.
    """
    if rule == "joint":
        return int(np.argmax(state.log_joint))
    if rule != "weight":
        raise ValueError(f"unknown MAP rule {rule!r} (expected joint or weight)")
    w = state.log_w
    best = np.flatnonzero(w >= w.max() - 1e-9 * max(1.0, abs(float(w.max()))))
    return int(best[np.argmax(state.log_joint[best])])


def effective_sample_size(log_w: np.ndarray) -> float:
    return _ess(normalised_weights(log_w))


def _ess(weights: np.ndarray) -> float:
    """1 / Σ ω_r² of normalised weights."""
    return float(1.0 / np.sum(weights * weights))


def _resampled(
    rng: np.random.Generator, s: ParticleState, resample: bool = True
) -> tuple[ParticleState, float, bool, np.ndarray]:
    """Systematic resampling when ESS < R/2; the weights then reset to 1/R.

    Returns the state, the ESS before resampling, whether it resampled, and the normalised
    weights of the returned state.
    """
    weights = normalised_weights(s.log_w)
    ess = _ess(weights)
    if not (resample and ess < s.n_particles / 2.0):
        return s, ess, False, weights
    s = s.take(systematic_resample(rng, weights))
    s.log_w[:] = 0.0
    return s, ess, True, normalised_weights(s.log_w)


def systematic_resample(rng: np.random.Generator, weights: np.ndarray) -> np.ndarray:
    """Systematic resampling: one uniform, R evenly spaced points through the CDF.

    Returns
    -------
    array of shape (R,) of int
        Ancestor indices.
    """
    R = weights.shape[0]
    positions = (rng.random() + np.arange(R)) / R
    cdf = np.cumsum(weights)
    cdf[-1] = 1.0
    return np.searchsorted(cdf, positions, side="left").astype(int)


# -- the state ----------------------------------------------------------------------------
def init_state(spec: ModelSpec, n_particles: int, n_objects: int) -> ParticleState:
    """Empty particles: nothing assigned, equal weights."""
    if n_particles < 1:
        raise ValueError("the number of particles must be at least 1")
    R, L, K, W, D = n_particles, spec.n_concepts, spec.n_components, spec.n_words, spec.n_dims
    n_ld = np.zeros((R, L, D + 1))
    n_ld[..., D] = 1.0 - spec.hyper.alpha
    return ParticleState(
        log_w=np.zeros(R),
        C=np.full((R, n_objects), -1, dtype=int),
        I=np.full((R, n_objects), -1, dtype=int),
        n_l=np.zeros((R, L)),
        n_lk=np.zeros((R, L, K)),
        n_ld=n_ld,
        tok_l=np.zeros((R, L)),
        n_lw=np.zeros((R, L, W)),
        n_lu=np.zeros((R, L, max(1, spec.n_users))),
        n_k=np.zeros((R, K)),
        sx=np.zeros((R, K, 2)),
        sxx=np.zeros((R, K, 2, 2)),
        log_joint=np.zeros(R),
        n_assigned=0,
        **_embedding_statistics(spec, R),
    )


def _embedding_statistics(spec: ModelSpec, R: int) -> dict[str, np.ndarray]:
    """Empty per-concept embedding statistics, or none when the model has no embeddings."""
    d = spec.embedding_dims
    if d == 0:
        return {}
    L = spec.n_concepts
    return {"n_le": np.zeros((R, L)), "se": np.zeros((R, L, d)), "see": np.zeros((R, L, d, d))}


def embedding_log_predictive(
    spec: ModelSpec, e: np.ndarray, n: np.ndarray, se: np.ndarray, see: np.ndarray
) -> np.ndarray:
    """log p(e | the embeddings n, Σe, Σeeᵀ already in a concept): the NIW Student-t predictive
    of :func:`~actowl.core.model.niw_log_predictive` under :attr:`ModelSpec.embedding_prior`,
    the formula the positions use. Shapes as there."""
    m0, kappa0, v0, nu0 = spec.embedding_prior
    return niw_log_predictive(e, n, se, see, m0, kappa0, v0, nu0)


def object_table(spec: ModelSpec, state: ParticleState, obs: Observations, n: int) -> np.ndarray:
    """The joint table T[r, l, k] for object n against the statistics in ``state``.

    The statistics must not contain object n. Entries for components other than a fixed
    i_n are −∞.

    Returns
    -------
    array of shape (R, L, K)
    """
    table, ks = _table(spec, state, obs, n)
    if ks is None:
        return table
    full = np.full((state.n_particles, spec.n_concepts, spec.n_components), -np.inf)
    full[:, :, ks] = table[:, :, 0]
    return full


def _table(
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    n: int,
    n_assigned: int | None = None,
    log_px: float | None = None,
) -> tuple[np.ndarray, int | None]:
    """T for object n, compact: shape (R, L, 1) with the fixed component, or (R, L, K).

    Parameters
    ----------
    n_assigned : int, optional
        Objects in the statistics (default: ``state.n_assigned``).
    log_px : float, optional
        log p(x_n | component), unweighted, when it is the same in every particle (see
        :class:`_FixedLead`); computed from the statistics otherwise.
    """
    h = spec.hyper
    k_fixed = int(obs.fixed_area[n]) if spec.use_position else -1
    n_prev = float(state.n_assigned if n_assigned is None else n_assigned)
    table = log_concept_prior(state.n_l, n_prev, h.gamma)[:, :, None]
    if spec.use_position and k_fixed >= 0:
        k = k_fixed
        phi = log_component_given_concept(
            state.n_lk[:, :, k : k + 1], state.n_l, h.lam, spec.n_components
        )
        table += phi if spec.w_phi == 1.0 else spec.w_phi * phi
        if spec.w_position != 0.0:
            px: np.ndarray | float
            if log_px is None:
                px = niw_log_predictive(
                    obs.positions[n],
                    state.n_k[:, k],
                    state.sx[:, k],
                    state.sxx[:, k],
                    spec.m0,
                    h.kappa0,
                    spec.v0,
                    h.nu0,
                )[:, None, None]
            else:
                px = log_px
            table += px if spec.w_position == 1.0 else spec.w_position * px
    elif spec.use_position:
        table = table + spec.w_phi * log_component_given_concept(state.n_lk, state.n_l, h.lam)
        if spec.w_position != 0.0:
            px = niw_log_predictive(
                obs.positions[n], state.n_k, state.sx, state.sxx, spec.m0, h.kappa0, spec.v0, h.nu0
            )
            table += spec.w_position * px[:, None, :]
    else:
        table = np.broadcast_to(table, table.shape[:2] + (spec.n_components,)).copy()
    # the remaining terms do not depend on the component: (R, L), broadcast over it
    if spec.blockwise and obs.n_tokens[n] > 0:
        table += _block_attribute_term(spec, state, obs, n)[:, :, None]
    elif spec.n_dims and spec.w_attribute != 0.0 and obs.n_tokens[n] > 0:
        active = obs.active[n]
        log_po = multihot_log_predictive(
            state.n_ld[:, :, active], state.tok_l, obs.n_tokens[n], spec.n_dims, h.alpha
        )
        table += spec.w_attribute * log_po[:, :, None]
    w = obs.answers[n]
    if w != NO_ANSWER and obs.answer_weight[n] != 0.0:
        if obs.evidence is None:
            log_pw = categorical_log_predictive(state.n_lw, h.beta, word=int(w))
        else:
            p_z = np.exp(categorical_log_predictive(state.n_lw, h.beta))  # (R, L, W)
            with np.errstate(divide="ignore"):
                log_pw = np.log(p_z @ obs.evidence[n])
        table += obs.answer_weight[n] * log_pw[:, :, None]
    if obs.sightings is not None and spec.w_use != 0.0 and obs.sightings[n].any():
        table += spec.w_use * sighting_log_predictive(obs.sightings[n], state.n_lu)[:, :, None]
    e = _embedding_of(state, obs, n)
    if e is not None and spec.w_embedding != 0.0:
        assert state.n_le is not None and state.se is not None and state.see is not None
        log_pe = embedding_log_predictive(spec, e, state.n_le, state.se, state.see)
        table += spec.w_embedding * log_pe[:, :, None]
    return table, (k_fixed if k_fixed >= 0 else None)


def _embedding_of(state: ParticleState, obs: Observations, n: int) -> np.ndarray | None:
    """Object n's projected embedding when it has one and the particles hold embeddings."""
    if state.n_le is None or obs.embeddings is None or not np.isfinite(obs.embeddings[n, 0]):
        return None
    return obs.embeddings[n]


@dataclass(frozen=True)
class _FixedLead:
    """The leading objects of a processing order whose component is fixed.

    Until the first object with a latent component, every particle holds the same objects in
    every component, so the position statistics and the term log p(x_n | k_n) are the same
    in every particle: they are computed once for the run instead of at every step. The
    statistics are running sums in processing order starting from zero — the additions the
    step-by-step statistics make — so the numbers are the same.

    Attributes
    ----------
    size : int
        How many leading objects.
    log_px : dict
        Object → log p(x_n | the earlier objects of its component), unweighted (empty when
        the position weight is 0).
    count, sx, sxx : arrays of shape (K,), (K, 2), (K, 2, 2)
        The statistics of every component after the leading objects.
    """

    size: int
    log_px: dict[int, float]
    count: np.ndarray
    sx: np.ndarray
    sxx: np.ndarray

    def set_statistics(self, s: ParticleState) -> None:
        """Write the statistics after the leading objects into every particle of ``s``."""
        s.n_k[:] = self.count
        s.sx[:] = self.sx
        s.sxx[:] = self.sxx


def _fixed_lead(spec: ModelSpec, obs: Observations, order: Sequence[int]) -> _FixedLead:
    K = spec.n_components
    lead = []
    if spec.use_position:
        for n in order:
            if obs.fixed_area[n] < 0:
                break
            lead.append(n)
    P = len(lead)
    objs = np.asarray(lead, dtype=int)
    areas, x = obs.fixed_area[objs], obs.positions[objs]
    count, sx, sxx = np.zeros(P), np.zeros((P, 2)), np.zeros((P, 2, 2))
    total = (np.zeros(K), np.zeros((K, 2)), np.zeros((K, 2, 2)))
    for k in np.unique(areas):
        sel = np.flatnonzero(areas == k)
        xs = np.concatenate([np.zeros((1, 2)), x[sel]])
        run_x = np.cumsum(xs, axis=0)
        run_xx = np.cumsum(xs[:, :, None] * xs[:, None, :], axis=0)
        count[sel], sx[sel], sxx[sel] = np.arange(sel.size), run_x[:-1], run_xx[:-1]
        total[0][k], total[1][k], total[2][k] = sel.size, run_x[-1], run_xx[-1]
    log_px: dict[int, float] = {}
    if P and spec.w_position != 0.0:
        h = spec.hyper
        terms = niw_log_predictive(x, count, sx, sxx, spec.m0, h.kappa0, spec.v0, h.nu0)
        log_px = dict(zip(lead, terms.tolist(), strict=True))
    return _FixedLead(P, log_px, *total)


def block_totals(spec: ModelSpec, n_ld: np.ndarray) -> np.ndarray:
    """Attribute tokens per concept and block, shape (..., L, B), from n_ld (..., L, D + 1)."""
    assert spec.block_of_dim is not None
    n_blocks = int(spec.block_of_dim.max()) + 1 if spec.block_of_dim.size else 0
    onehot = (spec.block_of_dim[:, None] == np.arange(n_blocks)).astype(float)  # (D, B)
    # the counts are whole numbers, so the sums are exact in any order: one product over
    # every (particle, concept) row instead of one per particle
    counts = n_ld[..., : spec.n_dims]
    return (counts.reshape(-1, spec.n_dims) @ onehot).reshape(counts.shape[:-1] + (n_blocks,))


def _block_attribute_term(
    spec: ModelSpec, state: ParticleState, obs: Observations, n: int
) -> np.ndarray:
    """Σ_b w_b log p(o_nb | l) with one Dirichlet-multinomial per block, shape (R, L)."""
    assert spec.block_of_dim is not None and spec.block_weights is not None
    h = spec.hyper
    act = obs.active[n, : obs.n_tokens[n]]
    blocks = spec.block_of_dim[act]
    sizes = np.bincount(spec.block_of_dim, minlength=spec.block_weights.size)
    tot = block_totals(spec, state.n_ld)[:, :, blocks]  # (R, L, m)
    terms = block_log_predictive(state.n_ld[:, :, act], tot, h.alpha, sizes[blocks])
    return terms @ spec.block_weights[blocks]


def _move(
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    n: int,
    rows: np.ndarray,
    l: np.ndarray,
    k: np.ndarray | int,
    sign: float,
    positions: bool = True,
) -> None:
    """Add (sign=+1) or remove (sign=−1) object n, in place, in particles ``rows``: at concept
    l[i] and component k[i] of particle rows[i] (or the one fixed component k).

    The count arrays are updated through flat indices into their C-ordered memory (every
    state this module moves is its own copy: init_state, copy, take). ``positions=False``
    leaves the position statistics alone (a run sets them for its fixed lead at once).
    """
    L = s.n_l.shape[1]
    fl = rows * L + l  # flat (rows[i], l[i])
    s.n_l.reshape(-1)[fl] += sign
    s.n_lk.reshape(-1)[fl * s.n_lk.shape[2] + k] += sign
    m = int(obs.n_tokens[n])
    if spec.n_dims and m > 0:
        act = obs.active[n, :m]
        s.n_ld.reshape(-1)[(fl * s.n_ld.shape[2])[:, None] + act[None, :]] += sign
        s.tok_l.reshape(-1)[fl] += sign * m
    if obs.answers[n] != NO_ANSWER:
        if obs.evidence is None:
            W = s.n_lw.shape[2]
            s.n_lw.reshape(-1)[fl * W + obs.answers[n]] += sign * obs.count(n)
        else:
            s.n_lw[rows, l, :] += sign * obs.count_vectors(np.array([n]), s.n_lw.shape[2])[0]
    if obs.sightings is not None and obs.sightings[n].any():
        s.n_lu[rows, l, :] += sign * obs.sightings[n]
    e = _embedding_of(s, obs, n)
    if e is not None:
        assert s.se is not None and s.see is not None and s.n_le is not None
        s.n_le[rows, l] += sign
        s.se[rows, l] += sign * e
        s.see[rows, l] += sign * np.outer(e, e)
    if spec.use_position and positions:
        x = obs.positions[n]
        s.n_k[rows, k] += sign
        s.sx[rows, k] += sign * x
        s.sxx[rows, k] += sign * np.outer(x, x)


def _sample_cells(
    rng: np.random.Generator, table: np.ndarray, k_fixed: int | None = None
) -> tuple[np.ndarray, np.ndarray | int, np.ndarray]:
    """Sample one (l, k) cell per particle from softmax(table); also return logsumexp.

    With a fixed component, k is that component (an int).
    """
    R, L, K = table.shape
    flat = table.reshape(R, L * K)
    lse = logsumexp(flat, axis=1)
    prob = np.exp(flat - lse[:, None])
    cdf = np.cumsum(prob, axis=1)
    u = np.asarray(rng.random(R))[:, None] * cdf[:, -1:]
    # cdf rises along each row and u < cdf[:, -1], so the first cell with u <= cdf is the
    # number of cells below u (numpy's bool argmin is one fast pass)
    cell = np.argmin(cdf < u, axis=1)
    if k_fixed is not None:
        return cell, k_fixed, lse
    return cell // K, cell % K, lse


def _step_inplace(
    rng: np.random.Generator,
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    n: int,
    resample: bool = True,
) -> tuple[ParticleState, StepInfo]:
    table, k_fixed = _table(spec, s, obs, n)
    prior = normalised_weights(s.log_w)
    s, info, _ = _advance(rng, spec, s, obs, n, table, k_fixed, prior, resample)
    return replace(s, n_assigned=s.n_assigned + 1), info


def _advance(
    rng: np.random.Generator,
    spec: ModelSpec,
    s: ParticleState,
    obs: Observations,
    n: int,
    table: np.ndarray,
    k_fixed: int | None,
    prior: np.ndarray,
    resample: bool = True,
    positions: bool = True,
) -> tuple[ParticleState, StepInfo, np.ndarray]:
    """The sequential step of object n, given its table and the normalised weights ``prior``.

    Samples (C_n, i_n), adds object n, updates the weights and the joint, then resamples when
    ESS < R/2. Returns the state (``n_assigned`` not yet advanced), the step's diagnostics and
    the normalised weights after it (the next step's ``prior``).
    """
    l, k, lse = _sample_cells(rng, table, k_fixed)
    if not np.any(np.isfinite(lse)):
        raise FilterError(f"every particle gives object #{n} zero probability; cannot go on")
    _move(spec, s, obs, n, np.arange(s.n_particles), l, k, +1.0, positions)
    s.C[:, n] = l
    s.I[:, n] = k
    s.log_w[:] += lse
    R = s.n_particles
    cell = l if k_fixed is not None else l * table.shape[2] + k
    s.log_joint[:] += table.reshape(-1)[np.arange(0, table.size, table.size // R) + cell]
    s, ess, resampled, weights = _resampled(rng, s, resample)
    return s, StepInfo(ess=ess, resampled=resampled, increment=lse, prior=prior), weights


def absorb_answer(
    rng: np.random.Generator, spec: ModelSpec, state: ParticleState, obs: Observations, n: int
) -> tuple[ParticleState, StepInfo]:
    """Bring a new answer about an already-processed object n into every particle.

    Exact for the marginal over the other objects: object n is taken out of its particle,
    the particle is reweighted by the predictive of the answer given everything else,

        log w_r += logsumexp T_r(with w_n) − logsumexp T_r(without w_n)

    and (C_n, i_n) is drawn again from its conditional with the answer (a Gibbs step), then
    resampling if ESS < R/2. Costs O(R·L·K) instead of a rebuild's O(N·R·L·K).

    Parameters
    ----------
    obs : Observations
        With the answer of n set; n's statistics in ``state`` must not contain an answer.
    """
    if obs.answers[n] == NO_ANSWER:
        raise ValueError(f"object #{n} has no answer to absorb")
    if np.any(state.C[:, n] < 0):
        raise FilterError(f"object #{n} has not been processed yet")
    obs0 = obs.without_answer(n)
    s = state.copy()
    rows = np.arange(s.n_particles)
    _move(spec, s, obs0, n, rows, s.C[:, n], s.I[:, n], -1.0)
    s = replace(s, n_assigned=s.n_assigned - 1)
    t0, k_fixed = _table(spec, s, obs0, n)
    t1, _ = _table(spec, s, obs, n)
    K = t0.shape[2]
    flat0, flat1 = t0.reshape(s.n_particles, -1), t1.reshape(s.n_particles, -1)
    old = s.C[:, n] if k_fixed is not None else s.C[:, n] * K + s.I[:, n]
    l, k, lse1 = _sample_cells(rng, t1, k_fixed)
    increment = lse1 - logsumexp(flat0, axis=1)
    new = l if k_fixed is not None else l * K + k
    prev = normalised_weights(s.log_w)
    s.log_joint[:] = s.log_joint - flat0[rows, old] + flat1[rows, new]
    _move(spec, s, obs, n, rows, l, k, +1.0)
    s.C[:, n] = l
    s.I[:, n] = k
    s.log_w[:] = s.log_w + increment
    s = replace(s, n_assigned=s.n_assigned + 1)
    s, ess, resampled, _ = _resampled(rng, s)
    return s, StepInfo(ess=ess, resampled=resampled, increment=increment, prior=prev)


#: The fields of :class:`ModelSpec` that :func:`retarget` moves (the learned weights).
RETARGETED = ("w_phi", "w_position", "block_weights", "w_embedding")


def modality_log_marginals(spec: ModelSpec, state: ParticleState) -> np.ndarray:
    """Each tempered modality of every particle's assignment at weight 1, shape (R, 2 + B [+ 1]).

    Columns: log p(i | C) (φ), log p(x | i) (positions), then log p(o_b | C) of each
    attribute block b (none unless ``spec.blockwise``), then log p(e | C) of the embeddings
    when the model has them. A modality weight ω multiplies its
    column in the particle's log joint: the sequential tables add ω times each object's
    predictive, and the predictives of all the objects multiply to the marginal likelihood
    of the assignment in any order — so these are read from the statistics alone.
    """
    h = spec.hyper
    R = state.n_particles
    out = np.zeros((R, 2 + (0 if spec.block_weights is None else spec.block_weights.size)))
    if spec.use_position:
        out[:, 0] = log_component_marginal(state.n_lk, state.n_l, h.lam)
        out[:, 1] = niw_log_marginal(
            state.n_k, state.sx, state.sxx, spec.m0, h.kappa0, spec.v0, h.nu0
        ).sum(axis=1)
    if spec.block_of_dim is not None and spec.block_weights is not None:
        counts = state.n_ld[..., : spec.n_dims]
        for b in range(spec.block_weights.size):
            dims = np.flatnonzero(spec.block_of_dim == b)
            out[:, 2 + b] = polya_log_marginal(counts[..., dims], h.alpha).sum(axis=1)
    if state.n_le is not None and state.se is not None and state.see is not None:
        m0, kappa0, v0, nu0 = spec.embedding_prior
        column = niw_log_marginal(state.n_le, state.se, state.see, m0, kappa0, v0, nu0)
        out = np.concatenate([out, column.sum(axis=1)[:, None]], axis=1)
    return out


def weight_log_ratio(spec: ModelSpec, new: ModelSpec, state: ParticleState) -> np.ndarray:
    """log γ_new(C_r, i_r) − log γ_spec(C_r, i_r) for every particle, shape (R,).

    γ is the tempered joint the filter targets (the particle's ``log_joint``). ``new`` may
    differ from ``spec`` only in the fields of :data:`RETARGETED`: the other terms of the
    joint are the same under both and cancel.
    """
    for name in spec.__dataclass_fields__:
        if name in RETARGETED:
            continue
        a, b = getattr(spec, name), getattr(new, name)
        same = (
            np.array_equal(a, b)
            if isinstance(a, np.ndarray) or isinstance(b, np.ndarray)
            else a == b
        )
        if not same:
            raise ValueError(f"retarget moves only {', '.join(RETARGETED)}; {name} differs")
    if (spec.block_weights is None) != (new.block_weights is None):
        raise ValueError("retarget cannot switch the attributes to or from blocks")
    change = [new.w_phi - spec.w_phi, new.w_position - spec.w_position]
    if spec.block_weights is not None and new.block_weights is not None:
        change.extend(new.block_weights - spec.block_weights)
    if state.n_le is not None:
        change.append(new.w_embedding - spec.w_embedding)
    step = np.array(change, dtype=float)
    if not spec.use_position:
        step[:2] = 0.0
    used = np.flatnonzero(step)
    if used.size == 0:
        return np.zeros(state.n_particles)
    return modality_log_marginals(spec, state)[:, used] @ step[used]


def retarget(
    rng: np.random.Generator,
    spec: ModelSpec,
    new: ModelSpec,
    state: ParticleState,
    resample: bool = True,
) -> tuple[ParticleState, StepInfo]:
    """Move the particles' target from the weights of ``spec`` to those of ``new``.

    With every assignment (C, i) kept, the importance weight of a particle for the new target
    is its weight for the old one times γ_new(C, i) / γ_old(C, i) (:func:`weight_log_ratio`):
    the proposal's history stays, only the target changes. ``log_joint`` moves by the same
    amount; then (unless ``resample`` is False) the particles are resampled if ESS < R/2, as
    after any step. O(R·L·(K + D)). The ``StepInfo``'s ESS is the one after the reweighting,
    before resampling.
    """
    delta = weight_log_ratio(spec, new, state)
    prev = normalised_weights(state.log_w)
    s = state.copy()
    s.log_w[:] = s.log_w + delta
    s.log_joint[:] = s.log_joint + delta
    s, ess, resampled, _ = _resampled(rng, s, resample)
    return s, StepInfo(ess=ess, resampled=resampled, increment=delta, prior=prev)


def step(
    rng: np.random.Generator, spec: ModelSpec, state: ParticleState, obs: Observations, n: int
) -> tuple[ParticleState, StepInfo]:
    """Process object n: weight update, sampling of (C_n, i_n), resampling if ESS < R/2.

    Returns a new state; ``state`` is left unchanged.
    """
    if np.any(state.C[:, n] >= 0):
        raise FilterError(f"object #{n} was already processed")
    return _step_inplace(rng, spec, state.copy(), obs, n)


def run(
    rng: np.random.Generator,
    spec: ModelSpec,
    obs: Observations,
    order: Sequence[int],
    n_particles: int,
) -> tuple[ParticleState, list[StepInfo]]:
    """Build the particle approximation by processing the objects in ``order``.

    UPDATE-MODEL in this package calls this with the answered objects first (in the order
    they were answered), then the rest, from a seeded stream (docs/method.md explains why).
    """
    s = init_state(spec, n_particles, obs.positions.shape[0])
    order = [int(n) for n in order]
    lead = _fixed_lead(spec, obs, order)
    prior = normalised_weights(s.log_w)
    infos = []
    for t, n in enumerate(order):
        if t == lead.size and t > 0:
            lead.set_statistics(s)
        table, k_fixed = _table(spec, s, obs, n, n_assigned=t, log_px=lead.log_px.get(n))
        s, info, prior = _advance(
            rng, spec, s, obs, n, table, k_fixed, prior, positions=t >= lead.size
        )
        infos.append(info)
    if lead.size == len(order) and lead.size > 0:
        lead.set_statistics(s)
    return replace(s, n_assigned=s.n_assigned + len(order)), infos


def gibbs_sweep(
    rng: np.random.Generator,
    spec: ModelSpec,
    state: ParticleState,
    obs: Observations,
    order: Sequence[int] | None = None,
) -> ParticleState:
    """One Gibbs sweep over (C_n, i_n) of every processed object, in every particle.

    Each object is removed from its particle's statistics, resampled from its exact
    conditional and added back. This leaves the posterior invariant, so it rejuvenates
    particles without changing their weights.
    """
    s = state.copy()
    rows = np.arange(s.n_particles)
    for n in order if order is not None else range(s.C.shape[1]):
        if s.C[0, n] < 0:
            continue
        _move(spec, s, obs, n, rows, s.C[:, n], s.I[:, n], -1.0)
        s = replace(s, n_assigned=s.n_assigned - 1)
        table, k_fixed = _table(spec, s, obs, n)
        flat = table.reshape(s.n_particles, -1)
        K = table.shape[2]
        old = s.C[:, n] if k_fixed is not None else s.C[:, n] * K + s.I[:, n]
        l, k, _ = _sample_cells(rng, table, k_fixed)
        new = l if k_fixed is not None else l * K + k
        s.log_joint[:] = s.log_joint - flat[rows, old] + flat[rows, new]
        _move(spec, s, obs, n, rows, l, k, +1.0)
        s.C[:, n] = l
        s.I[:, n] = k
        s = replace(s, n_assigned=s.n_assigned + 1)
    return s

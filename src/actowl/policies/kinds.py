"""Question kinds: what each kind's reply can be, how likely each reply is, and its gain.

Four kinds (docs/kinds.md):

``whose``          "Whose is this X?"                 reply: a word (an owner or ``shared``)
``confirm-owner``  "Is this X Mei's?"                 reply: yes / no
``same-owner``     "Is this X the same owner's as that Y?" (Y answered, owner w_Y) reply: same / different
``which-mine``     "Which of these are yours, Mei?"   over up to k objects of one area;
                   reply: the subset that is hers

Every reply is a function of what the responder would answer to "whose is this?" about each
object, so each kind's reply distribution per particle comes from the answer predictive
p_r(w_a = w) (:func:`actowl.core.predictive.answer_predictive`), through the same
reliability model as a whose-answer: a responder of reliability ρ says the true word with
probability ρ, else one of the other W − 1 words uniformly (``reliability="trust"``: ρ = 1).
The answers about the objects of one which-mine question are independent given the particle
(the model's one-object predictive, as BatchBALD assumes given the parameters).

Gains, in nats, exact over the particle approximation:

* :func:`information_gain` — I(Z; O): the particle identity Z and the reply O
  (for ``whose`` this is :func:`actowl.policies.selection.exact_ig`);
* :func:`epig` — expected predictive information gain (Bickford Smith et al. 2023):
  Σ_t π_t I(Y_t; O), the information the reply carries about the owners Y_t of the objects
  the robot will be asked to fetch, t drawn from the request distribution π.

A "no" (or "different", or an object left out of a which-mine subset) is a *denial*: the
evidence that the object's answer is not w. It enters the particles as an exact likelihood
reweighting, ω_r ← ω_r Σ_v p_r(v) ℓ(v), with ℓ(v) = P(reply "no" | true word v), and the
object's read-out as p(v) ∝ Σ_r ω_r p_r(v) ℓ(v) / Σ_u p_r(u) ℓ(u) (:func:`denial_likelihood`,
:func:`conditioned`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from actowl.policies.spec import KINDS
from actowl.policies.ties import rand_argmax, tie_count

#: Person-seconds of one question of each kind (docs/kinds.md gives the reasons):
#: the robot speaks for about 2 s; naming an owner takes recall and a name (3 s), a yes/no
#: about 1 s; a which-mine question costs 2 s plus about 1 s per object to look at.
DEFAULT_COSTS: dict[str, float] = {
    "whose": 5.0,
    "confirm-owner": 3.0,
    "same-owner": 3.5,
    "which-mine": 2.0,
}
#: Person-seconds per object of a which-mine question, on top of its ``which-mine`` cost.
PER_OBJECT_SECONDS = 1.0
_TINY = 1e-300


def parse_kinds(value: str) -> tuple[str, ...]:
    """The kinds of a comma-separated list (validated by the settings)."""
    out = tuple(k.strip() for k in value.split(","))
    for k in out:
        if k not in KINDS:
            raise ValueError(f"--kinds: {k!r} is not one of {', '.join(KINDS)}")
    return out


def cost_of(kind: str, n_objects: int, costs: Mapping[str, float] | None = None) -> float:
    """Person-seconds of one question of ``kind`` about ``n_objects`` objects."""
    table = {**DEFAULT_COSTS, **dict(costs or {})}
    base = float(table[kind])
    return base + PER_OBJECT_SECONDS * n_objects if kind == "which-mine" else base


# -- the reliability channel and denials --------------------------------------------------
def noisy(p: np.ndarray, rho: float, n_words: int) -> np.ndarray:
    """P(the responder says w) from P(the true word is w): ρ p + (1 − ρ)(1 − p)/(W − 1)."""
    if rho >= 1.0 or n_words < 2:
        return p
    return rho * p + (1.0 - rho) * (1.0 - p) / (n_words - 1)


def denial_likelihood(n_words: int, denials: Sequence[tuple[int, float]]) -> np.ndarray:
    """ℓ(v) = Π_(w, ρ) P(a responder of reliability ρ does not say w | true word v), (W,).

    ``denials``: (denied word, the responder's reliability) of every "no" about one object.
    """
    lik = np.ones(n_words)
    for w, rho in denials:
        say_w = np.full(n_words, (1.0 - rho) / (n_words - 1) if n_words > 1 else 0.0)
        say_w[w] = rho
        lik *= 1.0 - say_w
    return lik


def conditioned(pred: np.ndarray, likelihoods: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """The answer predictive given the denials, and each particle's log-likelihood of them.

    Parameters
    ----------
    pred : (R, A, W)
        p_r(w_a = w) without the denials.
    likelihoods : (A, W) or None
        ℓ_a(v) of every object (ones: no denial), :func:`denial_likelihood`.

    Returns
    -------
    (pred, log_lik)
        p_r(w_a = v | denials) ∝ p_r(v) ℓ_a(v), shape (R, A, W), and
        Σ_a log Σ_v p_r(v) ℓ_a(v), shape (R,) — the particle reweighting.
    """
    if likelihoods is None:
        return pred, np.zeros(pred.shape[0])
    joint = pred * likelihoods[None]
    norm = joint.sum(axis=2)
    out = joint / np.maximum(norm, _TINY)[..., None]
    return out, np.log(np.maximum(norm, _TINY)).sum(axis=1)


# -- the questions ------------------------------------------------------------------------
@dataclass(frozen=True)
class Questions:
    """Candidate questions of one kind, as arrays.

    Attributes
    ----------
    kind : str
    objects : (M, k) of int
        Positions in the candidate array of each question's objects (−1: padding).
    words : (M,) of int
        The word asked about (confirm-owner, same-owner: the owner; which-mine: the person);
        −1 for whose.
    references : (M,) of int
        Same-owner: the object index (0..N-1) of "that one"; −1 otherwise.
    costs : (M,)
        Person-seconds.
    """

    kind: str
    objects: np.ndarray
    words: np.ndarray
    references: np.ndarray
    costs: np.ndarray

    @property
    def size(self) -> int:
        return int(self.objects.shape[0])


def outcome_probabilities(q: Questions, pred: np.ndarray, rho: float = 1.0) -> np.ndarray:
    """P_r(reply = o) of every question, shape (R, M, O).

    ``whose``: O = W (the word said); ``confirm-owner``/``same-owner``: O = 2 (yes, no);
    ``which-mine``: O = 2^k, bit i of o set when the question's i-th object is named.
    """
    _R, _, W = pred.shape
    if q.kind == "whose":
        idx = q.objects[:, 0]
        every = idx.size == pred.shape[1] and bool((idx == np.arange(idx.size)).all())
        return noisy(pred if every else pred[:, idx], rho, W)  # every candidate: no copy
    if q.kind in ("confirm-owner", "same-owner"):
        yes = noisy(pred[:, q.objects[:, 0], q.words], rho, W)  # (R, M)
        return np.stack([yes, 1.0 - yes], axis=2)
    # which-mine: independent yes/no per object; padding has P(yes) = 0
    k = q.objects.shape[1]
    valid = q.objects >= 0
    safe = np.where(valid, q.objects, 0)
    yes = noisy(pred[:, safe, q.words[:, None]], rho, W) * valid[None]  # (R, M, k)
    bits = (np.arange(1 << k)[:, None] >> np.arange(k)[None]) & 1  # (O, k)
    # log P = Σ_i bit_i log yes_i + (1 − bit_i) log(1 − yes_i)
    log_yes = np.log(np.maximum(yes, _TINY))
    log_no = np.log(np.maximum(1.0 - yes, _TINY))
    return np.exp(log_yes @ bits.T + log_no @ (1 - bits).T)  # (R, M, O)


def information_gain(outcomes: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """I(Z; O) per question: Σ_r ω_r Σ_o P_r(o) log[P_r(o) / P̄(o)], shape (M,).

    Computed as H(P̄) − Σ_r ω_r H(P_r): one logarithm of the (R, M, O) outcomes."""
    R, M, O = outcomes.shape
    mix = (weights @ outcomes.reshape(R, M * O)).reshape(M, O)
    plogp = np.maximum(outcomes, _TINY)  # one (R, M, O) temporary, worked in place
    np.log(plogp, out=plogp)
    plogp *= outcomes
    expected = (weights @ plogp.reshape(R, M * O)).reshape(M, O).sum(axis=1)
    return np.maximum(expected + _entropy(mix, axis=1), 0.0)


def _entropy(p: np.ndarray, axis: int | tuple[int, ...]) -> np.ndarray:
    return -np.sum(p * np.log(np.maximum(p, _TINY)), axis=axis)


def channel(n_words: int, rho: float) -> np.ndarray:
    """C[o, y] = P(the responder says o | the true word is y), shape (W, W)."""
    if n_words < 2:
        return np.ones((1, 1))
    c = np.full((n_words, n_words), (1.0 - rho) / (n_words - 1))
    np.fill_diagonal(c, rho)
    return c


def self_joint(
    q: Questions, pred: np.ndarray, weights: np.ndarray, rho: float, i: int
) -> np.ndarray:
    """P(reply = o, Y_t = y) for t the i-th object of each question, shape (M, O, W).

    The reply and the owner of an object it is about are linked through that object's word,
    not only through the particle: P_r(o, y) = p_r(y) P(o | y) for whose and confirm-owner,
    and for which-mine P_r(o, y) = p_r(y) c(o_i | y) Π_{j≠i} P_r(o_j).
    """
    _R, _, W = pred.shape
    C = channel(W, rho)
    if q.kind == "whose":
        mix = np.einsum("r,raw->aw", weights, pred[:, q.objects[:, 0]])  # (M, W)
        return mix[:, None, :] * C[None]  # o = said word
    if q.kind in ("confirm-owner", "same-owner"):
        mix = np.einsum("r,raw->aw", weights, pred[:, q.objects[:, 0]])
        yes = C[q.words]  # (M, W): P(says w | y)
        return mix[:, None, :] * np.stack([yes, 1.0 - yes], axis=1)
    k = q.objects.shape[1]
    valid = q.objects >= 0
    safe = np.where(valid, q.objects, 0)
    yes = noisy(pred[:, safe, q.words[:, None]], rho, W) * valid[None]  # (R, M, k)
    bits = (np.arange(1 << k)[:, None] >> np.arange(k)[None]) & 1  # (O, k)
    others = np.ones(k, dtype=bool)
    others[i] = False
    log_yes = np.log(np.maximum(yes[..., others], _TINY))
    log_no = np.log(np.maximum(1.0 - yes[..., others], _TINY))
    rest = np.exp(log_yes @ bits[:, others].T + log_no @ (1 - bits[:, others]).T)  # (R, M, O)
    p_t = pred[:, safe[:, i]]  # (R, M, W)
    say = C[q.words]  # (M, W): P(names the person | y)
    link = np.where(bits[None, :, i, None] == 1, say[:, None, :], 1.0 - say[:, None, :])
    return np.einsum("r,rmo,rmy->moy", weights, rest, p_t) * link  # (M, O, W)


def _mi(joint: np.ndarray) -> np.ndarray:
    """I between the last two axes of a joint (..., O, W)."""
    return (
        _entropy(joint.sum(axis=-1), axis=-1)
        + _entropy(joint.sum(axis=-2), axis=-1)
        - _entropy(joint, axis=(-2, -1))
    )


def epig_of(
    q: Questions,
    pred: np.ndarray,
    weights: np.ndarray,
    rho: float,
    request: np.ndarray,
    targets: np.ndarray | None = None,
) -> np.ndarray:
    """EPIG Σ_t π_t I(Y_t; O) of every question of ``q``, shape (M,).

    ``pred`` (R, A, W) the candidates' predictive and ``request`` (A,) π over them; with
    ``targets`` (T,) of candidate positions (a Monte-Carlo sample of π), π is uniform over
    those. An object the question is about enters through :func:`self_joint`, every other
    object through the particles (:func:`epig`). One group of :func:`epig_batch`.
    """
    outcomes = outcome_probabilities(q, pred, rho)
    return epig_batch([(q, outcomes, rho)], pred, weights, request, targets)[0]


#: Elements of one block of the reply × target joint in :func:`epig_batch` (32 MB of floats):
#: the joint of every question with every target is made in row blocks of at most this size.
JOINT_BLOCK = 1 << 22


def epig_batch(
    parts: Sequence[tuple[Questions, np.ndarray, float]],
    pred: np.ndarray,
    weights: np.ndarray,
    request: np.ndarray,
    targets: np.ndarray | None = None,
) -> list[np.ndarray]:
    """:func:`epig_of` of several groups of questions with one matrix product.

    ``parts``: (questions, their :func:`outcome_probabilities` (R, M, O) at ρ, ρ) per group;
    the groups may differ in kind, reply count O and ρ. The joints P(o, Y_t = w) of every
    question's every reply with every target are the rows of one product
    (Σ M·O, R) × (R, T·W), made in blocks of :data:`JOINT_BLOCK` elements; the asked objects'
    own terms (:func:`self_joint`) replace theirs, vectorised over the questions.
    """
    if targets is None:
        t_idx, t_w = np.arange(pred.shape[1]), np.asarray(request, float)
    else:
        t_idx, t_w = targets, np.full(targets.size, 1.0 / targets.size)
    R = pred.shape[0]
    tgt = pred[:, t_idx]  # (R, T, W)
    T, W = tgt.shape[1], tgt.shape[2]
    h_t = _entropy(np.einsum("r,rtw->tw", weights, tgt), axis=1)  # (T,)
    rows = np.concatenate(
        [(o * weights[:, None, None]).reshape(R, -1) for _, o, _ in parts], axis=1
    ).T  # (Σ M·O, R)
    flat = tgt.reshape(R, T * W)
    h_rows = np.empty((rows.shape[0], T))  # −Σ_w P(o, w) log P(o, w) per (question, o), t
    step = max(1, JOINT_BLOCK // max(1, T * W))
    for lo in range(0, rows.shape[0], step):
        joint = (rows[lo : lo + step] @ flat).reshape(-1, T, W)
        h_rows[lo : lo + step] = _entropy(joint, axis=2)
    out: list[np.ndarray] = []
    lo = 0
    for q, outcomes, rho in parts:
        M, O = outcomes.shape[1], outcomes.shape[2]
        h_joint = h_rows[lo : lo + M * O].reshape(M, O, T).sum(axis=1)  # (M, T)
        lo += M * O
        h_o = _entropy(np.einsum("r,rmo->mo", weights, outcomes), axis=1)  # (M,)
        mi = np.maximum(h_t[None] + h_o[:, None] - h_joint, 0.0)  # (M, T)
        gains = mi @ t_w
        # the terms of the targets a question is about, through that object's word
        for i in range(q.objects.shape[1]):
            col = q.objects[:, i]
            live = np.flatnonzero(col >= 0)
            if live.size == 0:
                continue
            hit = (t_idx[None] == col[live, None]) * t_w[None]  # (M', T)
            if not hit.any():
                continue
            sub = Questions(q.kind, q.objects[live], q.words[live], q.references[live],
                            q.costs[live])  # fmt: skip
            mi_self = np.maximum(_mi(self_joint(sub, pred, weights, rho, i)), 0.0)  # (M',)
            gains[live] += hit.sum(axis=1) * mi_self - (hit * mi[live]).sum(axis=1)
        out.append(np.maximum(gains, 0.0))
    return out


def epig(
    outcomes: np.ndarray, targets: np.ndarray, weights: np.ndarray, request: np.ndarray
) -> np.ndarray:
    """Expected predictive information gain Σ_t π_t I(Y_t; O) per question, shape (M,).

    Parameters
    ----------
    outcomes : (R, M, O)
        P_r(reply = o) of every question (:func:`outcome_probabilities`).
    targets : (R, T, W)
        p_r(Y_t = w) of the objects that may be requested.
    weights : (R,)
        Normalised particle weights.
    request : (T,)
        π, the request distribution (sums to 1).

    Notes
    -----
    The joint of reply and target owner is P(o, w) = Σ_r ω_r P_r(o) p_r(w), computed as one
    matrix product (M·O, R) × (R, T·W), and I(Y_t; O) = H(Y_t) + H(O) − H(Y_t, O).
    """
    R, M, O = outcomes.shape
    _, T, W = targets.shape
    a = (outcomes * weights[:, None, None]).reshape(R, M * O).T  # (M·O, R)
    joint = (a @ targets.reshape(R, T * W)).reshape(M, O, T, W)
    h_joint = _entropy(joint, axis=(1, 3))  # (M, T)
    mix_o = np.einsum("r,rmo->mo", weights, outcomes)
    h_o = _entropy(mix_o, axis=1)  # (M,)
    mix_t = np.einsum("r,rtw->tw", weights, targets)
    h_t = _entropy(mix_t, axis=1)  # (T,)
    mi = h_t[None] + h_o[:, None] - h_joint
    return np.maximum(np.maximum(mi, 0.0) @ request, 0.0)


# -- generating the candidate questions ---------------------------------------------------
def generate(
    kinds: Sequence[str],
    pred: np.ndarray,
    weights: np.ndarray,
    *,
    owners: Sequence[int],
    areas: np.ndarray,
    references: Mapping[int, int],
    subset_size: int,
    costs: Mapping[str, float] | None = None,
) -> list[Questions]:
    """The candidate questions of every kind.

    Parameters
    ----------
    pred : (R, A, W)
        The candidates' answer predictive (given the denials).
    owners : sequence of int
        The word indices of the people who may be asked about (which-mine: who is present).
    areas : (A,) of int
        Each candidate's area (which-mine asks about objects of one area).
    references : mapping of word -> object index
        An answered object of each owner (same-owner's "that one").
    subset_size : int
        k, the objects of one which-mine question at most.

    Confirm-owner and same-owner are asked about each candidate's two most probable words;
    which-mine about, per present person and area, the k candidates most probably theirs.
    """
    _R, A, W = pred.shape
    mix = np.einsum("r,raw->aw", weights, pred)
    out: list[Questions] = []
    none = np.full(A, -1)
    if "whose" in kinds:
        out.append(
            Questions("whose", np.arange(A)[:, None], none, none,
                      np.full(A, cost_of("whose", 1, costs)))
        )  # fmt: skip
    top2 = np.argsort(-mix, axis=1, kind="stable")[:, : min(2, W)]
    if "confirm-owner" in kinds:
        objs = np.repeat(np.arange(A), top2.shape[1])
        out.append(
            Questions("confirm-owner", objs[:, None], top2.ravel(), np.full(objs.size, -1),
                      np.full(objs.size, cost_of("confirm-owner", 1, costs)))
        )  # fmt: skip
    if "same-owner" in kinds and references:
        pairs = [(a, w) for a in range(A) for w in top2[a] if int(w) in references]
        if pairs:
            objs = np.array([a for a, _ in pairs])
            words = np.array([w for _, w in pairs])
            refs = np.array([references[int(w)] for w in words])
            out.append(
                Questions("same-owner", objs[:, None], words, refs,
                          np.full(objs.size, cost_of("same-owner", 1, costs)))
            )  # fmt: skip
    if "which-mine" in kinds and len(owners) and A >= 2:
        rows: list[np.ndarray] = []
        people: list[int] = []
        sizes: list[int] = []
        for area in np.unique(areas):
            members = np.flatnonzero(areas == area)
            if members.size < 2:
                continue
            for p in owners:
                order = members[np.argsort(-mix[members, p], kind="stable")][:subset_size]
                row = np.full(subset_size, -1)
                row[: order.size] = order
                rows.append(row)
                people.append(int(p))
                sizes.append(int(order.size))
        if rows:
            out.append(
                Questions("which-mine", np.array(rows), np.array(people), np.full(len(rows), -1),
                          np.array([cost_of("which-mine", s, costs) for s in sizes]))
            )  # fmt: skip
    return out


# -- choosing across kinds and responders -------------------------------------------------
#: Up to this many questions get the EPIG; beyond, the ones with the best IG per second do
#: (the IG costs O(R·M·O), the EPIG O(R·M·O·T·W)).
SHORTLIST = 256
#: Up to this many request targets the EPIG sums over all; beyond, over this many drawn from
#: the request distribution (the Monte-Carlo EPIG of Bickford Smith et al.).
MAX_TARGETS = 256


@dataclass(frozen=True)
class Responder:
    """Someone who may be asked: name (None: whoever answers), word index as an owner (−1:
    none), reliability ρ and a cost factor on the question's person-seconds."""

    name: str | None
    word: int
    reliability: float = 1.0
    cost_factor: float = 1.0


@dataclass(frozen=True)
class Choice:
    """The chosen question.

    ``objects`` are positions in the candidate array; ``gain`` in nats (EPIG or IG), ``cost``
    in person-seconds, ``utility`` = gain / cost; ``tied``: questions sharing the best utility.
    """

    kind: str
    objects: tuple[int, ...]
    word: int
    reference: int
    responder: str | None
    gain: float
    cost: float
    utility: float
    tied: int


def choose(
    rng: np.random.Generator,
    groups: Sequence[Questions],
    pred: np.ndarray,
    weights: np.ndarray,
    responders: Sequence[Responder],
    *,
    criterion: str = "epig",
    request: np.ndarray | None = None,
) -> Choice:
    """The question (and responder) with the largest gain per person-second.

    Parameters
    ----------
    groups : the candidate questions (:func:`generate`)
    pred : (R, A, W)
        The candidates' answer predictive; also the request targets of the EPIG.
    responders : who is present. Which-mine goes to the person it asks about; every other
        kind to any responder, at that responder's reliability and cost factor.
    criterion : {"epig", "ig"}
    request : (A,), optional
        π over the candidates (default uniform).
    """
    if not responders:
        raise ValueError("choose: nobody to ask")
    A = pred.shape[1]
    pi = np.full(A, 1.0 / A) if request is None else np.asarray(request, float)
    pi = pi / pi.sum()
    sample = None
    if criterion == "epig" and A > MAX_TARGETS:
        sample = rng.choice(A, size=MAX_TARGETS, p=pi)
    row_g: list[np.ndarray] = []  # each row: (group, question, responder)
    row_m: list[np.ndarray] = []
    row_j: list[np.ndarray] = []
    ig_rate: list[np.ndarray] = []
    seconds: list[np.ndarray] = []
    outcome_cache: dict[tuple[int, float], np.ndarray] = {}
    ig_cache: dict[tuple[int, float], np.ndarray] = {}  # responders of one ρ share the IG
    for g, q in enumerate(groups):
        for j, who in enumerate(responders):
            if q.kind == "which-mine":
                ok = q.words == who.word
            else:
                ok = np.ones(q.size, dtype=bool)
            if not ok.any():
                continue
            key = (g, who.reliability)
            if key not in outcome_cache:
                outcome_cache[key] = outcome_probabilities(q, pred, who.reliability)
                ig_cache[key] = information_gain(outcome_cache[key], weights)
            ms = np.flatnonzero(ok)
            row_g.append(np.full(ms.size, g))
            row_m.append(ms)
            row_j.append(np.full(ms.size, j))
            seconds.append(q.costs[ok] * who.cost_factor)
            ig_rate.append(ig_cache[key][ok] / seconds[-1])
    if not row_m:
        raise ValueError("choose: no question can be asked of the people present")
    rows_g, rows_m, rows_j = (np.concatenate(x) for x in (row_g, row_m, row_j))
    rate = np.concatenate(ig_rate)
    all_cost = np.concatenate(seconds)
    keep = np.arange(rate.size)
    if criterion == "epig":
        if rate.size > SHORTLIST:
            keep = np.sort(np.argsort(-rate, kind="stable")[:SHORTLIST])
        gains = np.empty(keep.size)
        by_group: dict[tuple[int, float], list[int]] = {}
        for pos, r in enumerate(keep):
            key = (int(rows_g[r]), responders[int(rows_j[r])].reliability)
            by_group.setdefault(key, []).append(pos)
        parts: list[tuple[Questions, np.ndarray, float]] = []
        for (g, rho), positions in by_group.items():
            ms = rows_m[keep[positions]]
            q = groups[g]
            sub = Questions(q.kind, q.objects[ms], q.words[ms], q.references[ms], q.costs[ms])
            parts.append((sub, outcome_cache[(g, rho)][:, ms], rho))
        for positions, part_gains in zip(
            by_group.values(), epig_batch(parts, pred, weights, pi, sample), strict=True
        ):
            gains[positions] = part_gains
    else:
        gains = rate[keep] * all_cost[keep]
    cost = all_cost[keep]
    utility = gains / cost
    best, _ = rand_argmax(rng, utility)
    g, m, j = (int(x[keep[best]]) for x in (rows_g, rows_m, rows_j))
    q = groups[g]
    objs = tuple(int(o) for o in q.objects[m] if o >= 0)
    return Choice(
        q.kind, objs, int(q.words[m]), int(q.references[m]), responders[j].name,
        float(gains[best]), float(cost[best]), float(utility[best]), tie_count(utility, best),
    )  # fmt: skip

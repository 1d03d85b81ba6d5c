"""Choosing the next question: selectors, the context they read, and their registry.

A selector maps what the particles predict about every candidate's answer to one utility
per candidate and picks one; ties are broken with the seeded generator, never by position
(docs/method.md). Selectors follow one small protocol (:class:`Selector`)::

    index = selector.query(rng, context)
    index, utilities = selector.query(rng, context, return_utilities=True)

where ``context`` is a :class:`SelectionContext`. The built-ins are ``paper-ig`` (the
paper's estimator), ``exact-ig``, ``ig-min``, ``random``, ``lookahead``,
``expected-accuracy`` and ``hybrid``. More come from :func:`register_selector` or from an
installed package that declares an entry point in the group ``actowl.selectors``::

    [project.entry-points."actowl.selectors"]
    my-selector = "my_package.selectors:MySelector"

(an object with a ``query`` method, or a class whose no-argument instance is one). Entry
points are read the first time a name is not a built-in or the list of names is asked for,
and a plugin is imported only when it is used.

Information gain is a mutual information between the particle identity Z and the answer W_a,
in nats:

    exact:  IG_a = Σ_r ω_r Σ_w p_r(w) log [p_r(w) / p̄(w)],   p̄ = Σ_r ω_r p_r
    paper:  IG_a = Σ_r ω_r (1/J) Σ_j log [p_r(W^{rj}) / p̄(W^{rj})],   W^{rj} ~ p_r

The paper's equation sums over j without 1/J; dividing by J makes the estimate a mutual
information that does not grow with J and converges to the exact value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

# defined without numpy (the settings and --help read it)
from actowl.policies.spec import SELECTORS as SELECTORS

if TYPE_CHECKING:
    from importlib.metadata import EntryPoint

#: The look-ahead selectors and the criterion of :func:`lookahead_gain` each uses.
LOOKAHEADS = {"lookahead": "entropy", "expected-accuracy": "accuracy"}
#: The entry-point group through which installed packages add selectors.
ENTRY_POINT_GROUP = "actowl.selectors"
TIE_TOLERANCE = 1e-9
#: Elements of the (R, block, W) temporary of :func:`exact_ig` (1.3 million: 10 MB).
_IG_BLOCK_ELEMENTS = 1_300_000
_TINY = 1e-300
#: Elements of the temporaries of one batch of released triples (:func:`_add_released`).
_RELEASED_BATCH_ELEMENTS = 4_000_000


class SelectorError(ValueError):
    """An unknown selector name, a name taken twice, or a selector plugin that fails."""


@dataclass(frozen=True)
class Selection:
    """The outcome of a selector.

    Attributes
    ----------
    index : int
        Position of the chosen candidate in the candidate array.
    utilities : array of shape (A,)
        Every candidate's utility (IG in nats for the IG selectors; the selection probability
        for random).
    tied : int
        How many candidates shared the chosen utility (1 = no tie): :func:`tie_count`.
    """

    index: int
    utilities: np.ndarray
    tied: int


@dataclass(frozen=True)
class LookaheadModel:
    """What the look-ahead needs beyond the answer predictive (see :func:`lookahead_gain`).

    Attributes
    ----------
    q_all : (R, N, L)
        p(C_m = l | ...) for every object (the read-out's conditional).
    counts : (R, L, W)
        Answer counts per concept in every particle.
    concepts : (R, A) of int
        The concept of each candidate in each particle.
    word_probs : callable
        counts of shape (..., L, W) → p(u | l) of the same shape (the read-out's table).
    local : bool
        True when ``word_probs`` computes each row from that row's counts alone.
    elimination : (float, float), optional
        (β, s) when ``word_probs`` is the elimination prior's table of strength s > 0
        (:func:`actowl.core.predictive.word_probabilities`): the look-ahead then sums over
        particles instead of (particle, concept) pairs (:func:`lookahead_gain`).
    """

    q_all: np.ndarray
    counts: np.ndarray
    concepts: np.ndarray
    word_probs: Callable[[np.ndarray], np.ndarray]
    local: bool
    elimination: tuple[float, float] | None = None


@dataclass(frozen=True)
class SelectionContext:
    """Everything a selector may read about the candidates.

    Attributes
    ----------
    candidates : (A,) of int
        The candidates' object indices (0..N-1).
    pred : (R, A, W)
        The answer predictive p_r(w_a = w) of every particle and candidate.
    weights : (R,)
        Normalised particle weights ω_r.
    n_samples : int
        J, the pseudo-answers per particle and candidate of the paper's estimator.
    model : callable, optional
        Builds the :class:`LookaheadModel`; called once, the first time
        :attr:`lookahead` is read, so that selectors that do not need it never pay for it.
    """

    candidates: np.ndarray
    pred: np.ndarray
    weights: np.ndarray
    n_samples: int = 10
    model: Callable[[], LookaheadModel] | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.pred.ndim != 3:
            raise ValueError(f"pred must have shape (R, A, W), not {self.pred.shape}")
        R, A, _ = self.pred.shape
        if A == 0:
            raise ValueError("no candidates to choose from")
        if np.shape(self.candidates) != (A,):
            raise ValueError(f"{A} candidates in pred but {np.size(self.candidates)} indices")
        if np.shape(self.weights) != (R,):
            raise ValueError(f"{R} particles in pred but {np.size(self.weights)} weights")
        if self.n_samples < 1:
            raise ValueError("the number of pseudo-answers J must be at least 1")

    @property
    def n_candidates(self) -> int:
        return int(self.pred.shape[1])

    @cached_property
    def lookahead(self) -> LookaheadModel:
        """The look-ahead's inputs, built on first use."""
        if self.model is None:
            raise ValueError("this selection context has no look-ahead model (model=None)")
        return self.model()


@runtime_checkable
class Selector(Protocol):
    """A question selector (the scikit-activeml query convention)."""

    def query(
        self, rng: np.random.Generator, context: SelectionContext, return_utilities: bool = False
    ) -> Any:
        """The chosen candidate's position in ``context.candidates``, and with
        ``return_utilities`` a pair (position, every candidate's utility of shape (A,)).
        Ties must be broken with ``rng``."""
        ...


def exact_ig(pred: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Exact IG by enumerating the answer words.

    IG_a = Σ_r ω_r Σ_w p_r(w) log [p_r(w) / p̄(w)] with p̄ = Σ_r ω_r p_r: the paper's
    IG(Z; W_a | W_{n_0}) with the expectation over the answer taken exactly instead of by
    pseudo-answers.

    Parameters
    ----------
    pred : array of shape (R, A, W)
        p_r(w_a = w).
    weights : array of shape (R,)
        Normalised particle weights.

    Returns
    -------
    array of shape (A,)
    """
    return _exact_ig(pred, weights, np.einsum("r,raw->aw", weights, pred))


def _exact_ig(pred: np.ndarray, weights: np.ndarray, mix: np.ndarray) -> np.ndarray:
    """:func:`exact_ig` given p̄ = ``mix`` (A, W), a block of candidates at a time.

    Each candidate's IG is computed from its own column alone, so the blocks give the
    numbers of one pass; the temporary of a block stays in cache instead of a second
    (R, A, W) array.
    """
    R, A, W = pred.shape
    size = max(1, _IG_BLOCK_ELEMENTS // max(1, R * W))
    ig = np.empty(A)
    for lo in range(0, A, size):
        p = pred[:, lo : lo + size]
        terms = np.maximum(p, _TINY)
        np.log(terms, out=terms)
        terms -= np.log(np.maximum(mix[lo : lo + size], _TINY))[None]
        terms *= p
        ig[lo : lo + size] = np.einsum("r,raw->a", weights, terms)
    return np.maximum(ig, 0.0)


def hybrid_utility(pred: np.ndarray, weights: np.ndarray, ig_weight: float = 1.0) -> np.ndarray:
    """Exact IG plus the probability that the current guess about the object is wrong.

    U_a = ig_weight · IG_a + 1 − max_w p̄(w_a = w). IG_a is what the answer teaches about the
    particles — which clustering, which weights — and is ≈ 0 for an object whose concept has
    no answer yet, since every particle predicts it equally uniformly. 1 − max_w p̄(w_a = w)
    is the expected number of owners the answer corrects on the object itself, largest
    exactly there. One nat counts as one object (``ig_weight`` = 1: the saving is flat
    between weights 0.5 and 2, docs/improvements.md).

    Parameters
    ----------
    pred : array of shape (R, A, W)
    weights : array of shape (R,)
    ig_weight : float
        Objects one nat of IG is worth.

    Returns
    -------
    array of shape (A,)
    """
    mix = np.einsum("r,raw->aw", weights, pred)
    ig = _exact_ig(pred, weights, mix)
    if ig_weight != 1.0:
        ig = ig_weight * ig
    return ig + (1.0 - mix.max(axis=1))


def paper_ig(
    rng: np.random.Generator, pred: np.ndarray, weights: np.ndarray, n_samples: int
) -> np.ndarray:
    """The paper's IG estimator with J pseudo-answers per particle and candidate, divided by J.

    IG_a ≈ Σ_r ω_r (1/J) Σ_j log [p_r(W_a^{rj}) / Σ_r' ω_r' p_r'(W_a^{rj})] with
    W_a^{rj} ~ p_r(w_a) — the paper's approximation of IG(Z; W_a | W_{n_0}) (its sum over j
    has no 1/J). The pseudo-answers are drawn by inverting each p_r's cumulative sum with one
    uniform number per (r, a, j).

    Parameters
    ----------
    rng : numpy.random.Generator
    pred : array of shape (R, A, W)
    weights : array of shape (R,)
    n_samples : int
        J (the paper: 10).

    Returns
    -------
    array of shape (A,)
    """
    if n_samples < 1:
        raise ValueError("the number of pseudo-answers J must be at least 1")
    R, A, W = pred.shape
    mix = np.einsum("r,raw->aw", weights, pred)
    cdf = np.cumsum(pred, axis=2)
    u = rng.random((R, A, n_samples)) * cdf[:, :, -1:]
    # the draw is how many cdf values lie below u; u ≤ cdf[W-1] never counts the last one
    draws = np.zeros((R, A, n_samples), dtype=np.intp)
    for w in range(W - 1):
        draws += cdf[:, :, w : w + 1] < u
    log_p = np.log(np.maximum(pred, _TINY)).ravel()[draws + W * np.arange(R * A).reshape(R, A, 1)]
    log_mix = np.log(np.maximum(mix, _TINY)).ravel()[draws + W * np.arange(A).reshape(1, A, 1)]
    return np.einsum("r,ra->a", weights, (log_p - log_mix).mean(axis=2))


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


class UtilitySelector:
    """A selector that scores every candidate and takes the best (ties: seeded).

    Subclasses implement :meth:`utilities`; ``maximise = False`` takes the lowest instead.
    """

    maximise = True

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        raise NotImplementedError

    def query(
        self, rng: np.random.Generator, context: SelectionContext, return_utilities: bool = False
    ) -> int | tuple[int, np.ndarray]:
        utilities = self.utilities(rng, context)
        index, _ = rand_argmax(rng, utilities if self.maximise else -utilities)
        return (index, utilities) if return_utilities else index


class PaperIG(UtilitySelector):
    """``paper-ig``: a* = argmax_a IG_a with the paper's J-sample estimator (:func:`paper_ig`)."""

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        return paper_ig(rng, context.pred, context.weights, context.n_samples)


class ExactIG(UtilitySelector):
    """``exact-ig``: a* = argmax_a IG_a, the IG enumerated over the answers (:func:`exact_ig`)."""

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        return exact_ig(context.pred, context.weights)


class IGMin(ExactIG):
    """``ig-min`` (the paper's baseline): the candidate with the lowest exact IG."""

    maximise = False


class RandomSelector:
    """``random`` (the paper's baseline): uniform over the candidates; utility 1/A each."""

    def query(
        self, rng: np.random.Generator, context: SelectionContext, return_utilities: bool = False
    ) -> int | tuple[int, np.ndarray]:
        A = context.n_candidates
        index = int(rng.integers(A))
        return (index, np.full(A, 1.0 / A)) if return_utilities else index


class Hybrid(UtilitySelector):
    """``hybrid``: exact IG plus the chance the current guess is wrong (:func:`hybrid_utility`).

    Parameters
    ----------
    ig_weight : float
        Objects one nat of IG is worth (1 for the built-in).
    """

    def __init__(self, ig_weight: float = 1.0):
        self.ig_weight = float(ig_weight)

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        return hybrid_utility(context.pred, context.weights, self.ig_weight)


class Lookahead(UtilitySelector):
    """``lookahead`` / ``expected-accuracy``: the expected improvement of every owner marginal
    after the answer (:func:`lookahead_gain`); reads ``context.lookahead``.

    Parameters
    ----------
    criterion : {"entropy", "accuracy"}
    """

    def __init__(self, criterion: str = "entropy"):
        if criterion not in ("entropy", "accuracy"):
            raise ValueError(
                f"unknown look-ahead criterion {criterion!r} (expected entropy or accuracy)"
            )
        self.criterion = criterion

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        m = context.lookahead
        return lookahead_gain(
            context.weights,
            context.pred,
            m.q_all,
            m.counts,
            m.concepts,
            np.asarray(context.candidates),
            m.word_probs,
            criterion=self.criterion,
            local=m.local,
            elimination=m.elimination,
        )


# -- the registry ----------------------------------------------------------------------------
_BUILTINS: dict[str, Selector] = {
    "paper-ig": PaperIG(),
    "exact-ig": ExactIG(),
    "ig-min": IGMin(),
    "random": RandomSelector(),
    "lookahead": Lookahead("entropy"),
    "expected-accuracy": Lookahead("accuracy"),
    "hybrid": Hybrid(),
}
_registered: dict[str, Selector] = {}  # register_selector and loaded plugins
_entry_points: dict[str, EntryPoint] | None = None  # discovered, not yet loaded


def _plugin_label(ep: EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return f"{ep.value} from {dist.name}" if dist is not None else ep.value


def _discovered() -> dict[str, EntryPoint]:
    """The entry points of group ``actowl.selectors``, read once (nothing is imported)."""
    global _entry_points
    if _entry_points is None:
        from importlib import metadata

        found: dict[str, EntryPoint] = {}
        for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
            if ep.name in _BUILTINS:
                raise SelectorError(
                    f"selector plugin {ep.name!r} ({_plugin_label(ep)}) takes the name of a "
                    "built-in selector"
                )
            if ep.name in found and found[ep.name].value != ep.value:
                raise SelectorError(
                    f"selector plugin {ep.name!r} is declared twice ({_plugin_label(found[ep.name])}"
                    f" and {_plugin_label(ep)})"
                )
            found[ep.name] = ep
        _entry_points = found
    return _entry_points


def _as_selector(name: str, obj: Any) -> Selector:
    if isinstance(obj, type):
        obj = obj()
    if not callable(getattr(obj, "query", None)):
        raise SelectorError(
            f"selector {name!r} has no query(rng, context, return_utilities=False) method"
        )
    return obj


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return f"{type(exc).__name__}: {text.splitlines()[0]}" if text else type(exc).__name__


class _Plugin:
    """A selector from an entry point: its failures become one-line :class:`SelectorError`."""

    def __init__(self, name: str, selector: Selector):
        self.name = name
        self.selector = selector

    def query(
        self, rng: np.random.Generator, context: SelectionContext, return_utilities: bool = False
    ) -> Any:
        try:
            return self.selector.query(rng, context, return_utilities=return_utilities)
        except Exception as exc:
            raise SelectorError(
                f"selector plugin {self.name!r} failed: {_first_line(exc)}"
            ) from None


def register_selector(name: str, selector: Any) -> None:
    """Make ``selector`` available as ``name`` (for ``LearnerConfig(selector=name)``).

    Parameters
    ----------
    name : str
        A new name: a built-in's, an installed plugin's or an earlier registration's is refused.
    selector : object with ``query(rng, context, return_utilities=False)``, or a class whose
        no-argument instance is one.

    Raises
    ------
    SelectorError
    """
    if not isinstance(name, str) or not name or name != name.strip() or " " in name:
        raise SelectorError(f"a selector name must be a non-empty word, not {name!r}")
    if name in _BUILTINS or name in _registered or name in _discovered():
        raise SelectorError(f"selector {name!r} is already registered")
    _registered[name] = _as_selector(name, selector)


def available_selectors() -> tuple[str, ...]:
    """Every selector name: the built-ins, then registered ones, then installed plugins."""
    names = [*_BUILTINS, *_registered]
    return tuple(names + sorted(n for n in _discovered() if n not in _registered))


def get_selector(name: str) -> Selector:
    """The selector called ``name``, importing its plugin on first use.

    Raises
    ------
    SelectorError
        For an unknown name (the message lists the available ones) or a plugin that cannot
        be loaded (the message names it).
    """
    found = _BUILTINS.get(name) or _registered.get(name)
    if found is not None:
        return found
    ep = _discovered().get(name)
    if ep is None:
        raise SelectorError(
            f"unknown selector {name!r} (expected one of {', '.join(available_selectors())})"
        )
    try:
        obj = _as_selector(name, ep.load())
    except Exception as exc:
        raise SelectorError(
            f"selector plugin {name!r} ({_plugin_label(ep)}) failed to load: {_first_line(exc)}"
        ) from None
    plugin = _Plugin(name, obj)
    _registered[name] = plugin
    return plugin


def _checked(name: str, result: Any, n_candidates: int) -> tuple[int, np.ndarray]:
    """The (index, utilities) a non-built-in selector returned, or a one-line error."""
    try:
        index, utilities = result
        utilities = np.asarray(utilities, dtype=float)
    except (TypeError, ValueError):
        raise SelectorError(
            f"selector {name!r} must return (index, utilities) when asked for its utilities"
        ) from None
    if not isinstance(index, int | np.integer) or not 0 <= int(index) < n_candidates:
        raise SelectorError(
            f"selector {name!r} chose {index!r}, not a candidate position 0..{n_candidates - 1}"
        )
    if utilities.shape != (n_candidates,) or np.isnan(utilities).any():
        raise SelectorError(
            f"selector {name!r} returned utilities of shape {utilities.shape} "
            f"(expected ({n_candidates},), no NaN)"
        )
    return int(index), utilities


def choose(rng: np.random.Generator, name: str, context: SelectionContext) -> Selection:
    """Apply the selector called ``name``: the chosen candidate, every utility, the tie count."""
    selector = get_selector(name)
    result = selector.query(rng, context, return_utilities=True)
    if name in _BUILTINS:
        index, utilities = result
    else:
        index, utilities = _checked(name, result, context.n_candidates)
    return Selection(int(index), utilities, tie_count(utilities, int(index)))


def select(
    rng: np.random.Generator,
    selector: str,
    pred: np.ndarray,
    weights: np.ndarray,
    *,
    n_samples: int = 10,
) -> Selection:
    """:func:`choose` on bare arrays (candidates 0..A-1, no look-ahead model)."""
    return choose(
        rng, selector, SelectionContext(np.arange(pred.shape[1]), pred, weights, n_samples)
    )


def _entropy(p: np.ndarray, axis: int = -1) -> np.ndarray:
    terms = np.maximum(p, _TINY)  # −Σ p log p with one temporary
    np.log(terms, out=terms)
    terms *= p
    return -np.sum(terms, axis=axis)


def lookahead_gain(
    weights: np.ndarray,
    pred: np.ndarray,
    q_all: np.ndarray,
    counts: np.ndarray,
    c_cand: np.ndarray,
    cand_index: np.ndarray,
    word_probs: Callable[[np.ndarray], np.ndarray],
    *,
    criterion: str = "entropy",
    local: bool = False,
    elimination: tuple[float, float] | None = None,
    chunk: int | None = None,
    object_block: int | None = None,
) -> np.ndarray:
    """Expected improvement of every object's owner marginal after each candidate's answer.

    For candidate a and each possible answer w, the particles are reweighted by p_r(w) and
    the answer counts of the concept a sits in (in each particle) gain w; the table p(u | l)
    is recomputed from the new counts with ``word_probs`` — so an answer moves a's
    cluster-mates and, with the elimination prior, also tells the concepts without an
    answer that w is taken. The new marginal of object m is

        P'_m(u | a, w) = Σ_r ω'_r Σ_l q_m[r, l] p'_{r,a,w}(u | l),   ω'_r ∝ ω_r p_r(w),

    and a itself becomes certain. With ``criterion="entropy"`` the gain is
    Σ_m H(P_m) − Σ_w p̄(w) Σ_m H(P'_m(· | a, w)) in nats; with ``"accuracy"`` it is the
    expected increase of Σ_m max_u P_m(u), the expected number of objects whose most probable
    owner is right.

    p'_{r,a,w} depends on a only through its concept c = C_a^r, so without ``local`` the
    table is computed once per (r, c, w) and so is Y[r, c, w] = Σ_l q[r, ·, l] p'(· | l);
    P' is then Σ_r ω'_r Y[r, C_a^r, w], one matrix product per answer word.

    Parameters
    ----------
    weights : (R,)
    pred : (R, A, W)
        p_r(w_a = w) for the candidates.
    q_all : (R, N, L)
        p(C_m = l | ...) for every object (the read-out's conditional).
    counts : (R, L, W)
        Answer counts per concept in every particle.
    c_cand : (R, A) of int
        The concept of each candidate in each particle.
    cand_index : (A,) of int
        The candidates' object indices (0..N-1).
    word_probs : callable
        counts of shape (..., L, W) → p(u | l) of the same shape (the read-out's table,
        :func:`actowl.core.predictive.word_probabilities`).
    criterion : {"entropy", "accuracy"}
    local : bool
        True when ``word_probs`` computes each concept's row from that row's counts alone
        (no elimination prior): only the row of a's concept changes, which is cheaper.
    elimination : (float, float), optional
        (β, s) when ``word_probs`` is the elimination prior's table of strength s > 0. An
        answer then changes the rows of the other concepts only through the claims, by
        rules few enough to sum over particles rather than (particle, concept) pairs
        (:func:`_lookahead_with_claims`). Without it (and without ``local``) the table
        is recomputed with ``word_probs`` for every (particle, concept, answer).
    chunk : int, optional
        Candidates per vectorised block (default: as many as fit in about 16 M numbers).
    object_block : int, optional
        Without ``local``: objects m per block of Y (default: as many as fit in about 16 M
        numbers); the score is a sum over objects, so blocks add up.

    Returns
    -------
    (A,)
    """
    if criterion not in ("entropy", "accuracy"):
        raise ValueError(
            f"unknown look-ahead criterion {criterion!r} (expected entropy or accuracy)"
        )
    R, A, W = pred.shape
    N = q_all.shape[1]

    def score(P: np.ndarray) -> np.ndarray:
        if criterion == "entropy":
            return -_entropy(P).sum(axis=-1)
        return P.max(axis=-1).sum(axis=-1)

    pw = word_probs(counts)  # (R, L, W)
    if elimination is not None:
        if local:
            raise ValueError(
                "local and elimination exclude each other: with elimination an "
                "answer changes the rows of other concepts"
            )
        if elimination[1] <= 0.0:
            raise ValueError(
                f"the elimination strength must be positive, not {elimination[1]!r} "
                "(without elimination the table is local)"
            )
        events = claim_events(counts, *elimination)
        if _claims_pay_off(events, c_cand):
            base = np.matmul(q_all, pw)  # (R, N, W)
            now = score(np.einsum("r,rmu->mu", weights, base))
            mix = np.einsum("r,raw->aw", weights, pred)  # (A, W)
            w_new = weights[:, None, None] * pred / np.maximum(mix, _TINY)[None]  # (R, A, W)
            return _lookahead_with_claims(
                w_new, mix, q_all, counts, pw, base, c_cand, cand_index, word_probs, events,
                score, float(now), chunk, object_block,
            )  # fmt: skip
    base = np.einsum("rml,rlu->rmu", q_all, pw)  # (R, N, W)
    now = score(np.einsum("r,rmu->mu", weights, base))
    if not local:
        mix = np.einsum("r,raw->aw", weights, pred)  # (A, W)
        w_new = weights[:, None, None] * pred / np.maximum(mix, _TINY)[None]  # (R, A, W)
        return _lookahead_by_concept(
            w_new, mix, q_all, counts, c_cand, cand_index, word_probs, score, float(now), chunk,
            object_block,
        )  # fmt: skip
    eye = np.eye(W)
    if chunk is None:
        chunk = max(1, int(16_000_000 // max(1, R * W * N * W)))
    out = np.empty(A)
    rows = np.arange(R)[:, None]
    for start in range(0, A, chunk):
        sl = slice(start, min(A, start + chunk))
        c = c_cand[:, sl]  # (R, a)
        a_n = c.shape[1]
        mix = np.einsum("r,raw->aw", weights, pred[:, sl])  # (a, W)
        wn = weights[:, None, None] * pred[:, sl] / np.maximum(mix, _TINY)[None]  # (R, a, W)
        # Σ_r ω'_r base_r as one matrix product (BLAS): (aW, NU)
        after = (wn.reshape(R, a_n * W).T @ base.reshape(R, N * W)).reshape(a_n, W, N, W)
        # only the row of a's concept changes: (R, a, W, U)
        row = counts[rows, c][:, :, None, None, :]  # (R, a, 1, 1, U)
        delta = (word_probs(row + eye[:, None, :]) - word_probs(row))[:, :, :, 0, :]
        g = q_all[rows[:, :, None], np.arange(N)[None, None, :], c[:, :, None]]  # (R, a, N)
        wd = (wn[..., None] * delta).transpose(1, 0, 2, 3).reshape(a_n, R, W * W)
        after += (g.transpose(1, 2, 0) @ wd).reshape(a_n, N, W, W).transpose(0, 2, 1, 3)
        own = cand_index[sl]
        after[np.arange(a_n), :, own] = eye[0]  # the asked object becomes certain
        out[sl] = np.einsum("aw,aw->a", mix, score(after)) - now
    return out


def _lookahead_by_concept(
    w_new: np.ndarray,
    mix: np.ndarray,
    q_all: np.ndarray,
    counts: np.ndarray,
    c_cand: np.ndarray,
    cand_index: np.ndarray,
    word_probs: Callable[[np.ndarray], np.ndarray],
    score: Callable[[np.ndarray], np.ndarray],
    now: float,
    chunk: int | None,
    object_block: int | None,
) -> np.ndarray:
    """:func:`lookahead_gain` when an answer may change every row of p(u | l).

    Works on the (particle, concept) pairs some candidate sits in; the table after each
    answer is computed once per distinct (count matrix, concept), since resampled particles
    share their counts.
    """
    R, A, W = w_new.shape
    N, L = q_all.shape[1], q_all.shape[2]
    eye = np.eye(W)
    pairs, slot = np.unique(np.arange(R)[:, None] * L + c_cand, return_inverse=True)
    slot = slot.reshape(R, A)  # the pair of candidate a in particle r
    K = pairs.size
    pair_r, pair_c = pairs // L, pairs % L
    distinct, which = np.unique(counts.reshape(R, L * W), axis=0, return_inverse=True)
    keys, key_of = np.unique(which.reshape(-1)[pair_r] * L + pair_c, return_inverse=True)
    T = keys.size
    # p'(u | l) after answer w about an object of the key's concept: (T, w, l, u)
    new = np.broadcast_to(distinct[keys // L].reshape(T, 1, L, W), (T, W, L, W)).copy()
    new[np.arange(T)[:, None], np.arange(W)[None, :], (keys % L)[:, None], :] += eye
    table = word_probs(new).transpose(0, 1, 3, 2)[key_of.reshape(-1)].reshape(K, W * W, L)
    q_t = q_all.transpose(0, 2, 1)[pair_r]  # (K, L, N)
    if object_block is None:
        object_block = max(1, int(16_000_000 // max(1, K * W * W)))
    if chunk is None:
        chunk = max(1, int(4_000_000 // max(1, W * K + W * W * object_block)))
    expected = np.zeros((A, W))  # Σ_m score of P'_m(· | a, w)
    for m0 in range(0, N, object_block):
        mb = min(N, m0 + object_block) - m0
        # Y[k, w, u, m] = Σ_l p'_{k,w}(u | l) q[r_k, m, l]
        Y = np.matmul(table, q_t[:, :, m0 : m0 + mb]).reshape(K, W, W, mb)
        for start in range(0, A, chunk):
            a_n = min(A, start + chunk) - start
            sl = slice(start, start + a_n)
            # M[w, a, k] = ω'_r(a, w) at the pair k = (r, C_a^r)
            M = np.zeros((W, a_n, K))
            M[:, np.arange(a_n)[None, :], slot[:, sl]] = w_new[:, sl].transpose(2, 0, 1)
            after = np.empty((a_n, W, mb, W))
            for w in range(W):
                part = M[w] @ Y[:, w].reshape(K, W * mb)
                after[:, w] = part.reshape(a_n, W, mb).transpose(0, 2, 1)
            own = cand_index[sl] - m0
            here = np.flatnonzero((own >= 0) & (own < mb))
            after[here[:, None], np.arange(W)[None, :], own[here][:, None]] = eye[0]
            expected[sl] += score(after)
    return np.einsum("aw,aw->a", mix, expected) - now


@dataclass(frozen=True)
class ClaimEvents:
    """How one more answer w about an object of concept c changes the elimination table.

    Arrays over (particle r, concept c, answer w) unless noted. With the elimination prior
    (:func:`actowl.core.predictive.word_probabilities`) each concept with an answer claims
    its most frequent word (the first on ties), and a word that a concept other than l
    claims gets β_lw = β·e^(−s) instead of β in row l. After the answer, row c is
    (n_c + e_w + β_c) / (Z_c + 1): its own β_c depends only on the other rows' claims,
    which do not move. The other rows change only if c's claim moves to w:

    - ``shared``: nobody claimed w: every other row l loses d = β(1 − e^(−s)) at w,
      p'_l − p_l = κ_l (p_l − e_w) with κ_l = d / (Z_l − d);
    - ``single``: one concept j claimed w: row j alone changes so;
    - ``released``: c's old claim was held by at most one other concept, whose rows then
      gain back β at that word (rare): these triples get their table from ``word_probs``.

    Attributes
    ----------
    Z : (R, L)         the table's denominators n_l + Σ_u β_lu now
    kappa : (R, L)     κ_l
    shared, single, released : (R, L, W) of bool
    claimer : (R, W)   the concept claiming each word, where exactly one does
    """

    Z: np.ndarray
    kappa: np.ndarray
    shared: np.ndarray
    single: np.ndarray
    released: np.ndarray
    claimer: np.ndarray


def claim_events(counts: np.ndarray, beta: float, strength: float) -> ClaimEvents:
    """The :class:`ClaimEvents` of answer counts of shape (R, L, W)."""
    W = counts.shape[-1]
    words = np.arange(W)
    top = np.argmax(counts, axis=-1)  # (R, L)
    has = np.take_along_axis(counts, top[..., None], axis=-1)[..., 0] > 0
    claim = (top[..., None] == words) & has[..., None]  # (R, L, W)
    claimed = claim.sum(axis=1)  # (R, W)
    b = np.where(claimed[:, None, :] > claim, beta * np.exp(-strength), beta)
    Z = counts.sum(axis=-1) + b.sum(axis=-1)
    d = -beta * np.expm1(-strength)
    # c's claim after one more answer w, and whether it moves (to w)
    after = np.argmax(counts[:, :, None, :] + np.eye(W), axis=-1)  # (R, L, W)
    moves = (after == words) & ~(has[..., None] & (top[..., None] == words))
    held = np.take_along_axis(claimed, top, axis=1)  # claimers of c's current claim
    return ClaimEvents(
        Z=Z,
        kappa=d / (Z - d),
        shared=moves & (claimed[:, None, :] == 0),
        single=moves & (claimed[:, None, :] == 1),
        released=moves & (has & (held <= 2))[..., None],
        claimer=np.argmax(claim, axis=1),
    )


def _claims_pay_off(ev: ClaimEvents, c_cand: np.ndarray) -> bool:
    """Whether :func:`_lookahead_with_claims` takes fewer multiply-adds than the table path.

    Per object, answer and candidate, the claim path sums over the R particles once for the
    base, row c's term and, where they occur, the shared and single terms, plus once per
    released triple; the table path sums over the K (particle, concept) pairs the
    candidates sit in, after building each pair's Y (K·W·W·L per object). Both give the
    same numbers up to rounding, so the choice only moves time: many released triples
    (concepts with one answer, whose word an answer ties and takes) favour the tables.
    """
    R, A = c_cand.shape
    L = ev.shared.shape[1]
    rows = np.arange(R)[:, None]
    used = np.zeros((R, L), dtype=bool)
    used[rows, c_cand] = True
    terms = 2 + int(ev.shared[rows, c_cand].any()) + int(ev.single[rows, c_cand].any())
    released = int(np.count_nonzero(ev.released & used[..., None]))
    pairs = int(np.count_nonzero(used))
    return A * (terms * R + released) <= pairs * (A + L)


def _lookahead_with_claims(
    w_new: np.ndarray,
    mix: np.ndarray,
    q_all: np.ndarray,
    counts: np.ndarray,
    pw: np.ndarray,
    base: np.ndarray,
    c_cand: np.ndarray,
    cand_index: np.ndarray,
    word_probs: Callable[[np.ndarray], np.ndarray],
    ev: ClaimEvents,
    score: Callable[[np.ndarray], np.ndarray],
    now: float,
    chunk: int | None,
    object_block: int | None,
) -> np.ndarray:
    """:func:`lookahead_gain` with the elimination table, as sums over particles.

    With Y_r = Σ_l q[r, ·, l] ⊗ p'_r(· | l) the marginal after answer w about a is
    P' = Σ_r ω'_r Y_r, and by :class:`ClaimEvents` Y_r is, with c = C_a^r,

        base_r + q_c ⊗ s (e_w − p_c)                       s = 1/(Z_c + 1) [+ κ_c if shared]
               [+ Σ_l κ_l q_l ⊗ p_l − (Σ_l κ_l q_l) ⊗ e_w  if shared]
               [+ κ_j q_j ⊗ (p_j − e_w)                    if single, j = the claimer of w]

    (the shared sum runs over every row, and row c's share comes back in s). Each term is
    a product over the R particles — the base and shared sums one matrix product, the
    q_c and q_j terms one per candidate or per answer — instead of over the K (particle,
    concept) pairs. Released triples are summed from their full table
    (``word_probs``), over the pairs that have one.
    """
    R, A, W = w_new.shape
    N, L = q_all.shape[1], q_all.shape[2]
    eye = np.eye(W)
    rows = np.arange(R)[:, None]
    released = ev.released[rows, c_cand]  # (R, A, W)
    w_main = np.where(released, 0.0, w_new)
    j = ev.claimer  # (R, W)
    # the weights of each term, answers first: (W, A, R)
    w_shared = (w_main * ev.shared[rows, c_cand]).transpose(2, 1, 0)
    w_single = (w_main * ev.single[rows, c_cand]).transpose(2, 1, 0) * ev.kappa[rows, j].T[:, None]
    has_shared, has_single = bool(w_shared.any()), bool(w_single.any())
    lhs = w_main.transpose(2, 1, 0)
    if has_shared:
        lhs = np.concatenate([lhs, w_shared], axis=2)
    # row c's term q_c ⊗ s (e_w − p_c), candidates first: −s p_c as (A, R, W, U); s e_w
    # joins the other terms at u = w
    s_c = (1.0 / (ev.Z + 1.0))[..., None] + ev.shared * ev.kappa[..., None]
    coef_c = (w_main * s_c[rows, c_cand]).transpose(1, 2, 0)  # (A, W, R)
    p_c = pw[rows, c_cand].transpose(1, 0, 2)  # (A, R, U)
    p_j = pw[rows, j].transpose(1, 0, 2)  # (W, R, U): the claimer's row
    kq = q_all * ev.kappa[:, None, :]  # (R, N, L)
    # released triples (r, c, w) that a candidate reads: summed from their full table
    used = np.zeros((R, L), dtype=bool)
    used[rows, c_cand] = True
    triples = np.nonzero(ev.released & used[..., None])
    if object_block is None:
        object_block = max(1, int(4_000_000 // max(1, 2 * R * W * W)))
    if chunk is None:
        chunk = max(1, int(4_000_000 // max(1, W * W * (min(N, object_block) + R))))
    expected = np.zeros((W, A))  # Σ_m score of P'_m(· | a, w)
    for m0 in range(0, N, object_block):
        mb = min(N, m0 + object_block) - m0
        blk = slice(m0, m0 + mb)
        q_t = q_all[:, blk].transpose(0, 2, 1)  # (R, L, mb)
        # [base_r; Σ_l κ_l q_l ⊗ p_l], and Σ_l κ_l q_l, which the shared term takes at u = w
        stack = np.empty((2 * R if has_shared else R, mb, W))
        stack[:R] = base[:, blk]
        if has_shared:
            np.matmul(kq[:, blk], pw, out=stack[R:])
        stack = stack.reshape(-1, mb * W)
        g = kq[:, blk].sum(axis=2)  # (R, mb)
        if has_single:
            q_j = q_t[rows, j].transpose(1, 0, 2)  # (W, R, mb)
            x_j = np.multiply(q_j[..., None], p_j[:, :, None, :]).reshape(W, R, mb * W)
        for start in range(0, A, chunk):
            a_n = min(A, start + chunk) - start
            sl = slice(start, start + a_n)
            flat = (lhs[:, sl].reshape(W * a_n, -1) @ stack).reshape(W, a_n, mb * W)
            lost = np.matmul(w_shared[:, sl], g)  # (W, a, mb)
            if has_single:  # κ_j q_j ⊗ (p_j − e_w)
                flat += np.matmul(w_single[:, sl], x_j)
                lost += np.matmul(w_single[:, sl], q_j)
            after = flat.reshape(W, a_n, mb, W)
            if triples[0].size:
                _add_released(after, triples, sl, c_cand, w_new, counts, q_all[:, blk], word_probs)
            g_c = q_t[rows, c_cand[:, sl]].transpose(1, 0, 2)  # (a, R, mb)
            lost -= np.matmul(coef_c[sl], g_c).transpose(1, 0, 2)
            for w in range(W):
                after[w, :, :, w] -= lost[w]
            x_c = np.multiply(-coef_c[sl].transpose(0, 2, 1)[..., None], p_c[sl, :, None, :])
            own_row = g_c.transpose(0, 2, 1) @ x_c.reshape(a_n, R, W * W)  # (a, mb, W·U)
            after += own_row.reshape(a_n, mb, W, W).transpose(2, 0, 1, 3)
            own = cand_index[sl] - m0
            here = np.flatnonzero((own >= 0) & (own < mb))
            after[:, here, own[here]] = eye[0]  # the asked object becomes certain
            expected[:, sl] += score(after)
    return np.einsum("aw,wa->a", mix, expected) - now


def _add_released(
    after: np.ndarray,
    triples: tuple[np.ndarray, ...],
    sl: slice,
    c_cand: np.ndarray,
    w_new: np.ndarray,
    counts: np.ndarray,
    q_block: np.ndarray,
    word_probs: Callable[[np.ndarray], np.ndarray],
) -> None:
    """Add Σ ω'_r Y_r over the released triples that candidates ``sl`` read to ``after``.

    ``after`` has shape (W, a, m, U) for the candidates ``sl`` and the objects of ``q_block``
    (R, m, L); Y_r = Σ_l q[r, ·, l] ⊗ p'(· | l) from the table ``word_probs`` gives after the
    answer. Batches of triples keep the temporaries bounded.
    """
    W, a_n, mb, _ = after.shape
    L = counts.shape[1]
    r_t, c_t, w_t = triples
    t_of, a_of = np.nonzero(c_cand[:, sl][r_t] == c_t[:, None])  # (triple, candidate) pairs
    if not t_of.size:
        return
    flat = after.reshape(W * a_n, mb * W)
    batch = max(1, int(_RELEASED_BATCH_ELEMENTS // max(1, W * a_n + L * W + mb * W)))
    for b0 in range(0, r_t.size, batch):
        tb = np.arange(b0, min(r_t.size, b0 + batch))
        pick = (t_of >= b0) & (t_of < b0 + tb.size)
        if not pick.any():
            continue
        new = counts[r_t[tb]].copy()
        new[np.arange(tb.size), c_t[tb], w_t[tb]] += 1.0
        y = np.matmul(q_block[r_t[tb]], word_probs(new)).reshape(tb.size, mb * W)
        t, a = t_of[pick], a_of[pick]
        m = np.zeros((W, a_n, tb.size))
        m[w_t[t], a, t - b0] = w_new[r_t[t], sl.start + a, w_t[t]]
        flat += m.reshape(W * a_n, tb.size) @ y

"""Choosing the next question: selectors, the context they read, and their registry.

A selector maps what the particles predict about every candidate's answer to one utility
per candidate and picks one; ties are broken with the seeded generator, never by position
(docs/method.md). Selectors follow one small protocol (:class:`Selector`)::

    index = selector.query(rng, context)
    index, utilities = selector.query(rng, context, return_utilities=True)

where ``context`` is a :class:`SelectionContext`. The built-ins are ``paper-ig`` (the
paper's estimator), ``exact-ig``, ``ig-min``, ``random``, ``lookahead``,
``expected-accuracy``, ``hybrid`` and ``epig``. More come from :func:`register_selector` or from an
installed package that declares an entry point in the group ``actowl.selectors``::

    [project.entry-points."actowl.selectors"]
    my-selector = "my_package.selectors:MySelector"

(an object with a ``query`` method, or a class whose no-argument instance is one). Entry
points are read the first time a name is not a built-in or the list of names is asked for,
and a plugin is imported only when it is used. A selector reads one predictive row per
candidate unless it declares ``by_kind = True``: then it may be given one row per kind of
alike candidates (:attr:`SelectionContext.kinds`), as exact IG and hybrid are.

Information gain is a mutual information between the particle identity Z and the answer W_a,
in nats:

    exact:  IG_a = Σ_r ω_r Σ_w p_r(w) log [p_r(w) / p̄(w)],   p̄ = Σ_r ω_r p_r
    paper:  IG_a = Σ_r ω_r (1/J) Σ_j log [p_r(W^{rj}) / p̄(W^{rj})],   W^{rj} ~ p_r

The paper's equation sums over j without 1/J; dividing by J makes the estimate a mutual
information that does not grow with J and converges to the exact value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from actowl.core.predictive import concept_claims
from actowl.core.reduce import max_last, sum_last

# defined without numpy (the settings and --help read it)
from actowl.policies.kinds import MAX_TARGETS, epig
from actowl.policies.spec import SELECTORS as SELECTORS
from actowl.policies.ties import TIE_TOLERANCE as TIE_TOLERANCE
from actowl.policies.ties import rand_argmax as rand_argmax
from actowl.policies.ties import tie_count as tie_count

if TYPE_CHECKING:
    from importlib.metadata import EntryPoint

#: The look-ahead selectors and the criterion of :func:`lookahead_gain` each uses.
LOOKAHEADS = {"lookahead": "entropy", "expected-accuracy": "accuracy"}
#: The entry-point group through which installed packages add selectors.
ENTRY_POINT_GROUP = "actowl.selectors"
#: Elements of the (R, block, W) temporary of :func:`exact_ig` (1.3 million: 10 MB).
_IG_BLOCK_ELEMENTS = 1_300_000
_TINY = 1e-300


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
        The answer predictive p_r(w_a = w) of every particle and candidate. For a large one
        the learner reuses its memory at the next question: a selector that keeps it past
        its call keeps a copy.
    weights : (R,)
        Normalised particle weights ω_r.
    n_samples : int
        J, the pseudo-answers per particle and candidate of the paper's estimator.
    model : callable, optional
        Builds the :class:`LookaheadModel`; called once, the first time
        :attr:`lookahead` is read, so that selectors that do not need it never pay for it.
    kinds : (A,) of int, optional
        Candidates of one kind are alike to every particle, so their predictive rows are the
        same (:func:`actowl.core.predictive.answer_predictive_by_kind`); ``pred`` then holds
        one row per kind, shape (R, G, W), and candidate a's row is ``pred[:, kinds[a]]``.
        Only selectors whose ``by_kind`` is true read such a context; :func:`choose` gives
        every other selector :meth:`expanded`, one row per candidate.
    """

    candidates: np.ndarray
    pred: np.ndarray
    weights: np.ndarray
    n_samples: int = 10
    model: Callable[[], LookaheadModel] | None = field(default=None, repr=False, compare=False)
    kinds: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.pred.ndim != 3:
            raise ValueError(f"pred must have shape (R, A, W), not {self.pred.shape}")
        R, rows, _ = self.pred.shape
        A = rows if self.kinds is None else int(np.size(self.kinds))
        if A == 0:
            raise ValueError("no candidates to choose from")
        if self.kinds is not None and (
            np.shape(self.kinds) != (A,)
            or not np.issubdtype(np.asarray(self.kinds).dtype, np.integer)
            or int(np.min(self.kinds)) < 0
            or int(np.max(self.kinds)) >= rows
        ):
            raise ValueError(f"kinds must be one integer in 0..{rows - 1} per candidate")
        if np.shape(self.candidates) != (A,):
            raise ValueError(f"{A} candidates in pred but {np.size(self.candidates)} indices")
        if np.shape(self.weights) != (R,):
            raise ValueError(f"{R} particles in pred but {np.size(self.weights)} weights")
        if self.n_samples < 1:
            raise ValueError("the number of pseudo-answers J must be at least 1")

    @property
    def n_candidates(self) -> int:
        return int(self.pred.shape[1] if self.kinds is None else np.size(self.kinds))

    def expanded(self) -> SelectionContext:
        """This context with one predictive row per candidate (itself without ``kinds``)."""
        if self.kinds is None:
            return self
        return replace(self, pred=np.take(self.pred, self.kinds, axis=1), kinds=None)

    def per_candidate(self, values: np.ndarray) -> np.ndarray:
        """Values computed on ``pred``'s rows (A or G of them), one per candidate."""
        return values if self.kinds is None else values[self.kinds]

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
    return ig + (1.0 - max_last(mix))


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
    draws = np.zeros((R, A, n_samples), dtype=np.min_scalar_type(W))  # a word index fits
    below = np.empty((R, A, n_samples), dtype=bool)
    for w in range(W - 1):
        draws += np.less(cdf[:, :, w : w + 1], u, out=below)
    log_p = np.log(np.maximum(pred, _TINY)).ravel()[draws + W * np.arange(R * A).reshape(R, A, 1)]
    log_mix = np.log(np.maximum(mix, _TINY)).ravel()[draws + W * np.arange(A).reshape(1, A, 1)]
    # the mean over the J draws as numpy takes it: their sum, divided by J
    return np.einsum("r,ra->a", weights, sum_last(log_p - log_mix) / n_samples)


class UtilitySelector:
    """A selector that scores every candidate and takes the best (ties: seeded).

    Subclasses implement :meth:`utilities`; ``maximise = False`` takes the lowest instead.
    ``by_kind = True`` says that :meth:`utilities` reads a context with ``kinds`` (scores
    each row of ``pred`` from that row alone and maps them with
    :meth:`SelectionContext.per_candidate`).
    """

    maximise = True
    by_kind = False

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

    by_kind = True

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        return context.per_candidate(exact_ig(context.pred, context.weights))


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

    by_kind = True

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        return context.per_candidate(hybrid_utility(context.pred, context.weights, self.ig_weight))


class EPIG(UtilitySelector):
    """``epig``: the expected predictive information gain about the owners of the objects a
    robot may be asked for, uniform over the candidates (:func:`actowl.policies.kinds.epig`;
    with several question kinds the learner weighs it per person-second)."""

    def utilities(self, rng: np.random.Generator, context: SelectionContext) -> np.ndarray:
        pred, A = context.pred, context.n_candidates
        if A <= MAX_TARGETS:
            return epig(pred, pred, context.weights, np.full(A, 1.0 / A))
        pick = rng.choice(A, size=MAX_TARGETS)
        t = np.full(MAX_TARGETS, 1.0 / MAX_TARGETS)
        out = np.empty(A)
        for start in range(0, A, MAX_TARGETS):  # blocks of questions bound the temporary
            part = slice(start, start + MAX_TARGETS)
            out[part] = epig(pred[:, part], pred[:, pick], context.weights, t)
        return out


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
    "epig": EPIG(),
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
        self.by_kind = getattr(selector, "by_kind", False) is True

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


def reads_kinds(selector: str | Selector) -> bool:
    """Whether the selector (or the one called so) reads a context with ``kinds``."""
    if isinstance(selector, str):
        selector = get_selector(selector)
    return getattr(selector, "by_kind", False) is True


def choose(rng: np.random.Generator, name: str, context: SelectionContext) -> Selection:
    """Apply the selector called ``name``: the chosen candidate, every utility, the tie count."""
    selector = get_selector(name)
    if not reads_kinds(selector):
        context = context.expanded()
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
        (:func:`_lookahead_with_claims`), which is taken when it needs fewer multiply-adds
        (:func:`_claims_pay_off`). Otherwise (and without ``local``) the table is
        recomputed with ``word_probs`` for every (particle, concept, answer).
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
            mix, w_new = _weights_after_answers(weights, pred)
            return _lookahead_with_claims(
                w_new, mix, q_all, pw, base, c_cand, cand_index, events, score, float(now),
                chunk, object_block,
            )  # fmt: skip
    base = np.einsum("rml,rlu->rmu", q_all, pw)  # (R, N, W)
    now = score(np.einsum("r,rmu->mu", weights, base))
    if not local:
        mix, w_new = _weights_after_answers(weights, pred)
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


def _weights_after_answers(weights: np.ndarray, pred: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """p̄(w_a = w) of shape (A, W), and the particle weights after each candidate's answer,
    ω'_r = ω_r p_r(w) / p̄(w), of shape (R, A, W)."""
    mix = np.einsum("r,raw->aw", weights, pred)
    return mix, weights[:, None, None] * pred / np.maximum(mix, _TINY)[None]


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
    which do not move. The other rows change only if c's claim moves from t (if any) to w;
    with d = β(1 − e^(−s)), a row l ≠ c loses d at w if nobody but l claimed w (σ_w = 1)
    and gains d at t if nobody but c and l claimed t (σ_t = 1):

        σ = (1, 0): p'_l − p_l = κ⁻_l (p_l − e_w),   κ⁻ = d / (Z_l − d)
        σ = (0, 1): p'_l − p_l = κ⁺_l (e_t − p_l),   κ⁺ = d / (Z_l + d)
        σ = (1, 1): p'_l − p_l = κ⁰_l (e_t − e_w),   κ⁰ = d / Z_l

    σ_w = 1 for every row l ≠ c when nobody claimed w (``bulk_w``), for its claimer alone
    when one concept did (``single_w``); σ_t = 1 for every row l ≠ c when c alone claimed t
    (``bulk_t``), for the other claimer alone when two did (``single_t``).

    Attributes
    ----------
    Z : (R, L)                  the table's denominators n_l + Σ_u β_lu now
    kappa_minus, kappa_plus, kappa_zero : (R, L)
    top : (R, L)                each concept's claim t (0 where it has no answer)
    bulk_w, single_w, bulk_t, single_t : (R, L, W) of bool
    claimer_w : (R, W)          the concept claiming each word, where exactly one does
    claimer_t : (R, L)          the other concept claiming c's word, where exactly one does
    """

    Z: np.ndarray
    kappa_minus: np.ndarray
    kappa_plus: np.ndarray
    kappa_zero: np.ndarray
    top: np.ndarray
    bulk_w: np.ndarray
    single_w: np.ndarray
    bulk_t: np.ndarray
    single_t: np.ndarray
    claimer_w: np.ndarray
    claimer_t: np.ndarray


def claim_events(counts: np.ndarray, beta: float, strength: float) -> ClaimEvents:
    """The :class:`ClaimEvents` of answer counts of shape (R, L, W)."""
    L, W = counts.shape[1], counts.shape[2]
    words = np.arange(W)
    top, has, claim = concept_claims(counts)  # (R, L), (R, L), (R, L, W)
    claimed = claim.sum(axis=1)  # (R, W)
    b = np.where(claimed[:, None, :] > claim, beta * np.exp(-strength), beta)
    Z = counts.sum(axis=-1) + b.sum(axis=-1)
    d = -beta * np.expm1(-strength)
    # c's claim after one more answer w, and whether it moves (to w)
    after = np.argmax(counts[:, :, None, :] + np.eye(W), axis=-1)  # (R, L, W)
    moves = (after == words) & ~(has[..., None] & (top[..., None] == words))
    held = np.take_along_axis(claimed, top, axis=1)  # claimers of c's claim, c included
    # the other claimer of c's claim: claim[r, l', top[r, c]] for l' ≠ c
    others = np.take_along_axis(claim, np.broadcast_to(top[:, None, :], (len(top), L, L)), 2)
    others = others & ~np.eye(L, dtype=bool)[None]  # (R, l', c)
    on_t = moves & has[..., None]
    return ClaimEvents(
        Z=Z,
        kappa_minus=d / (Z - d),
        kappa_plus=d / (Z + d),
        kappa_zero=d / Z,
        top=top,
        bulk_w=moves & (claimed[:, None, :] == 0),
        single_w=moves & (claimed[:, None, :] == 1),
        bulk_t=on_t & (held == 1)[..., None],
        single_t=on_t & (held == 2)[..., None],
        claimer_w=np.argmax(claim, axis=1),
        claimer_t=np.argmax(others, axis=1),
    )


def _claims_pay_off(ev: ClaimEvents, c_cand: np.ndarray) -> bool:
    """Whether :func:`_lookahead_with_claims` takes fewer multiply-adds than the table path.

    Per object, answer and candidate, the claim path sums over the R particles once for
    each term that occurs (the base, row c's, the bulk and single terms); the table path
    sums over the K (particle, concept) pairs the candidates sit in, after building each
    pair's Y (K·W·W·L per object). Both give the same numbers up to rounding, so the
    choice only moves time: particles that use few concepts favour the tables.
    """
    R, A = c_cand.shape
    L = ev.Z.shape[1]
    rows = np.arange(R)[:, None]
    used = np.zeros((R, L), dtype=bool)
    used[rows, c_cand] = True
    bw, bt = ev.bulk_w[rows, c_cand], ev.bulk_t[rows, c_cand]
    sw, st = ev.single_w[rows, c_cand], ev.single_t[rows, c_cand]
    terms = 2 + int((bw & ~bt).any()) + int((bt & ~bw).any()) + int(sw.any()) + int(st.any())
    terms += int(bt.any())  # the e_t terms
    pairs = int(np.count_nonzero(used))
    return A * terms * R <= pairs * (A + L)


def _answers_first(x: np.ndarray) -> np.ndarray:
    """(R, A, W) → (W, A, R): the layout of the look-ahead's weights in its products."""
    return x.transpose(2, 1, 0)


def _lookahead_with_claims(
    w_new: np.ndarray,
    mix: np.ndarray,
    q_all: np.ndarray,
    pw: np.ndarray,
    base: np.ndarray,
    c_cand: np.ndarray,
    cand_index: np.ndarray,
    ev: ClaimEvents,
    score: Callable[[np.ndarray], np.ndarray],
    now: float,
    chunk: int | None,
    object_block: int | None,
) -> np.ndarray:
    """:func:`lookahead_gain` with the elimination table, as sums over particles.

    With Y_r = Σ_l q[r, ·, l] ⊗ p'_r(· | l) the marginal after answer w about a is
    P' = Σ_r ω'_r Y_r. By :class:`ClaimEvents`, Y_r − base_r is, with c = C_a^r, a sum
    over the rows of one "bulk" class (every row, of the σ every row l ∉ {c, j} shares),

        σ = (1, 0): Σ_l κ⁻_l q_l ⊗ p_l − (Σ_l κ⁻_l q_l) ⊗ e_w
        σ = (0, 1): (Σ_l κ⁺_l q_l) ⊗ e_t − Σ_l κ⁺_l q_l ⊗ p_l
        σ = (1, 1): (Σ_l κ⁰_l q_l) ⊗ (e_t − e_w)

    plus rank-1 terms q_l ⊗ (α p_l + β e_t + γ e_w) for row c (its own change, minus its
    share of the bulk) and for the single claimers j of w and of t (their change minus
    the bulk's). The bulk sums are per particle, so each term is one product over the R
    particles — the base and bulk p-sums one matrix product, q_c and q_(j of t) one per
    candidate, q_(j of w) one per answer — instead of over K (particle, concept) pairs.
    """
    R, A, W = w_new.shape
    N = q_all.shape[1]
    eye = np.eye(W)
    rows = np.arange(R)[:, None]
    at = (rows, c_cand)  # (particle, candidate's concept): every event array read as (R, A, W)
    bw, bt = ev.bulk_w[at], ev.bulk_t[at]
    sw, st = ev.single_w[at], ev.single_t[at]
    b10, b01, b11 = bw & ~bt, bt & ~bw, bw & bt
    km, kp, k0 = ev.kappa_minus, ev.kappa_plus, ev.kappa_zero
    t_a = ev.top[at]  # (R, A): c's claim, where e_t goes

    # the stacked products: [base; Σ κ⁻ q ⊗ p; Σ κ⁺ q ⊗ p] with their weights
    kinds: list[tuple[np.ndarray, np.ndarray]] = []
    if b10.any():
        kinds.append((w_new * b10, km))
    if b01.any():
        kinds.append((-w_new * b01, kp))
    lhs = np.concatenate([_answers_first(w) for w in [w_new] + [w for w, _ in kinds]], axis=2)
    # the bulk's sums that go to e_w (diagonal) and e_t
    g_w = [(w_new * b10, km), (w_new * b11, k0)]
    g_t = [(w_new * b01, kp), (w_new * b11, k0)]
    g_w = [(_answers_first(w), k) for w, k in g_w if w.any()]
    g_t = [(w, k) for w, k in g_t if w.any()]
    # row c: s (e_w − p_c) minus its bulk share; coefficients (R, A, W) of p_c, e_t, e_w
    s = (1.0 / (ev.Z + 1.0))[at][..., None]
    km_c, kp_c, k0_c = km[at][..., None], kp[at][..., None], k0[at][..., None]
    alpha_c = w_new * (-s - b10 * km_c + b01 * kp_c)
    beta_c = -w_new * (b01 * kp_c + b11 * k0_c)
    gamma_c = w_new * (s + b10 * km_c + b11 * k0_c)
    # the single claimer j of w (bulk (0, σ_t)) and of t (bulk (σ_w, 0))
    j_w = ev.claimer_w  # (R, W)
    j_t = ev.claimer_t[at]  # (R, A)
    has_sw, has_st = bool(sw.any()), bool(st.any())
    if has_sw:
        km_j, kp_j, k0_j = (k[rows, j_w][:, None, :] for k in (km, kp, k0))  # (R, 1, W)
        alpha_jw = _answers_first(w_new * sw * np.where(bt, kp_j, km_j))
        beta_jw = w_new * sw * bt * (k0_j - kp_j)
        gamma_jw = _answers_first(w_new * sw * -np.where(bt, k0_j, km_j))
        p_jw = pw[rows, j_w].transpose(1, 0, 2)  # (W, R, U)
    if has_st:
        km_t, kp_t, k0_t = (k[rows, j_t][..., None] for k in (km, kp, k0))  # (R, A, 1)
        alpha_c2 = w_new * st * -np.where(bw, km_t, kp_t)
        beta_c2 = w_new * st * np.where(bw, k0_t, kp_t)
        gamma_c2 = w_new * st * np.where(bw, km_t - k0_t, 0.0)
    # per candidate: columns [q_c | q_(j of t)], vectors α p + β e_t
    cols = [(c_cand, alpha_c, beta_c, gamma_c)]
    if has_st:
        cols.append((j_t, alpha_c2, beta_c2, gamma_c2))
    cand_p = [pw[rows, c].transpose(1, 0, 2) for c, *_ in cols]  # (A, R, U) each
    if object_block is None:
        object_block = max(1, int(4_000_000 // max(1, 3 * R * W * W)))
    if chunk is None:
        chunk = max(1, int(4_000_000 // max(1, W * W * (min(N, object_block) + 2 * R))))
    expected = np.zeros((W, A))  # Σ_m score of P'_m(· | a, w)
    for m0 in range(0, N, object_block):
        mb = min(N, m0 + object_block) - m0
        blk = slice(m0, m0 + mb)
        q_b = q_all[:, blk]
        q_t = q_b.transpose(0, 2, 1)  # (R, L, mb)
        stack = np.empty(((1 + len(kinds)) * R, mb, W))
        stack[:R] = base[:, blk]
        for i, (_, k) in enumerate(kinds, start=1):
            np.matmul(q_b * k[:, None, :], pw, out=stack[i * R : (i + 1) * R])
        stack = stack.reshape(-1, mb * W)
        if has_sw:
            q_jw = q_t[rows, j_w].transpose(1, 0, 2)  # (W, R, mb)
            x_jw = np.multiply(q_jw[..., None], p_jw[:, :, None, :]).reshape(W, R, mb * W)
        for start in range(0, A, chunk):
            a_n = min(A, start + chunk) - start
            sl = slice(start, start + a_n)
            flat = (lhs[:, sl].reshape(W * a_n, -1) @ stack).reshape(W, a_n, mb * W)
            lost = np.zeros((W, a_n, mb))  # what is taken at u = w
            for w_k, k in g_w:  # Σ_r ω' Σ_l κ_l q_l
                lost += np.matmul(w_k[:, sl], (q_b @ k[..., None])[..., 0])
            if has_sw:  # q_(j of w) ⊗ (α p_j + γ e_w), one product per answer
                flat += np.matmul(alpha_jw[:, sl], x_jw)
                lost -= np.matmul(gamma_jw[:, sl], q_jw)
            after = flat.reshape(W, a_n, mb, W)
            # e_t terms whose column is a particle's: the bulk's Σ κ q, and q_(j of w)
            for w_k, k in g_t:
                onto = np.zeros((R, a_n, W, W))  # the weight at u = t, per answer w
                t_idx = np.broadcast_to(t_a[:, sl, None, None], (R, a_n, W, 1))
                np.put_along_axis(onto, t_idx, w_k[:, sl, :, None], axis=3)
                part = (q_b @ k[..., None])[..., 0].T @ onto.reshape(R, a_n * W * W)
                after += part.reshape(mb, a_n, W, W).transpose(2, 1, 0, 3)
            if has_sw and beta_jw.any():
                for w in range(W):
                    onto = np.zeros((R, a_n, W))
                    np.put_along_axis(onto, t_a[:, sl, None], beta_jw[:, sl, w, None], axis=2)
                    part = q_jw[w].T @ onto.reshape(R, a_n * W)  # (mb, a·U)
                    after[w] += part.reshape(mb, a_n, W).transpose(1, 0, 2)
            # per candidate: q_c and q_(j of t) ⊗ (α p + β e_t), γ e_w at u = w
            g_cols, x_cols = [], []
            for (c, alpha, beta_, gamma), p_c in zip(cols, cand_p, strict=True):
                g_c = q_t[rows, c[:, sl]].transpose(1, 0, 2)  # (a, R, mb)
                lost -= np.matmul(gamma[:, sl].transpose(1, 2, 0), g_c).transpose(1, 0, 2)
                x = np.multiply(alpha[:, sl].transpose(1, 0, 2)[..., None], p_c[sl, :, None, :])
                if beta_.any():
                    t_idx = np.broadcast_to(t_a[:, sl].T[:, :, None, None], (a_n, R, W, 1))
                    cur = np.take_along_axis(x, t_idx, axis=3)
                    np.put_along_axis(
                        x, t_idx, cur + beta_[:, sl].transpose(1, 0, 2)[..., None], axis=3
                    )
                g_cols.append(g_c)
                x_cols.append(x.reshape(a_n, R, W * W))
            g_all = np.concatenate(g_cols, axis=1) if len(g_cols) > 1 else g_cols[0]
            x_all = np.concatenate(x_cols, axis=1) if len(x_cols) > 1 else x_cols[0]
            own_row = g_all.transpose(0, 2, 1) @ x_all  # (a, mb, W·U)
            after += own_row.reshape(a_n, mb, W, W).transpose(2, 0, 1, 3)
            for w in range(W):
                after[w, :, :, w] -= lost[w]
            own = cand_index[sl] - m0
            here = np.flatnonzero((own >= 0) & (own < mb))
            after[:, here, own[here]] = eye[0]  # the asked object becomes certain
            expected[:, sl] += score(after)
    return np.einsum("aw,wa->a", mix, expected) - now

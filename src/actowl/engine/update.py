"""UPDATE-MODEL as a function of values: ``state, info = update(seed, model, state, event)``.

The learner is three values and one function:

- :class:`Model`, what is fixed for a session: the scene, the settings, the features, the
  model spec with its starting weights, the answer model and the pre-classification rule;
- :class:`LearnerState`, what the session has made of it: the :class:`~actowl.engine.state.Record`
  of everything told, the particle approximation, the observations it was computed from and
  the learned weights (``weights="auto"``);
- an event (:class:`Told`, :class:`Skipped`, :class:`Forgotten`, :class:`Seen`,
  :class:`SharedPseudo`, :class:`ProfilePrior`, or a :class:`Batch` of them updated once);
- :func:`update`, which returns a new state and an :class:`UpdateInfo` (the filter's
  diagnostics: ESS, resampling and log-evidence increment of every step that made the new
  particles) and never changes the state it was given.

Randomness is an argument: ``seed`` is the session's key. Every draw comes from a stream of
(seed, purpose, counts of the record) (:mod:`actowl.core.streams`), not from a generator that
advances with every call, so a state depends on what was told and never on how many
questions were asked in between; that is what lets :func:`fold` replay a log to the very
state the live session reached.

A state is a value: the particle kernels (:mod:`actowl.core.filter`) copy their input once at
entry and own their working arrays, and every array of a state this module returns is made
read-only, so a state can be held, shared and copied by reference (``copy.copy`` is enough)
and an attempt to write into one raises instead of changing someone else's learner.

:func:`fold` is the one entry point a persistent store calls to turn a log into a state: the
events in order, each :class:`Batch` with one model update; when the settings make the result
depend only on the answers in the end (:func:`path_free`), the whole log with one update.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from actowl.core import filter as pf
from actowl.core.features import Features, build_features
from actowl.core.filter import ModelSpec, Observations, ParticleState
from actowl.core.predictive import answer_predictive, owner_marginals
from actowl.core.rejuvenation import reinsert, sweepable
from actowl.core.streams import Stream, generator
from actowl.engine import state as st
from actowl.engine.settings import BLOCKS, Settings
from actowl.engine.state import Record
from actowl.policies.answers import AnswerModel
from actowl.policies.sharedness import Sharedness
from actowl.scenes.scene import SHARED, Scene, SceneError, normalise_owner

#: Beyond this many objects ``update="auto"`` is incremental (docs/method.md).
REBUILD_MAX_OBJECTS = 200
#: Up to this many objects a move of the learned weights on the incremental path rebuilds
#: the particles from every observation with the new weights; beyond, the particles are
#: reweighted to the new weights' target and their unanswered objects put back around the
#: answers in batches (:func:`~actowl.core.filter.retarget`,
#: :func:`~actowl.core.rejuvenation.reinsert`; docs/method.md, "UPDATE-MODEL after an
#: answer": as accurate as the rebuild on the generated 1 000-object homes, at a fraction
#: of its cost). The incremental path starts above :data:`REBUILD_MAX_OBJECTS`, so every
#: move there reinserts.
MOVE_REBUILD_MAX_OBJECTS = REBUILD_MAX_OBJECTS
#: The largest batch of :func:`~actowl.core.rejuvenation.reinsert` after a move is this
#: fraction of the objects it puts back (batches of 1, 2, 4, … up to it): a fraction, so that
#: the batches' approximation is the same at every size of scene.
MOVE_LARGEST_BATCH = 1 / 8


# -- the fixed model ----------------------------------------------------------------------
def make_spec(scene: Scene, features: Features, config: Settings) -> pf.ModelSpec:
    """The model for a scene: sizes, hyperparameters and starting weights.

    ``config.weights`` may hold the paper's modality weights (position, attribute, answer)
    and per-block attribute weights (class, color, size, shape); any block weight, or
    ``weights="auto"``, switches the attributes to one Dirichlet-multinomial per block.
    """
    weights = {"position": 1.0, "attribute": 1.0, "answer": 5.0, "use": 1.0}
    if scene.model.weights is not None:
        weights.update(scene.model.weights.model_dump(exclude_none=True))
    block_given: dict[str, float] = {}
    if isinstance(config.weights, Mapping):
        for k, v in config.weights.items():
            (block_given if k in BLOCKS else weights)[k] = float(v)
    blockwise = bool(block_given) or config.weights == "auto"
    block_of_dim = None
    block_weights = None
    if blockwise and features.n_dims:
        names = [b for b in BLOCKS if b in features.blocks]
        block_of_dim = np.zeros(features.n_dims, dtype=int)
        for j, name in enumerate(names):
            block_of_dim[features.blocks[name]] = j
        block_weights = np.array(
            [block_given.get(b, weights["attribute"] if not block_given else 1.0) for b in names]
        )
    h = config.hyper
    m0 = np.asarray(h.m0 if h.m0 is not None else features.positions.mean(axis=0), dtype=float)
    L = config.concepts or scene.model.concepts or len(scene.owners) + 1
    return pf.ModelSpec(
        n_concepts=int(L),
        n_components=features.n_components,
        n_words=len(scene.answer_words),
        n_dims=features.n_dims,
        hyper=h,
        m0=m0,
        v0=h.v0 * np.eye(2),
        w_position=weights["position"],
        w_attribute=weights["attribute"],
        w_answer=weights["answer"],
        w_use=weights["use"] if config.use_observations else 0.0,
        n_users=len(scene.owners),
        use_position=features.use_position,
        elimination=float(config.elimination or 0.0),
        block_of_dim=block_of_dim,
        block_weights=block_weights,
        w_phi=weights["position"] if blockwise else 1.0,
        embedding_dims=0 if features.embeddings is None else int(features.embeddings.shape[1]),
        w_embedding=weights.get("embedding", 1.0),
    )


@dataclass(frozen=True)
class Model:
    """Everything fixed about a session: never changed by an update.

    Attributes
    ----------
    scene : Scene
    settings : Settings
    features : Features
    spec : ModelSpec
        Sizes, hyperparameters and the starting weights (the learned weights are the
        state's: :func:`spec_of`).
    answer_model : AnswerModel
    sharedness : Sharedness
    ids : tuple of str
        The object ids, in scene order (object index n).
    index : mapping of str -> int
    words : tuple of str
        The answer words: the owners, then ``shared``.
    base : Observations
        The observations without any answer.
    """

    scene: Scene
    settings: Settings
    features: Features
    spec: ModelSpec
    answer_model: AnswerModel
    sharedness: Sharedness
    ids: tuple
    index: Mapping
    words: tuple
    base: Observations

    @classmethod
    def of(cls, scene: Scene, settings: Settings) -> Model:
        """The model of a scene under some settings."""
        if settings.components is not None:
            features = build_features(
                scene, n_components=settings.components, ablation=settings.ablation
            )
        else:
            features = build_features(scene, ablation=settings.ablation)
        ids = tuple(scene.object_ids)
        base = pf.Observations.from_features(
            features, np.full(len(ids), pf.NO_ANSWER), np.zeros(len(ids))
        )
        return cls(
            scene=scene,
            settings=settings,
            features=features,
            spec=make_spec(scene, features, settings),
            answer_model=AnswerModel(settings.reliability, settings.reliability_value),
            sharedness=Sharedness(settings.sharedness),
            ids=ids,
            index=MappingProxyType({oid: n for n, oid in enumerate(ids)}),
            words=tuple(scene.answer_words),
            base=_readonly(base),
        )

    @property
    def n_objects(self) -> int:
        return len(self.ids)

    def index_of(self, object_id: str) -> int:
        """Object index of an id (a :class:`SceneError` naming it when unknown)."""
        n = self.index.get(object_id)
        return self.scene.index_of(object_id) if n is None else n

    def incremental(self) -> bool:
        """Whether a first answer is absorbed into the particles (else they are rebuilt)."""
        mode = self.settings.update
        return mode == "incremental" or (mode == "auto" and self.n_objects > REBUILD_MAX_OBJECTS)

    def pseudo_weight(self) -> float:
        """The weight of a full ``Shared`` pseudo-answer."""
        w = self.settings.pseudo_answer_weight
        return self.spec.w_answer if w is None else float(w)


def path_free(model: Model) -> bool:
    """Whether a state after a log depends only on the answers in the end.

    Then the model can be updated once after every answer is recorded, instead of after each
    (:func:`fold`): answers are trusted or of a fixed reliability (no EM per answer), the
    weights are not learned, the read-out is not calibrated (no record of earlier predictions)
    and every update rebuilds the particles (no incremental update from the last state).
    """
    cfg = model.settings
    return (
        cfg.reliability in ("trust", "fixed")
        and cfg.weights != "auto"
        and cfg.calibration == "none"
        and not model.incremental()
    )


# -- the state ----------------------------------------------------------------------------
@dataclass(frozen=True)
class LearnerState:
    """What a session has made of its model: a value, never changed once made.

    Attributes
    ----------
    record : Record
        Everything the session was told.
    particles : ParticleState
        The particle approximation computed from it.
    obs : Observations
        The observations ``particles`` were computed from.
    weights : array of shape (1 + B,), optional
        The learned position and per-block attribute weights (``weights="auto"`` once they
        moved); None: the model's starting weights.
    profile_rows : array of shape (N, W), optional
        The owner prior of the profiles (:class:`ProfilePrior`) as evidence rows over the
        answer words, NaN for an object it says nothing about; None: no prior.
    profile_fraction : float
        How much of an answer the prior's guess is worth: ``settings.profile_weight`` when
        the prior was given, re-fitted to the answers with ``weights="auto"``.
    """

    record: Record
    particles: ParticleState
    obs: Observations
    weights: np.ndarray | None = None
    profile_rows: np.ndarray | None = None
    profile_fraction: float = 0.0


def spec_of(model: Model, state: LearnerState) -> pf.ModelSpec:
    """The model spec in effect: the model's, with the state's learned weights."""
    return _with_weights(model.spec, state.weights)


def _with_weights(spec: pf.ModelSpec, weights: np.ndarray | None) -> pf.ModelSpec:
    if weights is None:
        return spec
    from actowl.policies.relevance import with_weights

    return with_weights(spec, weights)


@dataclass(frozen=True)
class UpdateInfo:
    """The filter's diagnostics of one update, for the steps that made the new particles.

    A rebuild has one step per object (in processing order); absorbing a first answer has
    one, and a second when the learned weights then moved the particles' target
    (:func:`~actowl.core.filter.retarget`); an event that changes no particle has none.

    Attributes
    ----------
    path : str
        ``rebuild``, ``absorb`` or ``none``.
    ess : array of shape (steps,)
        Effective sample size after each step's reweighting, before resampling.
    resampled : array of shape (steps,) of bool
    log_evidence : array of shape (steps,)
        log Σ_r ω_r exp(Δ_r) of each step: summed over a rebuild, the log marginal likelihood
        estimate of the observations.
    weights_moved : bool
        The learned weights changed in this update.
    """

    path: str
    ess: np.ndarray = field(repr=False)
    resampled: np.ndarray = field(repr=False)
    log_evidence: np.ndarray = field(repr=False)
    weights_moved: bool = False

    @property
    def steps(self) -> int:
        return int(self.ess.size)

    @property
    def min_ess(self) -> float:
        """The lowest ESS among the steps (nan without steps)."""
        return float(self.ess.min()) if self.ess.size else float("nan")

    @property
    def n_resampled(self) -> int:
        return int(self.resampled.sum())


def _info(path: str, infos: Sequence[pf.StepInfo], moved: bool = False) -> UpdateInfo:
    ess = np.array([i.ess for i in infos], dtype=float)
    resampled = np.array([i.resampled for i in infos], dtype=bool)
    if infos:
        increments = np.stack([i.increment for i in infos])
        priors = np.stack([i.prior for i in infos])
        with np.errstate(divide="ignore"):
            evidence = pf.logsumexp(increments, axis=1, b=priors)
    else:
        evidence = np.zeros(0)
    return _readonly(UpdateInfo(path, ess, resampled, np.asarray(evidence, dtype=float), moved))


def _readonly(value: Any) -> Any:
    """``value`` (a dataclass of arrays) with every array field made read-only; returned."""
    for f in fields(value):
        a = getattr(value, f.name)
        if isinstance(a, np.ndarray):
            a.flags.writeable = False
    return value


#: The diagnostics of an update that changed no particle.
NO_STEPS = _readonly(UpdateInfo("none", np.zeros(0), np.zeros(0, dtype=bool), np.zeros(0)))


def published(state: LearnerState) -> LearnerState:
    """``state`` with every array made read-only (what :func:`update` returns); returned."""
    _readonly(state.particles)
    _readonly(state.obs)
    _readonly(state.record)
    if state.weights is not None:
        state.weights.flags.writeable = False
    if state.profile_rows is not None:
        state.profile_rows.flags.writeable = False
    return state


# -- events -------------------------------------------------------------------------------
@dataclass(frozen=True)
class Told:
    """An answer (an owner's name or ``shared``) about an object.

    ``replace_old`` drops earlier answers about it ("this is now Jiro's"); with
    ``reliability="trust"`` a new answer always replaces the old one.
    """

    object_id: str
    answer: str
    responder: str | None = None
    replace_old: bool = False


@dataclass(frozen=True)
class Denied:
    """ "No, it's not ``owner``'s" (docs/kinds.md): the object stays a candidate; the
    particles are reweighted by the denial's exact likelihood through ``responder``'s
    reliability and the object's read-out is conditioned on it."""

    object_id: str
    owner: str
    responder: str | None = None


@dataclass(frozen=True)
class Skipped:
    """ "I don't know": no model change; the object waits ``skip_cooldown`` questions."""

    object_id: str


@dataclass(frozen=True)
class Forgotten:
    """Every answer about an object dropped (its situation changed)."""

    object_id: str


@dataclass(frozen=True)
class Seen:
    """``user`` was seen using an object ``count`` times (observed use)."""

    object_id: str
    user: str
    count: int = 1


@dataclass(frozen=True)
class SharedPseudo:
    """``Shared`` pseudo-answers: object id -> (weight, count); ``ask`` keeps the objects as
    candidates (soft sharedness)."""

    marks: Mapping[str, tuple[float, float]]
    ask: bool = False


@dataclass(frozen=True)
class ProfilePrior:
    """The owner prior of the profiles, P(owner | class, profiles) per object (object id ->
    {owner: p}), replacing any earlier one; an empty prior removes it (docs/profiles.md).

    Each object it speaks for that has no (pseudo-)answer carries a soft pseudo-answer in the
    answer modality: its evidence row L(u) = U · P(u) for the owners and 1 (neutral) for
    ``shared``, its weight ``profile_fraction`` · ω_answer and its count
    ``profile_fraction``. A real answer replaces it. ``profile_fraction`` starts at
    ``settings.profile_weight`` and, with ``weights="auto"``, is learned from how well the
    prior predicted the answers so far (:func:`~actowl.policies.relevance.learn_profile_weight`).
    """

    prior: Mapping[str, Mapping[str, float]]


@dataclass(frozen=True)
class Refresh:
    """UPDATE-MODEL from every observation so far, nothing new recorded."""


@dataclass(frozen=True)
class Batch:
    """Events recorded in order with one model update at the end (answers committed
    together). An answer the incremental update absorbs is absorbed where it stands."""

    events: tuple[Any, ...]


Event = Told | Denied | Skipped | Forgotten | Seen | SharedPseudo | ProfilePrior | Refresh | Batch


def preclassified(
    model: Model, p_owned: Mapping[str, float], threshold: float = 0.5
) -> SharedPseudo | None:
    """The pre-classification's pseudo-answers from a language backend's P(owned) per class
    (:class:`~actowl.policies.sharedness.Sharedness`); None when it marks nothing."""
    classes = [(o.id, o.class_) for o in model.scene.objects]
    fractions = model.sharedness.fractions(classes, p_owned, threshold)
    if not fractions:
        return None
    w = model.pseudo_weight()
    marks = {oid: (w * f, f) for oid, f in fractions.items()}
    return SharedPseudo(MappingProxyType(marks), ask=model.sharedness.asks_shared)


# -- UPDATE-MODEL -------------------------------------------------------------------------
def observations(
    model: Model,
    record: st.Record,
    profile_rows: np.ndarray | None = None,
    profile_fraction: float = 0.0,
) -> pf.Observations:
    """The filter's observations of a record: answers (or, unless answers are trusted, their
    evidence), pseudo-answers, the profile prior's soft pseudo-answers (:class:`ProfilePrior`)
    and sightings."""
    N = model.n_objects
    answers = np.full(N, pf.NO_ANSWER)
    weight = np.zeros(N)
    count = np.ones(N)
    words = model.words
    shared = words.index(SHARED)
    for n, (w_pseudo, c_pseudo) in record.pseudo.items():
        answers[n], weight[n], count[n] = shared, w_pseudo, c_pseudo
    for n, w in record.answers.items():
        answers[n], weight[n], count[n] = w, model.spec.w_answer, 1.0
    base = model.base
    if record.sightings.any():
        base = replace(base, sightings=record.sightings.copy())
    guessed = _profile_guessed(profile_rows, profile_fraction, answers)
    W = len(words)
    if model.answer_model.trusting:
        if not guessed.size:
            return base.with_answers(answers, weight, count)
        evidence = np.eye(W)[np.where(answers >= 0, answers, 0)]
    else:
        evidence = model.answer_model.evidence(record.history, N, W, record.reliabilities)
        for n in record.pseudo:
            if n not in record.history:
                evidence[n] = np.eye(W)[shared]
        for n in record.history:
            answers[n] = int(np.argmax(evidence[n]))
    if guessed.size:
        # the profile's guess: a soft pseudo-answer worth profile_fraction of an answer
        assert profile_rows is not None
        f = profile_fraction
        evidence[guessed] = profile_rows[guessed]
        answers[guessed] = np.argmax(profile_rows[guessed], axis=1)
        weight[guessed], count[guessed] = f * model.spec.w_answer, f
    return base.with_answers(answers, weight, count, evidence)


def _profile_guessed(rows: np.ndarray | None, fraction: float, answers: np.ndarray) -> np.ndarray:
    """The objects the profile prior speaks for now: a prior row, no (pseudo-)answer."""
    if rows is None or fraction <= 0.0:
        return np.zeros(0, dtype=int)
    return np.flatnonzero(~np.isnan(rows[:, 0]) & (answers == pf.NO_ANSWER))


def profile_rows(model: Model, prior: Mapping[str, Mapping[str, float]]) -> np.ndarray | None:
    """The evidence rows of a :class:`ProfilePrior`'s prior (None when it is empty).

    Raises
    ------
    SceneError
        For an unknown object, an owner not of this scene, or a probability that is not a
        finite number in [0, 1].
    """
    if not prior:
        return None
    owners = model.scene.owners
    U = len(owners)
    rows = np.full((model.n_objects, len(model.words)), np.nan)
    for oid, probs in prior.items():
        n = model.index_of(oid)
        unknown = sorted(set(probs) - set(owners))
        if unknown:
            raise SceneError([f"profile prior: {unknown[0]!r} is not an owner of this scene"])
        rows[n] = 1.0
        for u in owners:
            p = float(probs.get(u, 0.0))
            if not 0.0 <= p <= 1.0:  # NaN fails too
                raise SceneError([f"profile prior: P({u} | {oid}) = {p!r} is not in [0, 1]"])
            rows[n, model.words.index(u)] = U * p
    return rows


def initial(seed: int, model: Model) -> tuple[LearnerState, UpdateInfo]:
    """The state before anything was told: the scene's sightings, particles built from them."""
    users = {u: j for j, u in enumerate(model.scene.owners)}
    sightings = np.zeros((model.n_objects, len(model.scene.owners)))
    for n, obj in enumerate(model.scene.objects):
        for who in obj.seen:
            sightings[n, users[who]] += 1
    work = _Work(seed, model, Record(sightings=sightings), None, None, None)
    _update_model(work)
    assert work.last is not None
    return work.state(), _info(*work.last, work.moved)


def update(
    seed: int, model: Model, state: LearnerState, event: Event
) -> tuple[LearnerState, UpdateInfo]:
    """The state after ``event``, and the filter's diagnostics of the update.

    ``state`` is left as it was. A :class:`Batch` records its events in order and updates
    the model once at the end.

    Raises
    ------
    SceneError
        For an unknown object or owner, or an answer outside the owners and ``shared``
        (then nothing is returned: the caller's state stays what it was).
    """
    work = _Work(
        seed,
        model,
        state.record,
        state.particles,
        state.obs,
        state.weights,
        state.profile_rows,
        state.profile_fraction,
    )
    due = False
    for e in _flat(event):
        due = _record(work, e) or due
    if due:
        _update_model(work)
    if work.last is None:
        return work.state(), NO_STEPS
    return work.state(), _info(*work.last, work.moved)


def fold(
    seed: int, model: Model, state: LearnerState, log: Iterable[Event]
) -> tuple[LearnerState, UpdateInfo]:
    """The state after every event of ``log`` in order (:func:`update` of each), and the
    last update's diagnostics.

    When the settings make the result depend only on what was told in the end
    (:func:`path_free`), the log is one :class:`Batch`: one model update, the same state.
    """
    log = list(log)
    if path_free(model):
        log = [Batch(tuple(e for item in log for e in _flat(item)))]
    info = NO_STEPS
    for event in log:
        state, step = update(seed, model, state, event)
        if step.path != "none":
            info = step
    return state, info


def events_of(event: Event) -> tuple[Any, ...]:
    """The events of a :class:`Batch`, or the one event."""
    return event.events if isinstance(event, Batch) else (event,)


_flat = events_of


class _Work:
    """The state being made inside one :func:`update` (never seen outside it)."""

    def __init__(
        self,
        seed: int,
        model: Model,
        record: st.Record,
        particles: pf.ParticleState | None,
        obs: pf.Observations | None,
        weights: np.ndarray | None,
        profile_rows: np.ndarray | None = None,
        profile_fraction: float = 0.0,
    ):
        self.seed = seed
        self.model = model
        self.record = record
        self.particles = particles
        self.obs = obs
        self.spec = _with_weights(model.spec, weights)
        self.weights = weights
        self.profile_rows = profile_rows
        self.profile_fraction = profile_fraction
        self.moved = False
        #: how the particles were last made, and the steps that made them
        self.last: tuple[str, list[pf.StepInfo]] | None = None

    def set(self, particles: pf.ParticleState, obs: pf.Observations) -> None:
        if self.record.denials:  # "no" replies: an exact likelihood reweighting
            from actowl.policies.kinds import conditioned

            idx, lik = denial_rows(self.model, self.record)
            pred = answer_predictive(self.spec, particles, obs, idx)
            particles = replace(particles, log_w=particles.log_w + conditioned(pred, lik)[1])
        self.particles, self.obs = particles, obs

    def state(self) -> LearnerState:
        assert self.particles is not None and self.obs is not None
        return published(
            LearnerState(
                self.record,
                self.particles,
                self.obs,
                self.weights,
                self.profile_rows,
                self.profile_fraction,
            )
        )

    def observations(self) -> pf.Observations:
        """The observations of the record being made (with the profile prior's guesses)."""
        return observations(self.model, self.record, self.profile_rows, self.profile_fraction)


def _record(work: _Work, event: Any) -> bool:
    """Record ``event`` (absorbing an answer the incremental update takes); whether
    UPDATE-MODEL is due."""
    model = work.model
    if isinstance(event, Told):
        return _told(work, event)
    if isinstance(event, Denied):
        n = model.index_of(event.object_id)
        w = model.words.index(normalise_owner(model.scene, event.owner))
        work.record = st.denied(work.record, n, w, event.responder)
        return True
    if isinstance(event, Skipped):
        work.record = st.skipped(work.record, model.index_of(event.object_id))
        return False
    if isinstance(event, Forgotten):
        work.record = st.forgotten(work.record, model.index_of(event.object_id))
        return True
    if isinstance(event, Seen):
        n = model.index_of(event.object_id)
        if event.user not in model.scene.owners:
            raise SceneError([f"seen: {event.user!r} is not an owner of this scene"])
        user = model.scene.owners.index(event.user)
        work.record = st.seen_using(work.record, n, user, event.count)
        return True
    if isinstance(event, SharedPseudo):
        marks = {model.index_of(oid): m for oid, m in event.marks.items()}
        work.record = st.pseudo_answered(work.record, marks, ask=event.ask)
        return True
    if isinstance(event, ProfilePrior):
        rows = profile_rows(model, event.prior)  # checked whatever the weight
        if model.settings.profile_weight <= 0.0:
            return False  # profile_weight 0: the profiles are not used (docs/settings.md)
        work.profile_rows = rows
        work.profile_fraction = float(model.settings.profile_weight)
        return True
    if isinstance(event, Refresh):
        return True
    if isinstance(event, Batch):
        raise TypeError("a batch inside a batch")
    raise TypeError(f"not a learner event: {type(event).__name__}")


def _told(work: _Work, event: Told) -> bool:
    model = work.model
    n = model.index_of(event.object_id)
    word = normalise_owner(model.scene, event.answer)
    rec = work.record
    fresh = n not in rec.answers and n not in rec.pseudo
    rows = work.profile_rows
    if rows is not None and not np.isnan(rows[n, 0]):
        fresh = False  # its profile pseudo-answer leaves with a rebuild
    w = model.words.index(word)
    scored = model.settings.calibration != "none" or model.settings.stop_level is not None
    if scored and n not in rec.history:
        # the read-out of object n alone, whether or not every object's is cached, so that
        # the record does not depend on what was read before (given its denials, if any)
        assert work.particles is not None and work.obs is not None
        if n in rec.denials:
            idx, rows = denied_marginals(model, rec, work.spec, work.particles, work.obs)
            row = rows[int(np.flatnonzero(idx == n)[0])]
        else:
            row = owner_marginals(work.spec, work.particles, work.obs, np.array([n]))[0]
        top = int(np.argmax(row))
        p = st.Prediction(n, w, float(row[w]), float(row[top]), top == w)
        rec = replace(rec, predictions=(*rec.predictions, p))
    trusting = model.answer_model.trusting
    keep_old = not (event.replace_old or trusting)
    work.record = st.told(rec, n, w, event.responder, keep_old=keep_old)
    if fresh and model.incremental() and trusting and not rec.denials:
        _absorb(work, n)
        return False
    return True


def denial_rows(model: Model, record: st.Record) -> tuple[np.ndarray, np.ndarray]:
    """The denied objects and their likelihoods ℓ(v) (docs/kinds.md), shapes (D,), (D, W)."""
    from actowl.policies.kinds import denial_likelihood

    idx = np.array(sorted(record.denials), dtype=int)
    W = len(model.words)
    rel = model.answer_model.reliability_of
    lik = [
        denial_likelihood(W, [(w, rel(who, record.reliabilities)) for w, who in record.denials[n]])
        for n in idx
    ]
    return idx, np.array(lik).reshape(idx.size, W)


def denied_marginals(
    model: Model,
    record: st.Record,
    spec: pf.ModelSpec,
    particles: pf.ParticleState,
    obs: pf.Observations,
) -> tuple[np.ndarray, np.ndarray]:
    """The denied objects and their owner read-out given the denials, shapes (D,), (D, W):
    p(v) ∝ Σ_r ω_r p_r(v) ℓ(v) / Σ_u p_r(u) ℓ(u)."""
    from actowl.policies.kinds import conditioned

    idx, lik = denial_rows(model, record)
    pred = answer_predictive(spec, particles, obs, idx)
    return idx, np.einsum("r,raw->aw", particles.weights(), conditioned(pred, lik)[0])


def _update_model(work: _Work) -> None:
    """UPDATE-MODEL: rebuild the particles from every observation so far.

    Then the learned components take their turn: the weights (``weights="auto"``) and the
    reliabilities (``reliability="learn"``) are re-fitted to the new particles, and when they
    change the particles are rebuilt with them.
    """
    cfg = work.model.settings
    if cfg.weights == "auto":
        _relearn_profile(work)  # the observations below carry the re-fitted fraction
    obs = work.observations()
    particles, infos = _rebuild(work, obs)
    if cfg.weights == "auto" and _relearn(work, particles, obs):
        particles, infos = _rebuild(work, obs)
    if cfg.reliability == "learn" and _learn_reliability(work, particles, obs):
        obs = work.observations()
        particles, infos = _rebuild(work, obs)
    work.set(particles, obs)
    work.last = ("rebuild", infos)


def _rebuild(work: _Work, obs: pf.Observations) -> tuple[pf.ParticleState, list[pf.StepInfo]]:
    rec, cfg = work.record, work.model.settings
    rng = generator(work.seed, Stream.REBUILD, rec.n_answers, len(rec.pseudo))
    particles, infos = pf.run(rng, work.spec, obs, rec.order(work.model.n_objects), cfg.particles)
    for _ in range(cfg.rejuvenation):
        particles = pf.gibbs_sweep(rng, work.spec, particles, obs)
    return particles, infos


def relearn_due(answers: Mapping[int, int], n: int) -> bool:
    """Whether the incremental update re-fits the learned weights after the answer about ``n``.

    On the incremental path an answer costs O(R·L·K) but a change of the weights a rebuild
    from every object, O(N·R·L·K). The weights are re-fitted after an answer that names an
    owner (or ``shared``) another answer already names: the leave-one-out score that chooses
    them learns which features group an owner's objects from answers whose owner has other
    answers; an answer naming a new owner is predicted near-uniformly over the owners
    nobody has named yet whatever the weights, and leaves them to the next repeat. Rebuilding
    updates (every answer up to 200 objects) re-fit after every answer.
    """
    word = answers[n]
    return any(w == word for m, w in answers.items() if m != n)


def _absorb(work: _Work, n: int) -> None:
    """The incremental UPDATE-MODEL of a first answer about object ``n``."""
    assert work.particles is not None
    rng = generator(work.seed, Stream.ABSORB, len(work.record.answers))
    obs = work.observations()
    particles, info = pf.absorb_answer(rng, work.spec, work.particles, obs, n)
    work.last = ("absorb", [info])
    due = relearn_due(work.record.answers, n)
    before = work.spec
    if work.model.settings.weights == "auto" and due and _relearn(work, particles, obs):
        particles = move_weights(work, before, particles, obs)
    work.set(particles, obs)


def move_weights(
    work: _Work, before: pf.ModelSpec, particles: pf.ParticleState, obs: pf.Observations
) -> pf.ParticleState:
    """The particles after the learned weights moved from ``before`` to ``work.spec`` on the
    incremental path: rebuilt from every observation with the new weights up to
    :data:`MOVE_REBUILD_MAX_OBJECTS` objects; beyond, reweighted to the new weights' target
    (:func:`~actowl.core.filter.retarget`, resampled when ESS < R/2) and the unanswered
    objects with a fixed area taken out and put back around the answers, in scene order, in
    batches of up to :data:`MOVE_LARGEST_BATCH` of them
    (:func:`~actowl.core.rejuvenation.reinsert`)."""
    if work.model.n_objects <= MOVE_REBUILD_MAX_OBJECTS:
        rebuilt, infos = _rebuild(work, obs)
        work.last = ("rebuild", infos)
        return rebuilt
    rng = generator(work.seed, Stream.RETARGET, len(work.record.answers))
    moved, info = pf.retarget(rng, before, work.spec, particles)
    assert work.last is not None
    work.last = ("absorb", [*work.last[1], info])
    objects = sweepable(work.spec, obs, moved)
    if work.spec.block_weights is None or objects.size == 0:
        return moved
    largest = max(1, math.ceil(MOVE_LARGEST_BATCH * objects.size))
    return reinsert(rng, work.spec, moved, obs, objects, largest)


def _relearn(work: _Work, particles: pf.ParticleState, obs: pf.Observations) -> bool:
    """``weights="auto"``: re-fit the weights to the answers; True when they changed."""
    from actowl.policies.relevance import learn_weights, weight_vector

    answers = work.record.answers
    spec = work.spec
    if spec.block_weights is None or len(set(answers.values())) < 2:
        return False
    start = weight_vector(spec, particles)
    new, _ = learn_weights(spec, particles, obs, np.array(list(answers)), start=start)
    if np.array_equal(new, start):
        return False
    work.weights = np.array(new, dtype=float)
    work.spec = _with_weights(work.model.spec, work.weights)
    work.moved = True
    return True


def _relearn_profile(work: _Work) -> bool:
    """``weights="auto"``: re-fit ``profile_fraction``; True when it moved by > 0.02."""
    from actowl.policies.relevance import learn_profile_weight

    rows = work.profile_rows
    if rows is None:
        return False
    model = work.model
    owners = {model.words.index(u) for u in model.scene.owners}
    told = [(n, w) for n, w in work.record.answers.items() if w in owners]
    told = [(n, w) for n, w in told if not np.isnan(rows[n, 0])]
    new = learn_profile_weight(
        np.array([rows[n] for n, _ in told]).reshape(-1, rows.shape[1]),
        np.array([w for _, w in told], dtype=int),
        sorted(owners),
        float(model.settings.profile_weight),
    )
    if abs(new - work.profile_fraction) <= 0.02:
        return False
    work.profile_fraction = new
    return True


def _learn_reliability(work: _Work, particles: pf.ParticleState, obs: pf.Observations) -> bool:
    """EM for one reliability per responder; True when any changed by more than 0.02."""
    from actowl.core.predictive import loo_answer_predictive
    from actowl.policies.answers import CHANGE

    rec = work.record
    answered = np.array(sorted(rec.history), dtype=int)
    if answered.size < 2:
        return False
    pred = np.einsum(
        "r,raw->aw", particles.weights(), loo_answer_predictive(work.spec, particles, obs, answered)
    )
    am = work.model.answer_model
    rho = am.learn(pred, answered.tolist(), rec.history, rec.reliabilities)
    changed = any(abs(rho[w] - am.reliability_of(w, rec.reliabilities)) > CHANGE for w in rho)
    work.record = replace(rec, reliabilities=st._frozen({**rec.reliabilities, **rho}))
    return changed

"""The ask/tell learner: the object a robot asks about next, and what it believes so far.

The learner is a thin shell over values (:mod:`actowl.engine.update`): a fixed
:class:`~actowl.engine.update.Model` (scene, settings, features, model spec), a
:class:`~actowl.engine.update.LearnerState` (the :class:`~actowl.engine.state.Record` of what
it was told, the particles, the learned weights) and the seed; ``tell`` and the other updates
rebind the state to ``update(seed, model, state, event)``'s, which never changes the one it
was given. What the shell adds is the read-out and the questions, with caches of the
read-out (pure functions of the state, never written into) and work memory of its own that a
copy never shares (:meth:`Learner.__copy__`). Its components are small and replaceable: the
question selector (:mod:`actowl.policies.selection`), the answer model
(:mod:`actowl.policies.answers`), the pre-classification (:mod:`actowl.policies.sharedness`),
the weight learning (:mod:`actowl.policies.relevance`) and the read-out's calibration
(:mod:`actowl.policies.calibration`). One stop rule (:meth:`Learner.stop_reason`) serves
``simulate``, ``benchmark``, ``ask`` and ``serve``.

UPDATE-MODEL (the paper's Algorithm 1) is implemented by rebuilding the particle
approximation from all observations after each answer, with the answered objects processed
first in the order they were answered, from a stream seeded by (seed, number of answers).
That makes the learner's state a pure function of scene + answers + seed (what the
persistent store relies on: :func:`~actowl.engine.update.fold`), keeps every particle
consistent with every answer, and costs a few milliseconds at the paper's sizes
(docs/method.md has the measurements and the alternatives).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from actowl.core import filter as pf
from actowl.core.features import Features
from actowl.core.predictive import (
    answer_predictive,
    answer_predictive_by_kind,
    owner_marginals,
)
from actowl.core.streams import Stream, generator
from actowl.engine import state as st
from actowl.engine import update as up
from actowl.engine.settings import BLOCKS, Settings
from actowl.engine.update import (
    MOVE_REBUILD_MAX_OBJECTS,
    REBUILD_MAX_OBJECTS,
    LearnerState,
    Model,
    UpdateInfo,
    make_spec,
    relearn_due,
)
from actowl.policies.answers import AnswerModel
from actowl.policies.calibration import calibrate, deviation_rate
from actowl.policies.selection import (
    LOOKAHEADS,
    LookaheadModel,
    SelectionContext,
    choose,
    reads_kinds,
)
from actowl.policies.sharedness import Sharedness, soft_fraction
from actowl.scenes.scene import SHARED, Scene, SceneError

#: From this many numbers (64 MB) the candidates' answer predictive is written into memory the
#: learner keeps between questions. An array that large is mapped afresh by the allocator at
#: every ask, and the kernel's page faults on it cost up to as much as its arithmetic
#: (docs/method.md, "Distance to the arithmetic floor"); smaller ones reuse freed memory
#: (with :func:`actowl.engine.heap.keep_freed_memory`, which the applications opt into).
KEEP_PREDICTIVE = 8_000_000

#: The learner's settings under their former name.
LearnerConfig = Settings
__all__ = [
    "MOVE_REBUILD_MAX_OBJECTS",
    "REBUILD_MAX_OBJECTS",
    "Belief",
    "KindQuestion",
    "Learner",
    "LearnerConfig",
    "LearnerState",
    "Model",
    "Question",
    "Settings",
    "UpdateInfo",
    "make_spec",
    "relearn_due",
    "soft_fraction",
]


@dataclass(frozen=True)
class Question:
    """What :meth:`Learner.ask` returns.

    Attributes
    ----------
    object_id : str
    utility : float
        The chosen candidate's utility (IG in nats for IG selectors).
    utilities : dict of str -> float
        Every candidate's utility.
    tied : int
        Candidates sharing the best utility (> 1 means the choice was a seeded tie-break).
    avoid : tuple of str
        People who already answered about this object (a question asked again should go to
        someone else).
    """

    object_id: str
    utility: float
    utilities: dict[str, float]
    tied: int
    avoid: tuple[str, ...] = ()


@dataclass(frozen=True)
class KindQuestion:
    """What :meth:`Learner.ask_question` returns: a question of one kind, and whom to ask.

    Attributes
    ----------
    kind : str
        ``whose``, ``confirm-owner``, ``same-owner`` or ``which-mine``.
    objects : tuple of str
        The object asked about (which-mine: up to ``subset_size`` objects of one area).
    word : str or None
        The owner asked about (confirm-owner: "Is this Mei's?"; same-owner: the reference's
        owner; which-mine: the person asked); None for whose.
    reference : str or None
        Same-owner's "that one" (an answered object).
    responder : str or None
        Whom to ask.
    gain : float
        Its EPIG (or IG) in nats; ``cost`` its person-seconds; ``utility`` = gain / cost.
    tied : int
        Questions sharing the best utility.
    """

    kind: str
    objects: tuple[str, ...]
    word: str | None
    reference: str | None
    responder: str | None
    gain: float
    cost: float
    utility: float
    tied: int


@dataclass(frozen=True)
class Belief:
    """Posterior ownership of one object."""

    owner: str
    confidence: float
    probabilities: dict[str, float]


class Learner:
    """Active ownership learning with ask/tell.

    Parameters
    ----------
    scene : Scene
    config : Settings, optional
        Every option of the learner (:class:`~actowl.engine.settings.Settings`).
    seed : int
        The single source of randomness; the same scene, settings, seed and answers give the
        same questions and beliefs (:mod:`actowl.core.streams`).

    Examples
    --------
    >>> learner = Learner(scene, seed=0)            # doctest: +SKIP
    >>> q = learner.ask(); info = learner.tell(q.object_id, "hanako")
    >>> learner.ownership()["cup-1"].owner, info.min_ess
    """

    def __init__(self, scene: Scene, config: Settings | None = None, seed: int = 0):
        self.model = Model.of(scene, config or Settings())
        self.seed = int(seed)
        value, info = up.initial(self.seed, self.model)
        self._adopt(value, info)

    @classmethod
    def of_state(
        cls, model: Model, seed: int, value: LearnerState, info: UpdateInfo = up.NO_STEPS
    ) -> Learner:
        """A learner on a given model, seed and state (no update is run; the state's arrays
        are made read-only, as an update leaves them)."""
        learner = cls.__new__(cls)
        up.published(value)
        learner.model = model
        learner.seed = int(seed)
        learner._adopt(value, info)
        return learner

    def _adopt(self, value: LearnerState, info: UpdateInfo) -> None:
        """Rebind to a new state: the read-out caches start again, work memory is kept."""
        self.value = value
        self.last_update = info
        self._spec = up.spec_of(self.model, value)
        self._loo_cache: np.ndarray | None = None
        self._probs_cache: np.ndarray | None = None
        if not hasattr(self, "_predictive_memory"):
            self._predictive_memory: np.ndarray | None = None

    def __copy__(self) -> Learner:
        """Another learner on the same (immutable) state, with work memory of its own."""
        other = Learner.of_state(self.model, self.seed, self.value, self.last_update)
        other._loo_cache, other._probs_cache = self._loo_cache, self._probs_cache
        return other

    def update(self, event: up.Event) -> UpdateInfo:
        """Apply one event (:func:`actowl.engine.update.update`) and rebind to its state.

        On an error the learner is left as it was."""
        value, info = up.update(self.seed, self.model, self.value, event)
        self._adopt(value, info)
        return info

    def folded(self, log: Iterable[up.Event]) -> Learner:
        """A new learner after every event of ``log`` (:func:`actowl.engine.update.fold`);
        this one is left as it was."""
        value, info = up.fold(self.seed, self.model, self.value, log)
        return Learner.of_state(self.model, self.seed, value, info)

    # the fixed model's parts under the names the commands read
    @property
    def scene(self) -> Scene:
        return self.model.scene

    @property
    def config(self) -> Settings:
        """The learner's settings."""
        return self.model.settings

    @property
    def settings(self) -> Settings:
        """The learner's settings (the same object as ``config``)."""
        return self.model.settings

    @property
    def features(self) -> Features:
        return self.model.features

    @property
    def spec(self) -> pf.ModelSpec:
        """The model spec in effect: the fixed model's with the learned weights."""
        return self._spec

    @property
    def answer_model(self) -> AnswerModel:
        return self.model.answer_model

    @property
    def sharedness(self) -> Sharedness:
        return self.model.sharedness

    @property
    def record(self) -> st.Record:
        """Everything the learner was told (:class:`~actowl.engine.state.Record`)."""
        return self.value.record

    @property
    def state(self) -> pf.ParticleState:
        """The particle approximation (computed from the record; read-only arrays)."""
        return self.value.particles

    @property
    def _obs(self) -> pf.Observations:
        return self.value.obs

    @property
    def _ids(self) -> tuple[str, ...]:
        return self.model.ids

    @property
    def _index(self) -> Mapping[str, int]:
        return self.model.index

    @property
    def _words(self) -> tuple[str, ...]:
        return self.model.words

    # the record's fields under the names the selection code reads
    @property
    def _answers(self) -> Mapping[int, int]:
        return self.record.answers

    @property
    def _history(self) -> Mapping[int, tuple[st.Answer, ...]]:
        return self.record.history

    @property
    def _n_questions(self) -> int:
        return self.record.questions

    # -- observations ----------------------------------------------------------------
    @property
    def answers(self) -> dict[str, str]:
        """Object id → answer (owner name or ``shared``) for every real answer, in order."""
        return {self._ids[n]: self._words[w] for n, w in self.record.answers.items()}

    @property
    def pseudo_shared(self) -> list[str]:
        """Objects carrying a ``Shared`` pseudo-answer from the pre-classification."""
        return [self._ids[n] for n in self.record.pseudo]

    @property
    def current_observations(self) -> pf.Observations:
        """The observations the particles were last computed from."""
        return self._obs

    def reliability_of(self, responder: str | None) -> float:
        """How likely an answer from ``responder`` is to be right (1 with ``trust``)."""
        return self.answer_model.reliability_of(responder, self.record.reliabilities)

    @property
    def reliabilities(self) -> dict[str | None, float]:
        """The learned reliability of every responder seen so far (``reliability="learn"``)."""
        return dict(self.record.reliabilities)

    @property
    def answer_history(self) -> dict[str, list[tuple[str, str | None]]]:
        """Object id → every (answer, responder) given about it, oldest first."""
        return {
            self._ids[n]: [(self._words[w], who) for w, who in hist]
            for n, hist in self.record.history.items()
        }

    def _loo_predictive(self) -> np.ndarray:
        """P(owner_n = w | everything but n's own answers) for every object, shape (N, W)."""
        if self._loo_cache is None:
            from actowl.core.predictive import loo_answer_predictive

            idx = np.arange(len(self._ids))
            pred = loo_answer_predictive(self.spec, self.state, self._obs, idx)
            self._loo_cache = np.einsum("r,raw->aw", self.state.weights(), pred)
            self._loo_cache.flags.writeable = False  # shared by copies of the learner
        return self._loo_cache

    def contradictions(self, evidence_threshold: float = 0.1, strong: float = 0.7) -> list[str]:
        """Objects whose answers disagree, or whose only answer fights strong evidence.

        An answer fights strong evidence when everything else the model knows gives it less
        than ``evidence_threshold`` while another owner has at least ``strong``.
        """
        out = []
        loo = None
        for n, hist in self.record.history.items():
            words = {w for w, _ in hist}
            if len(words) > 1:
                out.append(self._ids[n])
                continue
            if loo is None:
                loo = self._loo_predictive()
            (w,) = words
            others = np.delete(loo[n], w)
            if loo[n, w] < evidence_threshold and others.max() >= strong:
                out.append(self._ids[n])
        return out

    @property
    def learned_weights(self) -> dict[str, float]:
        """The position and per-block attribute weights in use (learned with ``weights="auto"``)."""
        out = {"position": float(self.spec.w_position)}
        if self.spec.block_weights is not None:
            names = [b for b in BLOCKS if b in self.features.blocks]
            out.update({b: float(w) for b, w in zip(names, self.spec.block_weights, strict=True)})
        else:
            out["attribute"] = float(self.spec.w_attribute)
        if self.spec.embedding_dims:
            out["embedding"] = float(self.spec.w_embedding)
        return out

    def observations(self) -> pf.Observations:
        """The filter's observations of the record: answers (or, unless answers are trusted,
        their evidence), pseudo-answers and sightings."""
        v = self.value
        return up.observations(self.model, self.record, v.profile_rows, v.profile_fraction)

    # -- the profile prior (docs/profiles.md) -----------------------------------------
    def set_profile_prior(self, prior: Mapping[str, Mapping[str, float]]) -> UpdateInfo:
        """Take P(owner | class, profiles) for some objects (object id -> {owner: p}):
        :class:`~actowl.engine.update.ProfilePrior`. An empty prior removes it."""
        return self.update(up.ProfilePrior(prior))

    @property
    def profile_fraction(self) -> float:
        """How much of an answer the profile prior's guess is worth now (the settings'
        ``profile_weight`` until a prior is given and, with ``weights="auto"``, re-fitted)."""
        if self.value.profile_rows is None:
            return float(self.config.profile_weight)
        return float(self.value.profile_fraction)

    def update_model(self) -> UpdateInfo:
        """UPDATE-MODEL from every observation so far (as after any event that changes the
        model): :class:`~actowl.engine.update.Refresh`."""
        return self.update(up.Refresh())

    # -- the pre-classification hook ---------------------------------------------------
    def add_shared_pseudo_answers(
        self,
        object_ids: list[str],
        weight: float | None = None,
        *,
        fraction: float = 1.0,
        ask: bool = False,
    ) -> UpdateInfo:
        """Give these objects a ``Shared`` pseudo-answer (ActOwL's step 2).

        Parameters
        ----------
        weight : float, optional
            Its modality weight; default ``config.pseudo_answer_weight``, else ω_answer.
        fraction : float
            How much of an answer it is: scales its weight and its count (1 = the paper's).
        ask : bool
            Keep the objects as candidates (soft sharedness); the paper never asks them.
        """
        w = self.model.pseudo_weight() if weight is None else float(weight)
        marks = {oid: (w * fraction, fraction) for oid in object_ids}
        return self.update(up.SharedPseudo(marks, ask=ask))

    def preclassify(self, p_owned: Mapping[str, float], threshold: float = 0.5) -> list[str]:
        """The shared/owned pre-classification from a language backend's P(owned).

        The rule is the settings' ``sharedness`` (:class:`~actowl.policies.sharedness.Sharedness`):
        ``hard`` (the paper) gives a full ``Shared`` pseudo-answer to every object of a class
        with P(owned) < threshold and never asks it; ``soft`` gives a fraction of an answer
        growing with P(shared) and keeps the objects as candidates.

        Parameters
        ----------
        p_owned : mapping of class name -> P(owned)
            From a language backend's ``classify``.

        Returns
        -------
        list of str
            The objects given a ``Shared`` pseudo-answer.
        """
        event = up.preclassified(self.model, p_owned, threshold)
        if event is None:
            return []
        self.update(event)
        return list(event.marks)

    # -- the stop rule ------------------------------------------------------------------
    def least_confidence(self) -> float:
        """The lowest top-owner probability among the remaining candidates (1 when none)."""
        ids = self.candidates()
        if not ids:
            return 1.0
        probs = self.owner_probabilities()
        idx = [self._index_of(o) for o in ids]
        return float(probs[idx].max(axis=1).min())

    def confident(self, threshold: float) -> bool:
        """True when every remaining candidate's most probable owner has probability ≥ threshold."""
        return self.least_confidence() >= threshold

    def stop_reason(self, confidence: float | None) -> str | None:
        """Why a session should stop now, or None to ask on.

        The one stop rule of every command: ``no-candidates`` when nothing is left to ask;
        ``confident`` when ``confidence`` is given and every remaining candidate's most
        probable owner has at least that probability (:meth:`confident`); ``singletons``
        when the settings' ``stop_level`` is set and every remaining candidate's conformal
        owner set at that level holds one owner (:meth:`singletons`).
        """
        if not self.candidates():
            return "no-candidates"
        if confidence is not None and self.confident(confidence):
            return "confident"
        level = self.config.stop_level
        if level is not None and self.singletons(level):
            return "singletons"
        return None

    # -- conformal owner sets (actowl.policies.conformal) ------------------------------
    def conformal_threshold(self, level: float) -> float:
        """q̂ of the answers so far at ``level`` (+inf while too few answers were scored).

        The scores are 1 − p̂ of every first answer, p̂ the model's probability of it just
        before (recorded with a calibration or ``stop_level``; none: +inf).
        """
        from actowl.policies.conformal import threshold

        scores = np.array([1.0 - p.p_word for p in self.record.predictions])
        return threshold(scores, level)

    def conformal_sets(
        self, level: float, object_ids: list[str] | None = None
    ) -> dict[str, list[str]]:
        """Each object's conformal owner set at ``level`` (labels in probability order)."""
        from actowl.policies.conformal import sets

        ids = self._ids if object_ids is None else object_ids
        idx = np.array([self._index_of(o) for o in ids], dtype=int)
        probs = self._model_probabilities()[idx]
        member = sets(probs, self.conformal_threshold(level))
        order = np.argsort(-probs, axis=1, kind="stable")
        return {
            oid: [self._words[w] for w in order[j] if member[j, w]] for j, oid in enumerate(ids)
        }

    def singletons(self, level: float) -> bool:
        """True when every remaining candidate's conformal set at ``level`` is one owner."""
        from actowl.policies.conformal import all_singletons

        ids = self.candidates()
        idx = np.array([self._index_of(o) for o in ids], dtype=int)
        probs = self._model_probabilities()[idx]
        return all_singletons(probs, self.conformal_threshold(level))

    # -- ask / tell ---------------------------------------------------------------------
    def candidates(self) -> list[str]:
        """Objects that may be asked now.

        Not yet asked and not pre-classified as shared (soft pre-classification keeps them);
        after "I don't know", again once ``skip_cooldown`` questions later; and, unless
        answers are trusted, a contradicted object up to ``reask_limit`` more times.
        """
        rec = self.record
        reask = self.config.reask_limit
        if reask is None:
            reask = 0 if self.answer_model.trusting else 2
        contradicted = set()
        if reask > 0 and rec.history:
            contradicted = {self._index[o] for o in self.contradictions()}
        out = []
        for n, oid in enumerate(self._ids):
            if n in rec.history:
                if n in contradicted and len(rec.history[n]) <= reask:
                    out.append(oid)
                continue
            if n in rec.pseudo and n not in rec.soft:
                continue
            if n in rec.skipped:
                if (
                    rec.skips[n] <= 1
                    and rec.questions - rec.skipped[n] >= self.config.skip_cooldown
                ):
                    out.append(oid)
                continue
            if n not in rec.asked:
                out.append(oid)
        return out

    def information_gain(self, object_ids: list[str] | None = None) -> dict[str, float]:
        """Exact IG (nats) of asking about each object (default: every candidate)."""
        from actowl.policies.selection import exact_ig

        ids = self.candidates() if object_ids is None else object_ids
        if not ids:
            return {}
        idx = np.array([self._index_of(o) for o in ids], dtype=int)
        pred = answer_predictive(self.spec, self.state, self._obs, idx)
        return dict(zip(ids, exact_ig(pred, self.state.weights()).tolist(), strict=True))

    def ask(self, selector: str | None = None) -> Question | None:
        """The next question, or None when no candidate is left.

        ``selector`` overrides the settings' selector for this question: any name
        :func:`actowl.policies.selection.available_selectors` lists.
        """
        ids = self.candidates()
        if not ids:
            return None
        idx = np.array([self._index_of(o) for o in ids], dtype=int)
        rng = generator(self.seed, Stream.SELECT, self._n_questions, len(self._answers))
        name = selector or self.config.selector
        # a selector that scores each row alone reads one predictive row per kind of alike
        # candidates (a building's thousands of objects: a few thousand kinds)
        by_kind = (
            answer_predictive_by_kind(
                self.spec, self.state, self._obs, idx, memory=self._kept_memory(idx.size)
            )
            if reads_kinds(name)
            else None
        )
        # the built-in look-ahead selectors read the candidates' concept posterior again
        shape = (self.state.n_particles, idx.size, self.spec.n_concepts)
        q_cand = np.empty(shape) if name in LOOKAHEADS else None
        if by_kind is None:
            pred = answer_predictive(
                self.spec, self.state, self._obs, idx, posterior=q_cand, out=self._kept(idx.size)
            )
            kinds = None
        else:
            pred, kinds = by_kind
        context = SelectionContext(
            candidates=idx,
            pred=pred,
            weights=self.state.weights(),
            n_samples=self.config.pseudo_answers,
            model=lambda: self._lookahead(idx, q_cand),
            kinds=kinds,
        )
        choice = choose(rng, name, context)
        by_id = dict(zip(ids, (float(u) for u in choice.utilities), strict=True))
        chosen = ids[choice.index]
        avoid = tuple(dict.fromkeys(w for _, w in self._history.get(self._index[chosen], []) if w))
        return Question(chosen, float(choice.utilities[choice.index]), by_id, choice.tied, avoid)

    # -- question kinds and whom to ask (actowl.policies.kinds) ------------------------
    def _denial_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """The denied objects and their likelihoods ℓ(v), shapes (D,) and (D, W)."""
        return up.denial_rows(self.model, self.record)

    def ask_question(
        self,
        present: list[str] | None = None,
        person_costs: Mapping[str, float] | None = None,
    ) -> KindQuestion | None:
        """The next question of any of the settings' ``kinds``, and whom to ask it.

        Chooses the question and responder with the largest gain per person-second
        (:func:`actowl.policies.kinds.choose`): the gain is the EPIG over the candidates
        with the settings' ``request`` distribution (``selector="epig"``), else the IG.

        Parameters
        ----------
        present : list of str, optional
            The owners who may be asked (default: everyone).
        person_costs : mapping of owner -> factor, optional
            A factor on every question's person-seconds for that person (default 1).

        Raises
        ------
        SceneError
            For an unknown person or a cost factor outside (0, 1000].
        """
        from actowl.policies import kinds as qk

        ids = self.candidates()
        if not ids:
            return None
        owners = self.scene.owners
        people = list(owners) if present is None else list(dict.fromkeys(present))
        factors = dict(person_costs or {})
        bad = [p for p in [*people, *factors] if p not in owners]
        if bad or not people:
            raise SceneError([f"present: {bad[0]!r} is not an owner" if bad else "present: nobody"])
        for who, f in factors.items():
            if isinstance(f, bool) or not isinstance(f, int | float) or not 0.0 < f <= 1000.0:
                raise SceneError([f"person_costs.{who}: must be a number in (0, 1000]"])
        idx = np.array([self._index_of(o) for o in ids], dtype=int)
        pred = answer_predictive(self.spec, self.state, self._obs, idx)
        if self.record.denials:
            d_idx, d_lik = self._denial_rows()
            lik = np.ones((idx.size, len(self._words)))
            where = {n: j for j, n in enumerate(d_idx.tolist())}
            for a, n in enumerate(idx.tolist()):
                if n in where:
                    lik[a] = d_lik[where[n]]
            pred = qk.conditioned(pred, lik)[0]
        weights = self.state.weights()
        area_names = [self.scene.objects[n].area or "" for n in idx]
        areas = np.unique(area_names, return_inverse=True)[1]
        shared = self._words.index(SHARED)
        references = {
            w: n for n, w in self.record.answers.items() if w != shared and w < len(owners)
        }
        words = [owners.index(p) for p in people]
        groups = qk.generate(
            qk.parse_kinds(self.config.kinds), pred, weights, owners=words, areas=areas,
            references=references, subset_size=self.config.subset_size, costs=self.config.costs,
        )  # fmt: skip
        responders = [
            qk.Responder(p, owners.index(p), self.reliability_of(p), float(factors.get(p, 1.0)))
            for p in people
        ]
        request = None
        if self.config.request is not None:
            req = self.config.request
            request = np.array([float(req.get(self.scene.objects[n].class_, 1.0)) for n in idx])
            if request.sum() <= 0:
                request = None
        rng = generator(self.seed, Stream.SELECT, self._n_questions, len(self._answers))
        criterion = "epig" if self.config.selector == "epig" else "ig"
        c = qk.choose(rng, groups, pred, weights, responders, criterion=criterion, request=request)
        word = self._words[c.word] if c.word >= 0 else None
        ref = self._ids[c.reference] if c.reference >= 0 else None
        objs = tuple(ids[a] for a in c.objects)
        return KindQuestion(c.kind, objs, word, ref, c.responder, c.gain, c.cost, c.utility, c.tied)

    def tell_reply(self, question: KindQuestion, reply: str | list[str] | None) -> None:
        """Record the reply to a :class:`KindQuestion` and update the model once.

        ``reply``: whose — an owner or ``shared``; confirm-owner — ``yes``/``no``;
        same-owner — ``same``/``different``; which-mine — the objects that are the person's
        (a list, possibly empty). None or ``unknown``: "I don't know" (the objects wait).

        Raises
        ------
        SceneError
            For a reply that does not fit the kind.
        """
        q = question
        who = q.responder
        if q.kind == "whose":
            if reply is None or reply == "unknown":
                self.skip(q.objects[0])
            else:
                self.tell(q.objects[0], str(reply), who)
            return
        if reply is None or reply == "unknown":
            for oid in q.objects:
                self.skip(oid)
            return
        assert q.word is not None
        if q.kind == "which-mine":
            if isinstance(reply, str) or not all(isinstance(o, str) for o in reply):
                raise SceneError(["reply: which-mine takes a list of object ids"])
            named = set(reply)
            if not named <= set(q.objects):
                raise SceneError([f"reply: {sorted(named - set(q.objects))[0]!r} was not asked"])
            yes, no = [o for o in q.objects if o in named], [o for o in q.objects if o not in named]
        else:
            ok = {"confirm-owner": ("yes", "no"), "same-owner": ("same", "different")}[q.kind]
            if reply not in ok:
                raise SceneError([f"reply: {q.kind} takes {ok[0]!r} or {ok[1]!r}, not {reply!r}"])
            yes, no = (list(q.objects), []) if reply == ok[0] else ([], list(q.objects))
        # every denial and answer in the record, then one UPDATE-MODEL
        events: list[up.Denied | up.Told] = [up.Denied(oid, q.word, who) for oid in no]
        events += [up.Told(oid, q.word, who) for oid in yes]
        self.update(up.Batch(tuple(events)))

    def _kept_memory(self, n_candidates: int) -> np.ndarray | None:
        """Flat memory for the candidates' answer predictive (one row per candidate or per
        kind), kept between questions when it is large (:data:`KEEP_PREDICTIVE`); None for a
        fresh array."""
        size = self.state.n_particles * n_candidates * self.spec.n_words
        if size < KEEP_PREDICTIVE:
            self._predictive_memory = None
            return None
        if self._predictive_memory is None or self._predictive_memory.size < size:
            self._predictive_memory = np.empty(size)
        return self._predictive_memory

    def _kept(self, n_candidates: int) -> np.ndarray | None:
        """:meth:`_kept_memory` as the (R, A, W) array of the candidates' predictive."""
        memory = self._kept_memory(n_candidates)
        if memory is None:
            return None
        R, W = self.state.n_particles, self.spec.n_words
        return memory[: R * n_candidates * W].reshape(R, n_candidates, W)

    def _index_of(self, object_id: str) -> int:
        return self.model.index_of(object_id)

    def _lookahead(self, idx: np.ndarray, q_cand: np.ndarray | None = None) -> LookaheadModel:
        """What the look-ahead selectors read beyond the answer predictive (built on demand).

        ``q_cand``: the candidates' concept posterior, when the predictive kept it; each
        object's row is its own, so only the other objects' rows are computed.
        """
        from actowl.core.predictive import concept_posterior, word_probabilities

        s = self.state
        spec = self.spec
        every = np.arange(len(self._ids))
        if q_cand is None:
            q_all = concept_posterior(spec, s, self._obs, every, with_answer=True)
        else:
            q_all = np.empty((s.n_particles, every.size, spec.n_concepts))
            q_all[:, idx] = q_cand
            rest = np.setdiff1d(every, idx)
            if rest.size:
                q_all[:, rest] = concept_posterior(spec, s, self._obs, rest, with_answer=True)
        return LookaheadModel(
            q_all=q_all,
            counts=s.n_lw,
            concepts=s.C[:, idx],
            word_probs=lambda counts: word_probabilities(spec, counts),
            local=spec.elimination <= 0.0,
            elimination=(spec.hyper.beta, spec.elimination) if spec.elimination > 0.0 else None,
        )

    def tell(
        self,
        object_id: str,
        answer: str,
        responder: str | None = None,
        *,
        replace_old: bool = False,
    ) -> UpdateInfo:
        """Record an answer (an owner's name or ``shared``) and update the model.

        Parameters
        ----------
        responder : str, optional
            Who answered (used by ``reliability="learn"`` and to ask someone else next time).
        replace_old : bool
            Drop earlier answers about this object ("this is now Jiro's"). With
            ``reliability="trust"`` a new answer always replaces the old one.

        Returns
        -------
        UpdateInfo
            The filter's diagnostics of the update (ESS and resampling of every step), also
            kept as :attr:`last_update`.

        Raises
        ------
        SceneError
            For an unknown object or an answer outside the owners and ``shared`` (the
            learner is left as it was).
        """
        return self.update(up.Told(object_id, answer, responder, replace_old))

    def observe_use(self, object_id: str, user: str, count: int = 1) -> UpdateInfo:
        """Record that ``user`` was seen using an object (observed use) and update the model."""
        return self.update(up.Seen(object_id, user, count))

    def forget(self, object_id: str) -> UpdateInfo:
        """Drop every answer about an object (its situation changed): it may be asked again."""
        return self.update(up.Forgotten(object_id))

    def skip(self, object_id: str) -> None:
        """\"I don't know\": no model change; the object waits ``skip_cooldown`` questions."""
        self.update(up.Skipped(object_id))

    def deny(self, object_id: str, owner: str, responder: str | None = None) -> None:
        """\"No, it's not ``owner``'s\": the denial is recorded (the object stays a candidate)
        and the model updated once; the particles are reweighted by its exact likelihood
        through ``responder``'s reliability (docs/kinds.md), as :meth:`tell_reply` does.

        Raises
        ------
        SceneError
            For an unknown object or owner.
        """
        self.update(up.Denied(object_id, owner, responder))

    # -- read-out -------------------------------------------------------------------------
    def _model_probabilities(self) -> np.ndarray:
        """P(owner_n = w) as the model gives it, before calibration, shape (N, W)."""
        if self._probs_cache is None:
            probs = owner_marginals(self.spec, self.state, self._obs)
            if self.record.denials:  # "no" replies condition the denied objects' read-out
                idx, probs_d = up.denied_marginals(self.model, self.record, self.spec,
                                                   self.state, self._obs)  # fmt: skip
                probs[idx] = probs_d
            probs.flags.writeable = False  # shared by copies of the learner
            self._probs_cache = probs
        return self._probs_cache

    @property
    def deviation(self) -> float | None:
        """The learned deviation rate ε (``calibration="deviation"``; None otherwise)."""
        if self.config.calibration != "deviation":
            return None
        preds = self.record.predictions
        top = np.array([p.p_top for p in preds])
        right = np.array([p.right for p in preds], dtype=bool)
        return deviation_rate(top, right, len(self._words), self.config.deviation_prior)

    @property
    def prequential(self) -> list[tuple[str, str, float, float, bool]]:
        """What the model predicted just before each first answer about an object.

        (object, answer, the probability it gave that answer, the probability of its most
        probable owner, whether that owner was the answer) — uncalibrated, in answer order.
        Kept only with a calibration (empty with ``calibration="none"``: no extra read-out
        per answer).
        """
        return [
            (self._ids[p.object], self._words[p.word], p.p_word, p.p_top, p.right)
            for p in self.record.predictions
        ]

    def owner_probabilities(self) -> np.ndarray:
        """P(owner_n = w), shape (N, W); words are the owners then ``shared``.

        With ``calibration="deviation"`` the objects nobody has answered about are mixed with
        the learned deviation rate (:func:`actowl.policies.calibration.calibrate`).
        """
        probs = self._model_probabilities()
        eps = self.deviation
        if eps is None:
            return probs.copy()
        unanswered = np.ones(len(self._ids), dtype=bool)
        unanswered[list(self.record.history)] = False
        return calibrate(probs, eps, unanswered)

    def ownership(self) -> dict[str, Belief]:
        """Per object: the probability of every owner and ``shared``, and the MAP owner."""
        probs = self.owner_probabilities()
        out = {}
        for n, oid in enumerate(self._ids):
            p = probs[n]
            best = int(np.argmax(p))
            out[oid] = Belief(
                owner=self._words[best],
                confidence=float(p[best]),
                probabilities={w: float(v) for w, v in zip(self._words, p, strict=True)},
            )
        return out

    def map_concepts(self) -> np.ndarray:
        """C_{1:N} of the point-estimate particle (``config.map_rule``), shape (N,), for ARI."""
        return self.state.C[pf.map_particle(self.state, self.config.map_rule)].copy()

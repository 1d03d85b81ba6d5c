"""The ask/tell learner: the object a robot asks about next, and what it believes so far.

The learner holds its :class:`~actowl.engine.settings.Settings`, a
:class:`~actowl.engine.state.Record` of what it was told (a value: every step returns a new
one) and the particle approximation computed from them. Its components are small and
replaceable: the question selector (:mod:`actowl.policies.selection`), the answer model
(:mod:`actowl.policies.answers`), the pre-classification (:mod:`actowl.policies.sharedness`),
the weight learning (:mod:`actowl.policies.relevance`) and the read-out's calibration
(:mod:`actowl.policies.calibration`). One stop rule (:meth:`Learner.stop_reason`) serves
``simulate``, ``benchmark``, ``ask`` and ``serve``.

UPDATE-MODEL (the paper's Algorithm 1) is implemented by rebuilding the particle
approximation from all observations after each answer, with the answered objects processed
first in the order they were answered, from a stream seeded by (seed, number of answers).
That makes the learner's state a pure function of scene + answers + seed (what the
persistent store relies on), keeps every particle consistent with every answer, and costs a
few milliseconds at the paper's sizes (docs/method.md has the measurements and the
alternatives).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from actowl.core import filter as pf
from actowl.core.features import Features, build_features
from actowl.core.predictive import (
    answer_predictive,
    answer_predictive_by_kind,
    owner_marginals,
)
from actowl.core.streams import Stream, generator
from actowl.engine import state as st
from actowl.engine.heap import keep_freed_memory
from actowl.engine.settings import BLOCKS, Settings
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
from actowl.scenes.scene import SHARED, Scene, SceneError, normalise_owner

#: Beyond this many objects ``update="auto"`` is incremental (docs/method.md).
REBUILD_MAX_OBJECTS = 200
#: From this many numbers (64 MB) the candidates' answer predictive is written into memory the
#: learner keeps between questions. An array that large is mapped afresh by the allocator at
#: every ask, and the kernel's page faults on it cost up to as much as its arithmetic
#: (docs/method.md, "Distance to the arithmetic floor"); smaller ones reuse freed memory
#: (:mod:`actowl.engine.heap` keeps blocks up to 32 MiB in the heap).
KEEP_PREDICTIVE = 8_000_000
#: Up to this many objects a move of the learned weights on the incremental path rebuilds
#: the particles from every observation with the new weights (about 0.2 CPU-s at 1 000
#: objects and 20 owners, 0.7 at 2 000 and 50 owners: with its question, under a second);
#: beyond, the particles are reweighted to the new weights' target instead
#: (:func:`~actowl.core.filter.retarget`, docs/method.md, "UPDATE-MODEL after an answer").
MOVE_REBUILD_MAX_OBJECTS = 2000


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


#: The learner's settings under their former name.
LearnerConfig = Settings
__all__ = [
    "Belief",
    "Learner",
    "LearnerConfig",
    "Question",
    "Settings",
    "make_spec",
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
class Belief:
    """Posterior ownership of one object."""

    owner: str
    confidence: float
    probabilities: dict[str, float]


def make_spec(scene: Scene, features: Features, config: Settings) -> pf.ModelSpec:
    """The model for a scene: sizes, hyperparameters and weights.

    ``config.weights`` may hold the paper's modality weights (position, attribute, answer)
    and per-block attribute weights (class, color, size, shape); any block weight, or
    ``weights="auto"``, switches the attributes to one Dirichlet-multinomial per block.
    """
    weights = {"position": 1.0, "attribute": 1.0, "answer": 5.0, "use": 1.0}
    if scene.model.weights is not None:
        weights.update(scene.model.weights.model_dump())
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
    )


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
    >>> q = learner.ask(); learner.tell(q.object_id, "hanako")
    >>> learner.ownership()["cup-1"].owner
    """

    def __init__(self, scene: Scene, config: Settings | None = None, seed: int = 0):
        keep_freed_memory()  # once per process: work arrays stay mapped between questions
        self.scene = scene
        self.config = config or Settings()
        self.seed = int(seed)
        if self.config.components is not None:
            features = build_features(
                scene, n_components=self.config.components, ablation=self.config.ablation
            )
        else:
            features = build_features(scene, ablation=self.config.ablation)
        self.features = features
        self.spec = make_spec(scene, features, self.config)
        self.answer_model = AnswerModel(self.config.reliability, self.config.reliability_value)
        self.sharedness = Sharedness(self.config.sharedness)
        self._ids = scene.object_ids
        self._index = {oid: n for n, oid in enumerate(self._ids)}
        self._words = scene.answer_words
        users = {u: j for j, u in enumerate(scene.owners)}
        sightings = np.zeros((len(self._ids), len(scene.owners)))
        for n, obj in enumerate(scene.objects):
            for who in obj.seen:
                sightings[n, users[who]] += 1
        self.record = st.Record(sightings=sightings)
        self._obs_base = pf.Observations.from_features(
            features, np.full(len(self._ids), pf.NO_ANSWER), np.zeros(len(self._ids))
        )
        self._state: pf.ParticleState | None = None
        self._obs: pf.Observations
        self._loo_cache: np.ndarray | None = None
        self._probs_cache: np.ndarray | None = None
        self._predictive_memory: np.ndarray | None = None
        self.update_model()

    @property
    def settings(self) -> Settings:
        """The learner's settings (the same object as ``config``)."""
        return self.config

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

    def observations(self) -> pf.Observations:
        """The filter's observations of the record: answers (or, unless answers are trusted,
        their evidence), pseudo-answers and sightings."""
        rec = self.record
        answers = np.full(len(self._ids), pf.NO_ANSWER)
        weight = np.zeros(len(self._ids))
        count = np.ones(len(self._ids))
        shared = self._words.index(SHARED)
        for n, (w_pseudo, c_pseudo) in rec.pseudo.items():
            answers[n], weight[n], count[n] = shared, w_pseudo, c_pseudo
        for n, w in rec.answers.items():
            answers[n], weight[n], count[n] = w, self.spec.w_answer, 1.0
        base = self._obs_base
        if rec.sightings.any():
            base = replace(base, sightings=rec.sightings.copy())
        if self.answer_model.trusting:
            return base.with_answers(answers, weight, count)
        W = len(self._words)
        evidence = self.answer_model.evidence(rec.history, len(self._ids), W, rec.reliabilities)
        for n in rec.pseudo:
            if n not in rec.history:
                evidence[n] = np.eye(W)[shared]
        for n in rec.history:
            answers[n] = int(np.argmax(evidence[n]))
        return base.with_answers(answers, weight, count, evidence)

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

    # -- UPDATE-MODEL ------------------------------------------------------------------
    def update_model(self) -> list[pf.StepInfo]:
        """UPDATE-MODEL: rebuild the particles from every observation so far.

        Then the learned components take their turn: the weights (``weights="auto"``) and
        the reliabilities (``reliability="learn"``) are re-fitted to the new particles, and
        when they change the particles are rebuilt with them.
        """
        obs = self.observations()
        state, infos = self._rebuild(obs)
        if self.config.weights == "auto" and self._relearn(state, obs):
            state, infos = self._rebuild(obs)
        if self.config.reliability == "learn" and self._learn_reliability(state, obs):
            obs = self.observations()
            state, infos = self._rebuild(obs)
        self._set(state, obs)
        return infos

    def _set(self, state: pf.ParticleState, obs: pf.Observations) -> None:
        self._state = state
        self._obs = obs
        self._loo_cache = None
        self._probs_cache = None

    def _rebuild(self, obs: pf.Observations) -> tuple[pf.ParticleState, list[pf.StepInfo]]:
        rec = self.record
        rng = generator(self.seed, Stream.REBUILD, rec.n_answers, len(rec.pseudo))
        state, infos = pf.run(rng, self.spec, obs, rec.order(len(self._ids)), self.config.particles)
        for _ in range(self.config.rejuvenation):
            state = pf.gibbs_sweep(rng, self.spec, state, obs)
        return state, infos

    def _absorb(self, n: int) -> None:
        """The incremental UPDATE-MODEL of a first answer about object ``n``."""
        rng = generator(self.seed, Stream.ABSORB, len(self.record.answers))
        obs = self.observations()
        state, _ = pf.absorb_answer(rng, self.spec, self.state, obs, n)
        due = relearn_due(self.record.answers, n)
        before = self.spec
        if self.config.weights == "auto" and due and self._relearn(state, obs):
            state = self._move_weights(before, state, obs)
        self._set(state, obs)

    def _move_weights(
        self, before: pf.ModelSpec, state: pf.ParticleState, obs: pf.Observations
    ) -> pf.ParticleState:
        """The particles after the learned weights moved from ``before`` to ``self.spec`` on
        the incremental path: rebuilt from every observation with the new weights up to
        :data:`MOVE_REBUILD_MAX_OBJECTS` objects; beyond, the same assignments reweighted to
        the new weights' target (:func:`~actowl.core.filter.retarget`, resampled when
        ESS < R/2)."""
        if len(self._ids) <= MOVE_REBUILD_MAX_OBJECTS:
            return self._rebuild(obs)[0]
        rng = generator(self.seed, Stream.RETARGET, len(self.record.answers))
        return pf.retarget(rng, before, self.spec, state)[0]

    def _loo_predictive(self) -> np.ndarray:
        """P(owner_n = w | everything but n's own answers) for every object, shape (N, W)."""
        if self._loo_cache is None:
            from actowl.core.predictive import loo_answer_predictive

            idx = np.arange(len(self._ids))
            pred = loo_answer_predictive(self.spec, self.state, self._obs, idx)
            self._loo_cache = np.einsum("r,raw->aw", self.state.weights(), pred)
        return self._loo_cache

    def _learn_reliability(self, state: pf.ParticleState, obs: pf.Observations) -> bool:
        """EM for one reliability per responder; True when any changed by more than 0.02."""
        from actowl.core.predictive import loo_answer_predictive
        from actowl.policies.answers import CHANGE

        rec = self.record
        answered = np.array(sorted(rec.history), dtype=int)
        if answered.size < 2:
            return False
        pred = np.einsum(
            "r,raw->aw", state.weights(), loo_answer_predictive(self.spec, state, obs, answered)
        )
        rho = self.answer_model.learn(pred, answered.tolist(), rec.history, rec.reliabilities)
        changed = any(abs(rho[w] - self.reliability_of(w)) > CHANGE for w in rho)
        self.record = replace(rec, reliabilities=st._frozen({**rec.reliabilities, **rho}))
        return changed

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

    def _relearn(self, state: pf.ParticleState, obs: pf.Observations) -> bool:
        """``weights="auto"``: re-fit the weights to the answers; True when they changed."""
        from actowl.policies.relevance import learn_weights

        answers = self.record.answers
        if self.spec.block_weights is None or len(set(answers.values())) < 2:
            return False
        start = np.concatenate([[self.spec.w_position], self.spec.block_weights])
        new, _ = learn_weights(self.spec, state, obs, np.array(list(answers)), start=start)
        if np.array_equal(new, start):
            return False
        self.spec = replace(
            self.spec, w_position=float(new[0]), w_phi=float(new[0]), block_weights=new[1:]
        )
        return True

    @property
    def learned_weights(self) -> dict[str, float]:
        """The position and per-block attribute weights in use (learned with ``weights="auto"``)."""
        out = {"position": float(self.spec.w_position)}
        if self.spec.block_weights is not None:
            names = [b for b in BLOCKS if b in self.features.blocks]
            out.update({b: float(w) for b, w in zip(names, self.spec.block_weights, strict=True)})
        else:
            out["attribute"] = float(self.spec.w_attribute)
        return out

    @property
    def state(self) -> pf.ParticleState:
        """The particle approximation (computed from the record)."""
        assert self._state is not None
        return self._state

    # -- the pre-classification hook ---------------------------------------------------
    def add_shared_pseudo_answers(
        self,
        object_ids: list[str],
        weight: float | None = None,
        *,
        fraction: float = 1.0,
        ask: bool = False,
    ) -> None:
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
        w = self._pseudo_weight() if weight is None else float(weight)
        marks = {self._index_of(oid): (w * fraction, fraction) for oid in object_ids}
        self.record = st.pseudo_answered(self.record, marks, ask=ask)
        self.update_model()

    def _pseudo_weight(self) -> float:
        w = self.config.pseudo_answer_weight
        return self.spec.w_answer if w is None else float(w)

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
        classes = [(o.id, o.class_) for o in self.scene.objects]
        fractions = self.sharedness.fractions(classes, p_owned, threshold)
        if fractions:
            w = self._pseudo_weight()
            marks = {self._index_of(oid): (w * f, f) for oid, f in fractions.items()}
            self.record = st.pseudo_answered(self.record, marks, ask=self.sharedness.asks_shared)
            self.update_model()
        return list(fractions)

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
        probable owner has at least that probability (:meth:`confident`).
        """
        if not self.candidates():
            return "no-candidates"
        if confidence is not None and self.confident(confidence):
            return "confident"
        return None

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
        n = self._index.get(object_id)
        return self.scene.index_of(object_id) if n is None else n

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
    ) -> None:
        """Record an answer (an owner's name or ``shared``) and update the model.

        Parameters
        ----------
        responder : str, optional
            Who answered (used by ``reliability="learn"`` and to ask someone else next time).
        replace_old : bool
            Drop earlier answers about this object ("this is now Jiro's"). With
            ``reliability="trust"`` a new answer always replaces the old one.

        Raises
        ------
        SceneError
            For an unknown object or an answer outside the owners and ``shared``.
        """
        n = self._index_of(object_id)
        word = normalise_owner(self.scene, answer)
        rec = self.record
        fresh = n not in rec.answers and n not in rec.pseudo
        w = self._words.index(word)
        if self.config.calibration != "none" and n not in rec.history:
            # the read-out of object n alone, whether or not every object's is cached, so
            # that the record does not depend on what was read before
            row = owner_marginals(self.spec, self.state, self._obs, np.array([n]))[0]
            top = int(np.argmax(row))
            p = st.Prediction(n, w, float(row[w]), float(row[top]), top == w)
            rec = replace(rec, predictions=(*rec.predictions, p))
        keep_old = not (replace_old or self.answer_model.trusting)
        self.record = st.told(rec, n, w, responder, keep_old=keep_old)
        if fresh and self._incremental() and self.answer_model.trusting:
            self._absorb(n)
        else:
            self.update_model()

    def observe_use(self, object_id: str, user: str, count: int = 1) -> None:
        """Record that ``user`` was seen using an object (observed use) and update the model."""
        n = self._index_of(object_id)
        if user not in self.scene.owners:
            raise SceneError([f"seen: {user!r} is not an owner of this scene"])
        self.record = st.seen_using(self.record, n, self.scene.owners.index(user), count)
        self.update_model()

    def forget(self, object_id: str) -> None:
        """Drop every answer about an object (its situation changed): it may be asked again."""
        self.record = st.forgotten(self.record, self._index_of(object_id))
        self.update_model()

    def _incremental(self) -> bool:
        mode = self.config.update
        return mode == "incremental" or (mode == "auto" and len(self._ids) > REBUILD_MAX_OBJECTS)

    def skip(self, object_id: str) -> None:
        """\"I don't know\": no model change; the object waits ``skip_cooldown`` questions."""
        self.record = st.skipped(self.record, self._index_of(object_id))

    # -- read-out -------------------------------------------------------------------------
    def _model_probabilities(self) -> np.ndarray:
        """P(owner_n = w) as the model gives it, before calibration, shape (N, W)."""
        if self._probs_cache is None:
            self._probs_cache = owner_marginals(self.spec, self.state, self._obs)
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

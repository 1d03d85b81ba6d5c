"""The ask/tell learner: the object a robot asks about next, and what it believes so far.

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
from dataclasses import dataclass, field, replace

import numpy as np

from actowl.core import filter as pf
from actowl.core.features import Features, build_features
from actowl.core.model import Hyperparameters
from actowl.core.predictive import answer_predictive, owner_marginals
from actowl.policies.calibration import (
    CALIBRATIONS,
    DEVIATION_PRIOR,
    calibrate,
    check_prior,
    deviation_rate,
)
from actowl.policies.selection import LookaheadModel, get_selector
from actowl.scenes.scene import SHARED, Scene, SceneError, normalise_owner

REBUILD_MAX_OBJECTS = 200
#: How reliable a person's answer is taken to be when weighing the language's guess against it.
ANSWER_RELIABILITY = 0.99


def soft_fraction(p_shared: float) -> float:
    """How much of an answer a soft ``Shared`` pseudo-answer is worth.

    Evidence of different reliabilities is weighed by its log-odds (as naive Bayes does):
    the language's P(shared) carries logit(P(shared)) nats against a person's
    logit(ANSWER_RELIABILITY), so the fraction is their ratio, clipped to [0, 1]. P(shared)
    = 0.5 is no evidence; 0.65 (a leaning, like "Box") is 0.13 of an answer; 0.9 is 0.48;
    0.99 and above is a full answer.
    """
    p = min(max(float(p_shared), 1e-12), 1.0 - 1e-12)
    ratio = np.log(p / (1.0 - p)) / np.log(ANSWER_RELIABILITY / (1.0 - ANSWER_RELIABILITY))
    return float(min(1.0, max(0.0, ratio)))


@dataclass(frozen=True)
class LearnerConfig:
    """Configuration of a learner (every default is the paper's or docs/method.md's).

    Attributes
    ----------
    particles : int
        R (paper: 100).
    selector : str
        ``paper-ig`` (the paper's estimator), ``exact-ig``, ``ig-min``, ``random``,
        ``lookahead`` / ``expected-accuracy`` (the expected change of every owner marginal,
        :func:`actowl.policies.selection.lookahead_gain`) or ``hybrid`` (exact IG plus the chance the
        current guess is wrong, :func:`actowl.policies.selection.hybrid_utility`).
    pseudo_answers : int
        J for ``paper-ig`` (paper: 10).
    concepts, components : int or None
        L and K; None takes the scene's ``model`` block, else L = U + 1 and K = areas or L.
    weights : mapping, "auto" or None
        Modality weights {position, attribute, answer} and optionally per-block attribute
        weights {class, color, size, shape}; None takes the scene's, else the paper's
        (1, 1, 5). ``"auto"`` learns position and block weights from the answers
        (:mod:`actowl.policies.relevance`).
    pseudo_answer_weight : float or None
        ω for the ``Shared`` pseudo-answers of the pre-classification; None = ω_answer.
    ablation : str or None
        ``color-only``, ``position-only`` or ``attribute-only``.
    rejuvenation : int
        Gibbs sweeps over (C, i) after each UPDATE-MODEL (0 = plain RBPF, as the paper).
    map_rule : {"joint", "weight"}
        Which particle's C_{1:N} is the point estimate (see :func:`actowl.core.filter.map_particle`).
    sharedness : {"hard", "soft"}
        How the pre-classification is used (:meth:`Learner.preclassify`).
    elimination : float or None
        Strength of the concept → owner matching prior in the read-out and the answer
        predictive (:func:`actowl.core.predictive.word_probabilities`); None = off (the paper).
    reliability : {"trust", "fixed", "learn"}
        How far an answer is believed. ``trust`` (the paper): every answer is right and a new
        answer about an object replaces the old one. ``fixed``: an answer is right with
        probability ``reliability_value``, several answers about one object combine, and a
        contradicted object may be asked again. ``learn``: as ``fixed`` with one reliability
        per responder, learned from how their answers agree with the rest (Beta prior with
        mean ``reliability_value`` and the weight of 5 answers).
    use_observations : bool
        Use who was seen using an object (the scene's ``seen`` lists and
        :meth:`Learner.observe_use`) as a weak modality (weight ``use``, default 1).
    reask_limit : int or None
        How many more times a contradicted object may be asked (None: 0 with ``trust``, 2
        otherwise — a second opinion, and a third to break a tie).
    skip_cooldown : int
        After "I don't know" an object is left out for this many questions, then may be
        asked once more.
    update : {"auto", "rebuild", "incremental"}
        UPDATE-MODEL after an answer: ``rebuild`` reprocesses every object, answered first;
        ``incremental`` reweights the particles by the answer's predictive and redraws that
        object (:func:`actowl.core.filter.absorb_answer`); ``auto`` rebuilds up to
        ``REBUILD_MAX_OBJECTS`` objects and is incremental beyond (docs/method.md).
    calibration : {"none", "deviation"}
        ``deviation`` lets every object nobody has answered about depart from the model's
        prediction at a rate learned from the session's own out-of-sample predictions of
        its answers (:mod:`actowl.policies.calibration`); ``none`` reads the model as it is (the
        paper).
    deviation_prior : (mean, strength)
        The prior of that rate: ``strength`` answers' worth at rate ``mean``.
    hyper : Hyperparameters
    """

    particles: int = 100
    selector: str = "paper-ig"
    pseudo_answers: int = 10
    concepts: int | None = None
    components: int | None = None
    weights: Mapping[str, float] | str | None = None
    pseudo_answer_weight: float | None = None
    ablation: str | None = None
    rejuvenation: int = 0
    map_rule: str = "joint"
    update: str = "auto"
    sharedness: str = "hard"
    elimination: float | None = None
    reliability: str = "trust"
    use_observations: bool = True
    reliability_value: float = 0.9
    reask_limit: int | None = None
    skip_cooldown: int = 3
    calibration: str = "none"
    deviation_prior: tuple[float, float] = DEVIATION_PRIOR
    hyper: Hyperparameters = field(default_factory=Hyperparameters)

    def __post_init__(self) -> None:
        get_selector(self.selector)  # a one-line error for an unknown name or a broken plugin
        if self.particles < 1:
            raise ValueError("particles must be at least 1")
        if self.pseudo_answers < 1:
            raise ValueError("pseudo-answers must be at least 1")
        if self.update not in ("auto", "rebuild", "incremental"):
            raise ValueError(
                f"unknown update {self.update!r} (expected auto, rebuild or incremental)"
            )
        if isinstance(self.weights, str) and self.weights != "auto":
            raise ValueError(f"unknown weights {self.weights!r} (expected a mapping or 'auto')")
        if self.reliability not in ("trust", "fixed", "learn"):
            raise ValueError(
                f"unknown reliability {self.reliability!r} (expected trust, fixed or learn)"
            )
        if not 0.0 < self.reliability_value <= 1.0:
            raise ValueError("reliability_value must be in (0, 1]")
        if self.sharedness not in ("hard", "soft"):
            raise ValueError(f"unknown sharedness {self.sharedness!r} (expected hard or soft)")
        if self.elimination is not None and self.elimination < 0:
            raise ValueError("elimination strength must be >= 0")
        if self.calibration not in CALIBRATIONS:
            raise ValueError(
                f"unknown calibration {self.calibration!r} (expected {' or '.join(CALIBRATIONS)})"
            )
        check_prior(self.deviation_prior)
        if self.map_rule not in ("joint", "weight"):
            raise ValueError(f"unknown map rule {self.map_rule!r} (expected joint or weight)")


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


BLOCKS = ("class", "color", "size", "shape")


def make_spec(scene: Scene, features: Features, config: LearnerConfig) -> pf.ModelSpec:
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
        unknown = set(config.weights) - set(weights) - set(BLOCKS)
        if unknown:
            raise ValueError(f"unknown modality weight(s): {', '.join(sorted(unknown))}")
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
    config : LearnerConfig, optional
    seed : int
        The single source of randomness; the same scene, config, seed and answers give the
        same questions and beliefs.

    Examples
    --------
    >>> learner = Learner(scene, seed=0)            # doctest: +SKIP
    >>> q = learner.ask(); learner.tell(q.object_id, "hanako")
    >>> learner.ownership()["cup-1"].owner
    """

    def __init__(self, scene: Scene, config: LearnerConfig | None = None, seed: int = 0):
        self.scene = scene
        self.config = config or LearnerConfig()
        self.seed = int(seed)
        if self.config.components is not None:
            features = build_features(
                scene, n_components=self.config.components, ablation=self.config.ablation
            )
        else:
            features = build_features(scene, ablation=self.config.ablation)
        self.features = features
        self.spec = make_spec(scene, features, self.config)
        self._ids = scene.object_ids
        self._index = {oid: n for n, oid in enumerate(self._ids)}
        self._words = scene.answer_words
        self._answers: dict[int, int] = {}  # object index -> latest word index, in answer order
        # object index -> every (word index, responder) given about it, oldest first
        self._history: dict[int, list[tuple[int, str | None]]] = {}
        self._skipped: dict[int, int] = {}  # object index -> question count at the last skip
        self._skips: dict[int, int] = {}
        self._reliability: dict[str | None, float] = {}
        self._loo_cache: np.ndarray | None = None
        self._probs_cache: np.ndarray | None = None
        # with calibration: (object index, answer word, P(that word) and the top probability,
        # both just before the first answer about it, and whether the top owner was the answer)
        self._prequential: list[tuple[int, int, float, float, bool]] = []
        # object index -> (weight, count) of a Shared pseudo-answer; soft ones stay candidates
        self._pseudo: dict[int, tuple[float, float]] = {}
        self._soft: set[int] = set()
        self._asked: set[int] = set()
        self._n_questions = 0
        self._obs_base = pf.Observations.from_features(
            features, np.full(len(self._ids), pf.NO_ANSWER), np.zeros(len(self._ids))
        )
        users = {u: j for j, u in enumerate(scene.owners)}
        self._sightings = np.zeros((len(self._ids), len(scene.owners)))
        for n, obj in enumerate(scene.objects):
            for who in obj.seen:
                self._sightings[n, users[who]] += 1
        self._state: pf.ParticleState | None = None
        self.update_model()

    # -- observations ----------------------------------------------------------------
    @property
    def answers(self) -> dict[str, str]:
        """Object id → answer (owner name or ``shared``) for every real answer, in order."""
        return {self._ids[n]: self._words[w] for n, w in self._answers.items()}

    @property
    def pseudo_shared(self) -> list[str]:
        """Objects carrying a ``Shared`` pseudo-answer from the pre-classification."""
        return [self._ids[n] for n in self._pseudo]

    def observations(self) -> pf.Observations:
        answers = np.full(len(self._ids), pf.NO_ANSWER)
        weight = np.zeros(len(self._ids))
        count = np.ones(len(self._ids))
        shared = self._words.index(SHARED)
        for n, (w_pseudo, c_pseudo) in self._pseudo.items():
            answers[n], weight[n], count[n] = shared, w_pseudo, c_pseudo
        for n, w in self._answers.items():
            answers[n], weight[n], count[n] = w, self.spec.w_answer, 1.0
        base = self._obs_base
        if self._sightings.any():
            base = replace(base, sightings=self._sightings.copy())
        if self.config.reliability == "trust":
            return base.with_answers(answers, weight, count)
        W = len(self._words)
        evidence = np.ones((len(self._ids), W))
        for n in self._pseudo:
            evidence[n] = np.eye(W)[shared]
        for n, hist in self._history.items():
            evidence[n] = 1.0
            for w, who in hist:
                rho = self.reliability_of(who)
                evidence[n] *= rho * (np.arange(W) == w) + (1.0 - rho) / W
            evidence[n] /= evidence[n].max()
            answers[n] = int(np.argmax(evidence[n]))
        return base.with_answers(answers, weight, count, evidence)

    def reliability_of(self, responder: str | None) -> float:
        """How likely an answer from ``responder`` is to be right (1 with ``trust``)."""
        if self.config.reliability == "trust":
            return 1.0
        if self.config.reliability == "fixed":
            return self.config.reliability_value
        return self._reliability.get(responder, self.config.reliability_value)

    @property
    def reliabilities(self) -> dict[str | None, float]:
        """The learned reliability of every responder seen so far (``reliability="learn"``)."""
        return dict(self._reliability)

    @property
    def answer_history(self) -> dict[str, list[tuple[str, str | None]]]:
        """Object id → every (answer, responder) given about it, oldest first."""
        return {
            self._ids[n]: [(self._words[w], who) for w, who in hist]
            for n, hist in self._history.items()
        }

    def _n_answers(self) -> int:
        return sum(len(h) for h in self._history.values())

    def _order(self) -> list[int]:
        first = [*self._answers, *(n for n in self._pseudo if n not in self._answers)]
        seen = set(first)
        return first + [n for n in range(len(self._ids)) if n not in seen]

    def update_model(self) -> list[pf.StepInfo]:
        """UPDATE-MODEL: rebuild the particles from every observation so far."""
        obs = self.observations()
        state, infos = self._rebuild(obs)
        if self.config.weights == "auto" and self._relearn(state, obs):
            state, infos = self._rebuild(obs)
        if self.config.reliability == "learn" and self._learn_reliability(state, obs):
            obs = self.observations()
            state, infos = self._rebuild(obs)
        self._state = state
        self._obs = obs
        self._loo_cache = None
        self._probs_cache = None
        return infos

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

        answered = np.array(sorted(self._history), dtype=int)
        if answered.size < 2:
            return False
        pred = np.einsum(
            "r,raw->aw", state.weights(), loo_answer_predictive(self.spec, state, obs, answered)
        )
        W = len(self._words)
        prior_a = 5.0 * self.config.reliability_value
        prior_b = 5.0 * (1.0 - self.config.reliability_value)
        rows = [
            (who, float(pred[j, w]))
            for j, n in enumerate(answered)
            for w, who in self._history[int(n)]
        ]
        rho = {who: self.reliability_of(who) for who, _ in rows}
        for _ in range(20):
            sums: dict[str | None, list[float]] = {who: [] for who in rho}
            for who, p in rows:
                r = rho[who]
                sums[who].append(r * p / (r * p + (1.0 - r) / W))
            rho = {
                who: (prior_a + sum(g)) / (prior_a + prior_b + len(g)) for who, g in sums.items()
            }
        changed = any(abs(rho[w] - self.reliability_of(w)) > 0.02 for w in rho)
        self._reliability.update(rho)
        return changed

    def contradictions(self, evidence_threshold: float = 0.1, strong: float = 0.7) -> list[str]:
        """Objects whose answers disagree, or whose only answer fights strong evidence.

        An answer fights strong evidence when everything else the model knows gives it less
        than ``evidence_threshold`` while another owner has at least ``strong``.
        """
        out = []
        loo = None
        for n, hist in self._history.items():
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

    def _rebuild(self, obs: pf.Observations) -> tuple[pf.ParticleState, list[pf.StepInfo]]:
        rng = np.random.default_rng([self.seed, 0, self._n_answers(), len(self._pseudo)])
        state, infos = pf.run(rng, self.spec, obs, self._order(), self.config.particles)
        for _ in range(self.config.rejuvenation):
            state = pf.gibbs_sweep(rng, self.spec, state, obs)
        return state, infos

    def _relearn(self, state: pf.ParticleState, obs: pf.Observations) -> bool:
        """``weights="auto"``: re-fit the weights to the answers; True when they changed."""
        from actowl.policies.relevance import learn_weights

        if self.spec.block_weights is None or len(set(self._answers.values())) < 2:
            return False
        start = np.concatenate([[self.spec.w_position], self.spec.block_weights])
        new, _ = learn_weights(self.spec, state, obs, np.array(list(self._answers)), start=start)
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
        w = self.config.pseudo_answer_weight if weight is None else weight
        w = self.spec.w_answer if w is None else float(w)
        for oid in object_ids:
            n = self._index_of(oid)
            self._pseudo[n] = (w * fraction, fraction)
            if ask:
                self._soft.add(n)
        self.update_model()

    def preclassify(self, p_owned: Mapping[str, float], threshold: float = 0.5) -> list[str]:
        """The shared/owned pre-classification from a language backend's P(owned).

        With ``config.sharedness == "hard"`` (the paper) a class with P(owned) < threshold is
        shared: its objects get a full ``Shared`` pseudo-answer and are never asked. With
        ``"soft"`` the pseudo-answer is a fraction of an answer (in its weight and in its
        count) that grows with P(shared) (:func:`soft_fraction`), so that the language's
        confidence becomes a prior, and the objects stay candidates, asked when their
        expected gain beats the others'.

        Parameters
        ----------
        p_owned : mapping of class name -> P(owned)
            From a language backend's ``classify``.

        Returns
        -------
        list of str
            The objects given a ``Shared`` pseudo-answer.
        """
        if self.config.sharedness == "hard":
            shared = [o.id for o in self.scene.objects if p_owned.get(o.class_, 1.0) < threshold]
            if shared:
                self.add_shared_pseudo_answers(shared)
            return shared
        marked = []
        w = self.config.pseudo_answer_weight
        w = self.spec.w_answer if w is None else float(w)
        for obj in self.scene.objects:
            fraction = soft_fraction(1.0 - p_owned.get(obj.class_, 1.0))
            if fraction > 0.0:
                n = self._index_of(obj.id)
                self._pseudo[n] = (w * fraction, fraction)
                self._soft.add(n)
                marked.append(obj.id)
        if marked:
            self.update_model()
        return marked

    def confident(self, threshold: float) -> bool:
        """True when every remaining candidate's most probable owner has probability ≥ threshold."""
        ids = self.candidates()
        if not ids:
            return True
        probs = self.owner_probabilities()
        idx = [self._index_of(o) for o in ids]
        return bool(np.all(probs[idx].max(axis=1) >= threshold))

    # -- ask / tell ---------------------------------------------------------------------
    def candidates(self) -> list[str]:
        """Objects that may be asked now.

        Not yet asked and not pre-classified as shared (soft pre-classification keeps them);
        after "I don't know", again once ``skip_cooldown`` questions later; and, unless
        answers are trusted, a contradicted object up to ``reask_limit`` more times.
        """
        reask = self.config.reask_limit
        if reask is None:
            reask = 0 if self.config.reliability == "trust" else 2
        contradicted = set()
        if reask > 0 and self._history:
            contradicted = {self._index[o] for o in self.contradictions()}
        out = []
        for n, oid in enumerate(self._ids):
            if n in self._history:
                if n in contradicted and len(self._history[n]) <= reask:
                    out.append(oid)
                continue
            if n in self._pseudo and n not in self._soft:
                continue
            if n in self._skipped:
                if (
                    self._skips[n] <= 1
                    and self._n_questions - self._skipped[n] >= self.config.skip_cooldown
                ):
                    out.append(oid)
                continue
            if n not in self._asked:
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

        ``selector`` overrides ``config.selector`` for this question: any name
        :func:`actowl.policies.selection.available_selectors` lists.
        """
        from actowl.policies.selection import SelectionContext, choose

        ids = self.candidates()
        if not ids:
            return None
        idx = np.array([self._index_of(o) for o in ids], dtype=int)
        rng = np.random.default_rng([self.seed, 1, self._n_questions, len(self._answers)])
        context = SelectionContext(
            candidates=idx,
            pred=answer_predictive(self.spec, self.state, self._obs, idx),
            weights=self.state.weights(),
            n_samples=self.config.pseudo_answers,
            model=lambda: self._lookahead(idx),
        )
        choice = choose(rng, selector or self.config.selector, context)
        by_id = dict(zip(ids, (float(u) for u in choice.utilities), strict=True))
        chosen = ids[choice.index]
        avoid = tuple(dict.fromkeys(w for _, w in self._history.get(self._index[chosen], []) if w))
        return Question(chosen, float(choice.utilities[choice.index]), by_id, choice.tied, avoid)

    def _index_of(self, object_id: str) -> int:
        n = self._index.get(object_id)
        return self.scene.index_of(object_id) if n is None else n

    def _lookahead(self, idx: np.ndarray) -> LookaheadModel:
        """What the look-ahead selectors read beyond the answer predictive (built on demand)."""
        from actowl.core.predictive import concept_posterior, word_probabilities

        s = self.state
        spec = self.spec
        return LookaheadModel(
            q_all=concept_posterior(
                spec, s, self._obs, np.arange(len(self._ids)), with_answer=True
            ),
            counts=s.n_lw,
            concepts=s.C[:, idx],
            word_probs=lambda counts: word_probabilities(spec, counts),
            local=spec.elimination <= 0.0,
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
        fresh = n not in self._answers and n not in self._pseudo
        w = self._words.index(word)
        if self.config.calibration != "none" and n not in self._history:
            row = self._model_probabilities()[n]
            top = int(np.argmax(row))
            self._prequential.append((n, w, float(row[w]), float(row[top]), top == w))
        self._answers.pop(n, None)
        self._answers[n] = w
        if replace_old or self.config.reliability == "trust":
            self._history.pop(n, None)
        self._history.setdefault(n, []).append((w, responder))
        self._asked.add(n)
        self._skipped.pop(n, None)
        self._n_questions += 1
        if fresh and self._incremental() and self.config.reliability == "trust":
            rng = np.random.default_rng([self.seed, 2, len(self._answers)])
            self._obs = self.observations()
            self._state, _ = pf.absorb_answer(rng, self.spec, self.state, self._obs, n)
            self._loo_cache = None
            self._probs_cache = None
        else:
            self.update_model()

    def observe_use(self, object_id: str, user: str, count: int = 1) -> None:
        """Record that ``user`` was seen using an object (observed use) and update the model."""
        n = self._index_of(object_id)
        if user not in self.scene.owners:
            raise SceneError([f"seen: {user!r} is not an owner of this scene"])
        self._sightings[n, self.scene.owners.index(user)] += count
        self.update_model()

    def forget(self, object_id: str) -> None:
        """Drop every answer about an object (its situation changed): it may be asked again."""
        n = self._index_of(object_id)
        self._answers.pop(n, None)
        self._history.pop(n, None)
        self._asked.discard(n)
        self._skipped.pop(n, None)
        self._skips.pop(n, None)
        self.update_model()

    def _incremental(self) -> bool:
        mode = self.config.update
        return mode == "incremental" or (mode == "auto" and len(self._ids) > REBUILD_MAX_OBJECTS)

    def skip(self, object_id: str) -> None:
        """\"I don't know\": no model change; the object waits ``skip_cooldown`` questions."""
        n = self._index_of(object_id)
        self._asked.add(n)
        self._n_questions += 1
        if n not in self._history:
            self._skipped[n] = self._n_questions
            self._skips[n] = self._skips.get(n, 0) + 1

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
        top = np.array([r[3] for r in self._prequential])
        right = np.array([r[4] for r in self._prequential], dtype=bool)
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
            (self._ids[n], self._words[w], p, top, ok) for n, w, p, top, ok in self._prequential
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
        unanswered[list(self._history)] = False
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

"""Simulated question sessions: one scene, one method, a simulated user, several trials.

This is what ``actowl simulate`` runs and what the experiment harness parallelises. Steps
follow docs/interface.md §2: −1 after exploration only, 0 after the shared/owned
pre-classification, t ≥ 1 after t questions.

Methods (docs/method.md, the paper's comparison methods):

- ``actowl``: pre-classification (Shared pseudo-answers, never asked) + the configured IG
  selector (default: the paper's estimator).
- ``ig-min``, ``random``: as ``actowl`` but choosing the lowest-IG / a uniformly random
  candidate.
- ``no-llm``: no pre-classification; every object is a candidate.
- ``llm-only``: no generative model; the language backend predicts every owner from the
  object list and the answers so far, asking about the pre-classified owned objects in a
  seeded random order.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from actowl.core.streams import Stream, generator
from actowl.engine.learner import Learner
from actowl.engine.settings import Settings, option_name
from actowl.experiments.metrics import mean_jaccard, owner_accuracy, ownership_ari, set_accuracy
from actowl.scenes.scene import Scene, SceneError

METHODS = ("actowl", "ig-min", "random", "no-llm", "llm-only")
_SELECTOR_OF = {"ig-min": "ig-min", "random": "random"}


@dataclass(frozen=True)
class UserModel:
    """How the simulated user answers.

    Attributes
    ----------
    free_text : bool
        Answer in words (through the language backend's parser) instead of structured names.
    typo_rate, wrong_answer_rate, unknown_rate : float
        Noise of the simulated user (all 0 by default).
    pronoun_rate, alias_rate, japanese_rate : float
        How often the simulated user points back with a pronoun, names someone by an alias
        of the scene, or answers in Japanese (all 0 by default; docs/language.md).
    story_rate, foreign_rate, defer_rate : float
        How often the answer is a story, in another language, or a deferral to the owner
        (all 0 by default; docs/language.md).
    confirm : bool
        Ask "So it's X's?" of an understanding below the confirmation threshold, as ``ask``
        and ``serve`` do: the simulated user says yes when X is what they meant (the owner
        is used), else no (the answer counts as not understood). Off by default.
    """

    free_text: bool = False
    typo_rate: float = 0.0
    wrong_answer_rate: float = 0.0
    unknown_rate: float = 0.0
    pronoun_rate: float = 0.0
    alias_rate: float = 0.0
    japanese_rate: float = 0.0
    story_rate: float = 0.0
    foreign_rate: float = 0.0
    defer_rate: float = 0.0
    confirm: bool = False


@dataclass(frozen=True)
class StepRecord:
    """The state of a trial after one step."""

    step: int
    ari: float
    accuracy: float
    asked: int
    object_id: str | None = None
    answer: str | None = None
    ig: float | None = None
    utility: float | None = None
    tied: int | None = None
    select_seconds: float = 0.0
    update_seconds: float = 0.0
    beliefs: tuple[tuple[str, str, float, bool], ...] | None = None
    candidates: tuple[str, ...] | None = None  # the learner's candidates (with beliefs)
    set_accuracy: float = float("nan")  # exact owner-set match (docs/groups.md)
    jaccard: float = float("nan")  # mean Jaccard of owner sets (docs/groups.md)
    kind: str | None = None  # the question's kind (docs/kinds.md)
    cost: float = 0.0  # its person-seconds
    singletons: bool | None = None  # every candidate's conformal set one owner (at ``level``)
    covered: tuple[int, int] | None = None  # (true owner in the set, objects) of unanswered ones


@dataclass(frozen=True)
class TrialResult:
    """One trial: its seed and every step."""

    method: str
    seed: int
    steps: list[StepRecord] = field(default_factory=list)


def trial_seeds(seed: int, trials: int) -> list[int]:
    """Per-trial seeds from one master seed (``SeedSequence(seed).spawn(trials)``)."""
    return [
        int(s.generate_state(1, dtype=np.uint32)[0])
        for s in np.random.SeedSequence(seed).spawn(trials)
    ]


def _language(backend: Any | None) -> Any:
    if backend is not None:
        return backend
    from actowl.language.registry import get_backend

    return get_backend("rules")


def class_priors(scene: Scene, backend: Any | None = None) -> dict[str, float]:
    """P(owned) per class of the scene from the language backend (Prompt 1)."""
    return dict(_language(backend).classify(scene.classes, scene.environment))


Answerer = Callable[[str, tuple[str, ...]], tuple[str | None, str | None]]


def _make_answerer(scene: Scene, seed: int, user: UserModel, backend: Any | None) -> Answerer:
    """A function (object id, people to avoid) -> (answer word or None for "I don't know",
    responder or None)."""
    truth = scene.ground_truth()
    noisy = user.free_text or user.typo_rate or user.wrong_answer_rate or user.unknown_rate
    noisy = noisy or user.pronoun_rate or user.alias_rate or user.japanese_rate
    noisy = noisy or user.story_rate or user.foreign_rate or user.defer_rate
    if not noisy:

        def oracle(object_id: str, avoid: tuple[str, ...] = ()) -> tuple[str | None, str | None]:
            if object_id not in truth:
                raise SceneError(
                    [f"objects[{object_id}].owner: the simulated user needs a ground truth"]
                )
            return truth[object_id], None

        return oracle
    from actowl.experiments.user import SimulatedUser

    lang = _language(backend)
    sim = SimulatedUser(
        scene,
        generator(seed, Stream.USER),
        typo_rate=user.typo_rate,
        wrong_answer_rate=user.wrong_answer_rate,
        unknown_rate=user.unknown_rate,
        pronoun_rate=user.pronoun_rate,
        alias_rate=user.alias_rate,
        japanese_rate=user.japanese_rate,
        story_rate=user.story_rate,
        foreign_rate=user.foreign_rate,
        defer_rate=user.defer_rate,
    )
    suggested: dict[str, str] = {}  # object -> whom someone deferred to

    groups: dict[str, Any] = {"groups": tuple(scene.group_labels)} if scene.group_labels else {}
    if scene.aliases:
        groups["aliases"] = scene.aliases

    def speak(object_id: str, avoid: tuple[str, ...] = ()) -> tuple[str | None, str | None]:
        if object_id in suggested:  # the next question about it goes to that person
            whom = suggested.pop(object_id)
            avoid = tuple(o for o in scene.owners if o != whom)
        said = sim.answer(object_id, avoid)
        result = lang.understand(
            "", said.text, said.responder, scene.owners, scene.relations, **groups
        )
        suggest = getattr(result, "suggest", None)
        if result.owner == "unknown" and suggest is not None and suggest != said.responder:
            suggested[object_id] = suggest
        if user.confirm and getattr(result, "confirm", False) and result.owner != said.said:
            return None, said.responder  # "So it's X's?" "No."
        return (None if result.owner == "unknown" else result.owner), said.responder

    return speak


def method_settings(method: str, settings: Settings | None) -> Settings:
    """The settings a method runs with; a setting the method cannot use is refused.

    ``ig-min`` and ``random`` are selectors themselves, so they refuse another ``selector``;
    ``llm-only`` builds no learner, so it refuses every changed setting.

    Raises
    ------
    ValueError
        For an unknown method, or a setting that cannot act with it (one line naming both).
    """
    if method not in METHODS:
        raise ValueError(f"--method: {method!r} is not one of {', '.join(METHODS)}")
    settings = settings or Settings()
    if method in _SELECTOR_OF:
        if settings.selector != Settings().selector:
            raise ValueError(
                f"--method {method} is its own selector: --selector {settings.selector} "
                "cannot act with it"
            )
        settings = replace(settings, selector=_SELECTOR_OF[method])
    elif method == "llm-only" and settings.changed():
        first = next(iter(settings.changed()))
        raise ValueError(
            f"--method llm-only builds no learner: {option_name(first)} cannot act with it"
        )
    return settings


def run_trial(
    scene: Scene,
    method: str,
    seed: int,
    config: Settings | None = None,
    *,
    max_questions: int | None = None,
    priors: Mapping[str, float] | None = None,
    user: UserModel | None = None,
    backend: Any | None = None,
    confidence: float | None = None,
    record_beliefs: bool = False,
    reask_budget: float | None = None,
    level: float | None = None,
) -> TrialResult:
    """Run one simulated session and record every step.

    Parameters
    ----------
    scene : Scene
        Must give a ground-truth ``owner`` for the objects the user is asked about.
    method : one of METHODS
    seed : int
        The trial's seed (see :func:`trial_seeds`).
    priors : mapping of class -> P(owned), optional
        The pre-classification; default from the language backend.
    confidence : float, optional
        Stop as soon as every remaining candidate's most probable owner has at least this
        probability (:meth:`Learner.confident`); None asks until no candidate is left.
    record_beliefs : bool
        Keep, per step, (object, most probable owner, its probability, right?) for every
        object with a ground truth — for calibration.
    reask_budget : float, optional
        Cap the questions at (1 + reask_budget) × the candidates after step 0 (re-asks of
        contradicted objects, and of "I don't know", come out of that budget).
    level : float, optional
        Record, per step, whether every candidate's conformal owner set at this level is one
        owner (the ``stop_level`` stop) and the sets' coverage of the unanswered objects.

    With question kinds other than ``whose`` in the settings, each step is one question of
    any kind (:meth:`Learner.ask_question`), answered from the same answerer: a yes/no,
    same/different or subset reply is what the responder's whose-answer about each object
    implies.
    """
    config = method_settings(method, config)
    user = user or UserModel()
    if method == "llm-only":
        return _run_llm_only(scene, seed, max_questions, priors, user, backend)
    truth = scene.ground_truth()
    ids = scene.object_ids
    answer_of = _make_answerer(scene, seed, user, backend)
    learner = Learner(scene, config, seed)
    result = TrialResult(method, seed)

    def record(step: int, **extra: Any) -> None:
        own = learner.ownership()
        predicted = {o: b.owner for o, b in own.items()}
        beliefs = candidates = None
        if record_beliefs:
            candidates = tuple(learner.candidates())
            beliefs = tuple(
                (o, own[o].owner, round(own[o].confidence, 6), own[o].owner == truth[o])
                for o in ids
                if o in truth
            )
        result.steps.append(
            StepRecord(
                step=step,
                ari=ownership_ari(truth, ids, learner.map_concepts()),
                accuracy=owner_accuracy(truth, predicted),
                asked=max(step, 0),
                beliefs=beliefs,
                candidates=candidates,
                set_accuracy=set_accuracy(truth, predicted, scene),
                jaccard=mean_jaccard(truth, predicted, scene),
                **_conformal_record(learner, truth, level),
                **extra,
            )
        )

    record(-1)
    if method != "no-llm":
        learner.preclassify(priors if priors is not None else class_priors(scene, backend))
        if scene.profiles:
            from actowl.language.profiles import apply_profiles

            apply_profiles(learner, _language(backend))
    record(0)
    step = 0
    cap = max_questions
    if reask_budget is not None:
        budget = int(np.ceil((1.0 + reask_budget) * len(learner.candidates())))
        cap = budget if cap is None else min(cap, budget)
    from actowl.policies.kinds import cost_of

    kinds = config.kinds != "whose"
    while cap is None or step < cap:
        if learner.stop_reason(confidence) is not None:
            break
        if kinds:
            t0 = time.perf_counter()
            kq = learner.ask_question()
            t_select = time.perf_counter() - t0
            if kq is None:
                break
            step += 1
            reply = _reply(kq, answer_of)
            t0 = time.perf_counter()
            learner.tell_reply(kq, reply)
            t_update = time.perf_counter() - t0
            record(
                step, object_id=",".join(kq.objects), answer=str(reply), utility=kq.utility,
                tied=kq.tied, select_seconds=t_select, update_seconds=t_update, kind=kq.kind,
                cost=kq.cost,
            )  # fmt: skip
            continue
        t0 = time.perf_counter()
        question = learner.ask()
        t_select = time.perf_counter() - t0
        if question is None:
            break
        ig = learner.information_gain([question.object_id])[question.object_id]
        step += 1
        word, responder = answer_of(question.object_id, question.avoid)
        t0 = time.perf_counter()
        if word is None:
            learner.skip(question.object_id)
        else:
            learner.tell(question.object_id, word, responder)
        t_update = time.perf_counter() - t0
        record(
            step,
            object_id=question.object_id,
            answer=word,
            ig=ig,
            utility=question.utility,
            tied=question.tied,
            select_seconds=t_select,
            update_seconds=t_update,
            kind="whose",
            cost=cost_of("whose", 1, config.costs),
        )
    return result


def _reply(question: Any, answer_of: Answerer) -> str | list[str] | None:
    """The reply to a question of any kind, from each object's whose-answer."""
    said = [answer_of(o, ())[0] for o in question.objects]
    if question.kind == "whose":
        return said[0]
    if question.kind == "which-mine":
        return [o for o, w in zip(question.objects, said, strict=True) if w == question.word]
    if said[0] is None:
        return None
    yes = said[0] == question.word
    if question.kind == "confirm-owner":
        return "yes" if yes else "no"
    return "same" if yes else "different"


def _conformal_record(learner: Learner, truth: Mapping[str, str], level: float | None) -> dict:
    """The ``singletons`` and ``covered`` fields of a step at ``level`` (none: empty)."""
    if level is None:
        return {}
    singletons = learner.singletons(level)
    if not np.isfinite(learner.conformal_threshold(level)):  # no guarantee yet: no coverage
        return {"singletons": singletons}
    answered = set(learner.answers)
    rest = [o for o in learner.scene.object_ids if o in truth and o not in answered]
    sets = learner.conformal_sets(level, rest)
    hits = sum(truth[o] in sets[o] for o in rest)
    return {"singletons": singletons, "covered": (hits, len(rest))}


def _run_llm_only(
    scene: Scene,
    seed: int,
    max_questions: int | None,
    priors: Mapping[str, float] | None,
    user: UserModel,
    backend: Any | None,
) -> TrialResult:
    lang = _language(backend)
    truth = scene.ground_truth()
    ids = scene.object_ids
    words = scene.answer_words
    answer_of = _make_answerer(scene, seed, user, backend)
    result = TrialResult("llm-only", seed)
    answers: dict[str, str] = {}

    def record(step: int, answered: int, **extra: Any) -> None:
        predicted = lang.predict_all(scene, answers)
        labels = [words.index(predicted[o]) if predicted.get(o) in words else -1 for o in ids]
        result.steps.append(
            StepRecord(
                step=step,
                ari=ownership_ari(truth, ids, labels),
                accuracy=owner_accuracy(truth, predicted),
                asked=answered,
                **extra,
            )
        )

    record(-1, 0)
    p_owned = priors if priors is not None else class_priors(scene, lang)
    owned = [o.id for o in scene.objects if p_owned.get(o.class_, 1.0) >= 0.5]
    record(0, 0)
    order = generator(seed, Stream.LLM_ONLY_ORDER).permutation(len(owned))
    for step, j in enumerate(order, start=1):
        if max_questions is not None and step > max_questions:
            break
        oid = owned[int(j)]
        word, _ = answer_of(oid, ())
        if word is not None:
            answers[oid] = word
        record(step, step, object_id=oid, answer=word)
    return result


def summarise(results: list[TrialResult]) -> list[dict[str, Any]]:
    """Per-step mean/std of ARI and mean accuracy over trials (docs/interface.md §2 ``steps``).

    Trials that stop early (no candidate left) carry their last value forward, so every
    step averages over every trial.
    """
    longest = max(len(r.steps) for r in results)
    rows = []
    for j in range(longest):
        recs = [r.steps[min(j, len(r.steps) - 1)] for r in results]
        ari = np.array([s.ari for s in recs])
        rows.append(
            {
                "step": j - 1,
                "ari_mean": round(float(np.mean(ari)), 6),
                "ari_std": round(float(np.std(ari)), 6),
                "accuracy_mean": round(float(np.mean([s.accuracy for s in recs])), 6),
                "asked": round(float(np.mean([s.asked for s in recs]))),
            }
        )
    return rows


def simulate(
    scene: Scene,
    method: str,
    trials: int,
    seed: int,
    config: Settings | None = None,
    *,
    max_questions: int | None = None,
    user: UserModel | None = None,
    backend: Any | None = None,
    progress: Callable[[int], None] | None = None,
    confidence: float | None = None,
    reask_budget: float | None = None,
) -> tuple[dict[str, Any], list[TrialResult]]:
    """Run ``trials`` seeded trials and summarise them as the ``simulate`` JSON object.

    With ``confidence`` each trial stops when the learner is that sure of every remaining
    candidate; a stopped trial carries its last values forward, so ``asked`` is then the mean
    number of questions actually asked by that step.
    """
    if trials < 1:
        raise ValueError("trials must be at least 1")
    priors = None if method == "no-llm" else class_priors(scene, backend)
    results = []
    for s in trial_seeds(seed, trials):
        results.append(
            run_trial(
                scene,
                method,
                s,
                config,
                max_questions=max_questions,
                priors=priors,
                user=user,
                backend=backend,
                confidence=confidence,
                reask_budget=reask_budget,
            )
        )
        if progress is not None:
            progress(1)
    summary = {
        "scene": scene.name,
        "method": method,
        "trials": trials,
        "seed": seed,
        "steps": summarise(results),
    }
    if confidence is not None:
        last = [r.steps[-1] for r in results]
        summary["confidence"] = confidence
        summary["stop"] = {
            "questions_mean": round(float(np.mean([s.asked for s in last])), 6),
            "accuracy_mean": round(float(np.mean([s.accuracy for s in last])), 6),
        }
    return summary, results

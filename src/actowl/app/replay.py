"""The learner a log gives: a rebuild from scene + log + seed + configuration, and the replay.

The learner's state is never stored as the truth: it is a pure function of scene + log + seed
+ configuration (:func:`rebuild_learner`: a :class:`~actowl.engine.learner.Learner` with the
same seed, the pre-classification with the stored priors, then an answer or a skip for every
answer in effect, :mod:`actowl.app.staleness`, in log order). The store turns answers into the
engine's events (:func:`learner_log`: the answers of one batch as one
:class:`~actowl.engine.update.Batch`, one model update, as they were committed) and hands them
to the engine's one entry point, :func:`~actowl.engine.update.fold` (through
:meth:`Learner.folded <actowl.engine.learner.Learner.folded>`), which also decides when a log
can be folded with a single model update (:func:`~actowl.engine.update.path_free`).
:func:`rebuild_learner` with ``approximate`` updates the model once whatever the settings: the
stand-in an open store serves while the replay itself runs in the background
(:mod:`actowl.app.live`). :func:`continues` says whether answers go on a batch that a replay
so far has ended, where a replay cannot be split. :func:`ownership_json` is the learner's
read-out as the commands and the HTTP API print it.
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import datetime
from typing import Any

from actowl.app.config import StoreConfig
from actowl.app.edits import apply_edits
from actowl.app.events import OBJECT_ADDED, PROFILE_SET, Event
from actowl.app.staleness import IN_EFFECT, AnswerState, answer_states
from actowl.engine import update as up
from actowl.engine.learner import Learner
from actowl.scenes.scene import Scene


def rebuild_learner(
    scene: Scene,
    config: StoreConfig,
    seed: int,
    events: list[Event],
    *,
    now: datetime | None = None,
    states: Sequence[AnswerState] | None = None,
    approximate: bool = False,
) -> Learner:
    """A :class:`~actowl.engine.learner.Learner` in the state the log describes.

    Same seed and configuration, the pre-classification with the stored priors (and those
    recorded with added objects), then an answer or a skip for every answer still in effect
    (:func:`answer_states`), in log order; an owner change is told with ``replace_old``.
    Stale answers are simply not replayed, which is what ``Learner.forget`` would leave.
    ``events`` must be ones :func:`~actowl.app.validation.valid_log` accepts.
    ``states`` are :func:`answer_states` of ``events`` at ``now`` when the caller has them.

    ``approximate``: the model is updated once at the end whatever the settings, as if they
    were path-independent (the whole log as one :class:`~actowl.engine.update.Batch`). For
    settings that are (:func:`replay_is_path_free`) this is the replay itself; for the others
    (learned weights, a calibration, learned reliabilities: ``recommended``) it is a stand-in
    with the same answers, scene and questions to ask, made in the time of about one update,
    whose probabilities differ a little from the replay's.
    """
    current = apply_edits(scene, events)
    learner = Learner(current, config.settings, seed)
    if states is None:
        states = answer_states(scene, events, config, now)
    log: list[up.Event] = []
    if config.preclassify:
        priors = dict(config.priors)
        for e in events:
            if e.kind == OBJECT_ADDED and "p_owned" in e.data:
                priors.setdefault(str(e.data["object"].get("class")), float(e.data["p_owned"]))
        marks = up.preclassified(learner.model, priors)
        if marks is not None:
            log.append(marks)
    in_effect = [s for s in states if s.status == IN_EFFECT]
    told = profile_log(learner, events)
    for seq, prior in told:
        # the answers logged before this profile statement, then its prior
        before = [s for s in in_effect if s.seq < seq]
        in_effect = in_effect[len(before) :]
        log.extend(learner_log(before))
        log.append(prior)
    log.extend(learner_log(in_effect))
    if approximate:
        log = [up.Batch(tuple(e for item in log for e in up.events_of(item)))]
    return learner.folded(log)


def profile_log(learner: Learner, events: Sequence[Event]) -> list[tuple[int, up.ProfilePrior]]:
    """The profile priors of a log as (seq, engine event), in log order (docs/profiles.md):
    the rules prior of the scene's own profiles first (seq -1), then the prior each
    ``profile_set`` event recorded (of every profile then known), each replacing the one
    before; [] when the settings' ``profile_weight`` is 0 or nothing gives a prior."""
    from actowl.language.profiles import object_prior, rules_prior

    if learner.config.profile_weight <= 0.0:
        return []
    scene = learner.scene
    out: list[tuple[int, up.ProfilePrior]] = []
    if scene.profiles:
        start = rules_prior(scene)
        if start:
            out.append((-1, up.ProfilePrior(object_prior(scene, start))))
    for e in events:
        if e.kind == PROFILE_SET:
            out.append((e.seq, up.ProfilePrior(object_prior(scene, e.data["prior"]))))
    return out


def learner_log(states: Sequence[AnswerState]) -> list[up.Event]:
    """The engine's events of answers in effect, in order: a skip or an answer each, the
    answers of one batch (consecutive states with the same :attr:`AnswerState.batch`) as
    one :class:`~actowl.engine.update.Batch`."""
    out: list[up.Event] = []
    j = 0
    while j < len(states):
        k = j + 1
        batch = states[j].batch
        if batch is not None:
            while k < len(states) and states[k].batch == batch:
                k += 1
        events = tuple(_event(s) for s in states[j:k])
        out.append(events[0] if len(events) == 1 else up.Batch(events))
        j = k
    return out


def _event(s: AnswerState) -> up.Told | up.Denied | up.Skipped:
    if s.word is None:
        return up.Skipped(s.object_id)
    if s.denied:
        return up.Denied(s.object_id, s.word, s.responder)
    return up.Told(s.object_id, s.word, s.responder, s.replace_old)


def replay(learner: Learner, states: Sequence[AnswerState]) -> Learner:
    """A new learner after ``states`` (told or skipped in order, a batch with one model
    update: :func:`learner_log`); ``learner`` is left as it was."""
    return learner.folded(learner_log(states))


def continues(before: Sequence[AnswerState], after: Sequence[AnswerState]) -> bool:
    """Whether the first answer in effect of ``after`` is of the batch of the last answer in
    effect of ``before`` (both in log order, ``after`` next).

    :func:`replay` tells a batch with one model update, so a replay of ``before`` then one of
    ``after`` is a replay of both only when no batch goes on across them. The answers of one
    transaction are never split so; answers queued while a rebuild runs
    (:meth:`~actowl.app.store.Store.append_many`) are one batch over several transactions, and
    a reader of the log may see part of it.
    """
    last = next((s for s in reversed(before) if s.status == IN_EFFECT), None)
    first = next((s for s in after if s.status == IN_EFFECT), None)
    return (
        last is not None
        and first is not None
        and last.batch is not None
        and first.batch == last.batch
    )


def replay_is_path_free(learner: Learner) -> bool:
    """Whether the learner after a replay depends only on the answers in the end (the
    engine's rule, :func:`~actowl.engine.update.path_free`)."""
    return up.path_free(learner.model)


def ownership_json(learner: Learner) -> dict[str, Any]:
    """Posterior ownership as docs/interface.md §3's ``objects`` list (rounded to 6 places),
    each object with its conformal owner set, and the sets' level (:func:`conformal_json`)."""
    conformal = conformal_json(learner)
    sets = conformal.pop("sets")
    return {
        "objects": [
            {
                "id": oid,
                "owner": b.owner,
                "confidence": round(b.confidence, 6),
                "probabilities": {w: round(p, 6) for w, p in b.probabilities.items()},
                "conformal_set": sets[oid],
            }
            for oid, b in learner.ownership().items()
        ],
        "conformal": conformal,
    }


def conformal_json(learner: Learner) -> dict[str, Any]:
    """The conformal owner sets (docs/kinds.md) as the commands and the API print them.

    ``level``: the settings' ``stop_level``, else :data:`actowl.policies.conformal.LEVEL`;
    ``threshold``: q̂ (None while too few answers were scored: then every set holds every
    label); ``scores``: the answers scored so far; ``sets``: object id → its set, labels in
    probability order.
    """
    from actowl.policies.conformal import LEVEL

    level = learner.config.stop_level or LEVEL
    q_hat = learner.conformal_threshold(level)
    return {
        "level": level,
        "threshold": round(q_hat, 6) if q_hat != float("inf") else None,
        "scores": len(learner.record.predictions),
        "sets": learner.conformal_sets(level),
    }


def conformal_of(object_id: str | None, conformal: dict[str, Any]) -> dict[str, Any]:
    """The fields ``resolve`` adds for the object it chose: ``conformal_level`` and
    ``conformal_set`` (that object's set, None when no object is chosen)."""
    sets = conformal["sets"]
    return {
        "conformal_level": conformal["level"],
        "conformal_set": list(sets[object_id]) if object_id in sets else None,
    }

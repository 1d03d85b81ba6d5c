"""The learner a log gives: a rebuild from scene + log + seed + configuration, and the replay.

The learner's state is never stored as the truth: it is a pure function of scene + log + seed
+ configuration (:func:`rebuild_learner`: a :class:`~actowl.engine.learner.Learner` with the
same seed, the pre-classification with the stored priors, then ``tell``/``skip`` for every
answer in effect, :mod:`actowl.app.staleness`, in log order). :func:`replay` tells answers in
order, the answers committed as one batch with one model update; where the settings make the
result path-independent (:func:`replay_is_path_free`) a rebuild updates the model once, not
once per answer. Both work by holding the learner's UPDATE-MODEL back until the end of a block
(:class:`_one_update`). :func:`rebuild_learner` with ``approximate`` updates the model once
whatever the settings: the stand-in an open store serves while the replay itself runs in the
background (:mod:`actowl.app.live`). :func:`continues` says whether answers go on a batch
that a replay so far has ended, where a replay cannot be split. :func:`ownership_json` is
the learner's read-out as the commands and the HTTP API print it.
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import datetime
from typing import Any

from actowl.app.config import StoreConfig
from actowl.app.edits import apply_edits
from actowl.app.events import OBJECT_ADDED, Event
from actowl.app.staleness import IN_EFFECT, AnswerState, answer_states
from actowl.engine.learner import REBUILD_MAX_OBJECTS, Learner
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
) -> Any:
    """A :class:`~actowl.engine.learner.Learner` in the state the log describes.

    Same seed and configuration, the pre-classification with the stored priors (and those
    recorded with added objects), then ``tell``/``skip`` for every answer still in effect
    (:func:`answer_states`), in log order; an owner change is told with ``replace_old``.
    Stale answers are simply not replayed, which is what ``Learner.forget`` would leave.
    ``events`` must be ones :func:`~actowl.app.validation.valid_log` accepts. When the settings make the result
    path-independent (:func:`replay_is_path_free`) the model is updated once at the end
    rather than after every answer: the same learner, for a fraction of the work.
    ``states`` are :func:`answer_states` of ``events`` at ``now`` when the caller has them.

    ``approximate``: the model is updated once at the end whatever the settings, as if they
    were path-independent. For settings that are (:func:`replay_is_path_free`) this is the
    replay itself; for the others (learned weights, a calibration, learned reliabilities:
    ``recommended``) it is a stand-in with the same answers, scene and questions to ask, made
    in the time of about one update, whose probabilities differ a little from the replay's.
    """
    current = apply_edits(scene, events)
    learner = Learner(current, config.settings, seed)
    if states is None:
        states = answer_states(scene, events, config, now)
    states = [s for s in states if s.status == IN_EFFECT]
    path_free = approximate or replay_is_path_free(learner)
    with _one_update(learner) if path_free else _nothing():
        if config.preclassify:
            priors = dict(config.priors)
            for e in events:
                if e.kind == OBJECT_ADDED and "p_owned" in e.data:
                    priors.setdefault(str(e.data["object"].get("class")), float(e.data["p_owned"]))
            learner.preclassify(priors)
        replay(learner, states, once=path_free)
    return learner


def replay(learner: Any, states: Sequence[AnswerState], *, once: bool = False) -> None:
    """Tell (or skip) ``states`` in order; the answers of one batch (consecutive states with
    the same :attr:`AnswerState.batch`) with one model update, as they were committed.
    ``once``: the caller updates the model once at the end anyway (:class:`_one_update`)."""
    j = 0
    while j < len(states):
        k = j + 1
        batch = states[j].batch
        if batch is not None:
            while k < len(states) and states[k].batch == batch:
                k += 1
        with _one_update(learner) if k - j > 1 and not once else _nothing():
            for s in states[j:k]:
                _replay_one(learner, s)
        j = k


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


class _nothing:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


def _replay_one(learner: Any, s: AnswerState) -> None:
    if s.word is None:
        learner.skip(s.object_id)
    else:
        learner.tell(s.object_id, s.word, s.responder, replace_old=s.replace_old)


def replay_is_path_free(learner: Learner) -> bool:
    """Whether the learner after a replay depends only on the answers in the end.

    Then the model can be updated once after every answer is set, instead of after each:
    answers are trusted or of a fixed reliability (no EM per answer), the weights are not
    learned, the read-out is not calibrated (no record of earlier predictions) and each
    update rebuilds the particles (no incremental update that starts from the last state).
    """
    cfg = learner.config
    rebuilds = cfg.update == "rebuild" or (
        cfg.update == "auto" and len(learner.scene.objects) <= REBUILD_MAX_OBJECTS
    )
    return (
        cfg.reliability in ("trust", "fixed")
        and cfg.weights != "auto"
        and cfg.calibration == "none"
        and rebuilds
    )


class _one_update:
    """Within the block the learner's UPDATE-MODEL only notes that it is due; it runs once
    at the end (for :func:`replay_is_path_free` learners, the same result as each time)."""

    def __init__(self, learner: Any):
        self.learner = learner
        self.due = False

    def __enter__(self) -> None:
        def later() -> list[Any]:
            self.due = True
            return []

        self.learner.update_model = later

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        del self.learner.update_model
        if exc_type is None and self.due:
            self.learner.update_model()


def ownership_json(learner: Any) -> dict[str, Any]:
    """Posterior ownership as docs/interface.md §3's ``objects`` list (rounded to 6 places)."""
    return {
        "objects": [
            {
                "id": oid,
                "owner": b.owner,
                "confidence": round(b.confidence, 6),
                "probabilities": {w: round(p, 6) for w, p in b.probabilities.items()},
            }
            for oid, b in learner.ownership().items()
        ]
    }

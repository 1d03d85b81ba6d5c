"""The live state of an open store: the learner kept up to date one event at a time.

An open store keeps the *live* learner (:class:`LiveState`) and applies each new event as one
update: an answer about an object whose earlier answers it leaves alone is one ``tell`` on a
copy, which is what the replay would do next; an event that rewrites the past (an undo, an
edit of the scene, an owner change that supersedes earlier answers, answers that aged) is one
rebuild from the log (:func:`~actowl.app.replay.rebuild_learner`). On opening, the state is
made from the stored snapshot and the events after it (:mod:`actowl.app.snapshots`), else
rebuilt from the log. A state is never changed once made, so a reader always sees one whole
applied state.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, replace
from datetime import datetime
from typing import Any, Protocol

from actowl.app.events import ANSWER, OWNER_CHANGED, RELATION_SET, SKIP, UNDO, Event
from actowl.app.replay import rebuild_learner, replay
from actowl.app.snapshots import (
    Keyed,
    digest,
    snapshot_key,
    snapshot_learner,
    states_signature,
)
from actowl.app.staleness import IN_EFFECT, AnswerState, AnswerTracker
from actowl.app.validation import LogCheck, valid_log
from actowl.engine.snapshot import SnapshotError
from actowl.scenes.scene import Scene, SceneError


class Log(Keyed, Protocol):
    """What a live state reads from its store: the scene, configuration and seed
    (:class:`~actowl.app.snapshots.Keyed`), the log and the stored snapshot."""

    def events(self, after: int = 0) -> list[Event]: ...

    def read_snapshot(self) -> tuple[int, str, str, str, bytes] | None: ...


@dataclass(frozen=True)
class LiveState:
    """The log as applied, the answers in effect and the learner they give.

    Never changed once made: :meth:`advance` returns a new state (on a copy of the learner),
    so a reader always sees one whole applied state.

    Attributes
    ----------
    seq : int
        The last event of the log applied (refused ones count: they were read).
    events : list of Event
        Every event read (the log).
    kept : list of Event
        Those :class:`LogCheck` accepted (the replay's input).
    problems : list of str
        Why each other event was left out.
    states : list of AnswerState
    learner : Learner
    check : LogCheck
        The validation state after ``kept``.
    now : datetime or None
        The clock the states were computed at (only with an age limit).
    rebuilds : int
        How many times the learner was rebuilt from the log since the store was opened.
    source : str
        ``snapshot`` or ``rebuilt``: how the store's first state was made.
    tracker : AnswerTracker
        The answers' states after ``kept``, carried to the next event (:meth:`advance`).
    """

    seq: int
    events: tuple[Event, ...]
    kept: tuple[Event, ...]
    problems: tuple[str, ...]
    states: tuple[AnswerState, ...]
    learner: Any
    check: LogCheck
    now: datetime | None = None
    rebuilds: int = 0
    source: str = "rebuilt"
    tracker: AnswerTracker | None = None

    @property
    def scene(self) -> Scene:
        return self.check.scene

    def signature(self) -> str:
        """The answers' statuses as text, the part of a snapshot checked against the log."""
        return states_signature(self.states)

    @classmethod
    def build(cls, store: Log, events: list[Event], now: datetime | None) -> LiveState:
        """Rebuilt from the log (:func:`rebuild_learner`)."""
        kept, problems = valid_log(store.base_scene, events)
        check = LogCheck(store.base_scene)
        for e in kept:
            check.apply(e)
        tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
        states = tracker.states(now)
        learner = rebuild_learner(
            store.base_scene, store.config, store.seed, kept, now=now, states=states
        )
        seq = events[-1].seq if events else 0
        return cls(seq, tuple(events), tuple(kept), tuple(problems), tuple(states), learner,
                   check, now, 1, tracker=tracker)  # fmt: skip

    @classmethod
    def load(cls, store: Log, now: datetime | None) -> LiveState:
        """From the stored snapshot and the events after it, else rebuilt from the log.

        The snapshot is used only when its key is this code's, configuration's, seed's and
        scene's (:func:`snapshot_key`), its digest matches, its log position exists, the
        answers in effect up to there are what the log says now and it validates
        (:func:`snapshot_learner`).
        """
        events = store.events()
        snap = store.read_snapshot()
        if snap is not None:
            seq, key, signature, stored_digest, data = snap
            if (
                key == snapshot_key(store)
                and digest(data) == stored_digest
                and seq <= (events[-1].seq if events else 0)
            ):
                prefix = [e for e in events if e.seq <= seq]
                kept, problems = valid_log(store.base_scene, prefix)
                tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
                st = tracker.states(now)
                learner = None
                if states_signature(st) == signature:
                    try:
                        learner = snapshot_learner(store, data)
                    except SnapshotError:  # a pickle, or data that does not validate
                        pass
                if learner is not None:
                    check = LogCheck(store.base_scene)
                    for e in kept:
                        check.apply(e)
                    live = cls(seq, tuple(prefix), tuple(kept), tuple(problems), tuple(st),
                               learner, check, now, 0, "snapshot", tracker)  # fmt: skip
                    return live.advance([e for e in events if e.seq > seq], store, now)
        return cls.build(store, events, now)

    def advance(
        self, new: list[Event], store: Log, now: datetime | None, *, strict: bool = False
    ) -> LiveState:
        """The state after ``new`` events (the log's next ones), as one update.

        Answers, skips and owner changes that leave every earlier answer's status alone are
        told to a copy of the learner, which is what the replay does next; anything else
        (an edit, an undo, earlier answers going stale) rebuilds from the log once. With
        ``strict`` an event the rules refuse raises (a new write); otherwise it is left out
        and named in ``problems`` (an old log).
        """
        if not new:
            return self.at(store, now)
        check = self.check.copy()
        kept, problems = list(self.kept), list(self.problems)
        for e in new:
            why = check.problem(e)
            if why is not None:
                if strict:
                    raise SceneError([why])
                problems.append(f"event {e.seq} ({e.kind}) is left out: {why}")
                continue
            check.apply(e)
            kept.append(e)
        added = kept[len(self.kept) :]
        if any(e.kind == UNDO for e in added):  # it rewrites the past: walk the log again
            tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
        else:
            tracker = self._tracker(store).copy()
            for e in added:
                tracker.add(e)
        states = tuple(tracker.states(now))
        old = self.states
        # a relation told ("my dad is Taro") changes how answers are read, not the learner
        simple = all(e.kind in (ANSWER, SKIP, OWNER_CHANGED, RELATION_SET) for e in added)
        fresh = states[len(old) :]
        learner, rebuilds = self.learner, self.rebuilds
        # the earlier answers' states are mostly the very same objects: a quick comparison
        if simple and states[: len(old)] == old and all(s.status == IN_EFFECT for s in fresh):
            if fresh:
                learner = copy.copy(self.learner)  # tell rebinds, never mutates
                replay(learner, fresh)
        else:
            learner = rebuild_learner(
                store.base_scene, store.config, store.seed, kept, now=now, states=states
            )
            rebuilds += 1
        events = (*self.events, *new)
        return LiveState(new[-1].seq, events, tuple(kept), tuple(problems), states,
                         learner, check, now, rebuilds, self.source, tracker)  # fmt: skip

    def _tracker(self, store: Log) -> AnswerTracker:
        if self.tracker is not None:
            return self.tracker
        return AnswerTracker.walk(store.base_scene, self.kept, store.config)

    def at(self, store: Log, now: datetime | None) -> LiveState:
        """The same log at another clock: rebuilt only if an answer aged in between."""
        if store.config.max_age_days is None or now == self.now:
            return self
        states = self._tracker(store).states(now)
        if tuple(states) == self.states:
            return replace(self, now=now)
        learner = rebuild_learner(
            store.base_scene, store.config, store.seed, list(self.kept), now=now, states=states
        )
        return replace(self, states=tuple(states), learner=learner, now=now,
                       rebuilds=self.rebuilds + 1)  # fmt: skip

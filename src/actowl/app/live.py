"""The live state of an open store: the learner kept up to date one event at a time.

An open store keeps the *live* learner (:class:`LiveState`) and applies each new event as one
update: an answer about an object whose earlier answers it leaves alone is folded into a new
learner (:func:`~actowl.app.replay.replay`: the engine's ``fold``, which never changes the
learner it starts from), which is what the replay would do next; an event that rewrites the past (an undo, an
edit of the scene, an owner change that supersedes earlier answers, answers that aged) is one
rebuild from the log (:func:`~actowl.app.replay.rebuild_learner`). On opening, the state is
made from the stored snapshot and the events after it (:mod:`actowl.app.snapshots`), else
rebuilt from the log. A state is never changed once made, so a reader always sees one whole
applied state.

Where the rebuild replays every answer (settings that are not path-independent,
:func:`~actowl.app.replay.replay_is_path_free`: ``recommended``) it takes seconds, so it may be
*deferred* (``defer=True``): the state is then **provisional** (:attr:`LiveState.pending`, the
seq of the last event that needs the rebuild) and its learner a stand-in, the same answers in
effect with one model update (``rebuild_learner(..., approximate=True)``), told the later
answers as usual. The rebuild of the log up to ``pending`` is made elsewhere (the store's
background worker, :mod:`actowl.app.rebuild`, or another process's snapshot), and
:meth:`LiveState.settled` then applies the events after it, as one :func:`replay` of their
answers, which gives the replay of the whole log.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from datetime import datetime
from typing import Protocol

from actowl.app.events import (
    ANSWER,
    OBJECT_SEEN,
    OWNER_CHANGED,
    RELATION_SET,
    REPLY,
    SKIP,
    UNDO,
    Event,
)
from actowl.app.replay import continues, rebuild_learner, replay, replay_is_path_free
from actowl.app.snapshots import (
    Keyed,
    digest,
    snapshot_key,
    snapshot_learner,
    states_signature,
)
from actowl.app.staleness import IN_EFFECT, AnswerState, AnswerTracker
from actowl.app.validation import LogCheck, valid_log
from actowl.engine.learner import Learner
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

    Never changed once made: :meth:`advance` returns a new state with a new learner (the
    engine's updates return new values and leave the old learner as it was), so a reader
    always sees one whole applied state.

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
    pending : int or None
        None when ``learner`` is the replay of ``kept``. Otherwise the state is provisional:
        the rebuild of the log up to this seq (the last event that needed one) is due, and
        ``learner`` is a stand-in (see the module docstring) never to be stored as a
        snapshot; :meth:`settled` makes the state whole.
    """

    seq: int
    events: tuple[Event, ...]
    kept: tuple[Event, ...]
    problems: tuple[str, ...]
    states: tuple[AnswerState, ...]
    learner: Learner
    check: LogCheck
    now: datetime | None = None
    rebuilds: int = 0
    source: str = "rebuilt"
    tracker: AnswerTracker | None = None
    pending: int | None = None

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
    def load(cls, store: Log, now: datetime | None, *, defer: bool = False) -> LiveState:
        """From the stored snapshot and the events after it, else rebuilt from the log.

        The snapshot is used only when :meth:`from_snapshot` takes it. ``defer``: as for
        :meth:`advance` (a rebuild the events after the snapshot need is left pending).
        """
        # the snapshot first: the log read after it reaches its position, even when another
        # process appends (and saves a newer snapshot) in between
        snap = store.read_snapshot()
        events = store.events()
        if snap is not None:
            live = cls.from_snapshot(store, events, snap, now)
            if live is not None:
                return live.advance(
                    [e for e in events if e.seq > live.seq], store, now, defer=defer
                )
        return cls.build(store, events, now)

    @classmethod
    def from_snapshot(
        cls,
        store: Keyed,
        events: list[Event],
        snap: tuple[int, str, str, str, bytes],
        now: datetime | None,
    ) -> LiveState | None:
        """The state at a snapshot's log position, or None when the snapshot is not usable.

        ``events`` is the log (at least up to the snapshot's position). The snapshot is used
        only when its key is this code's, configuration's, seed's and scene's
        (:func:`snapshot_key`), its digest matches, its log position exists, the answers in
        effect up to there are what the log says now and it validates
        (:func:`snapshot_learner`).
        """
        seq, key, signature, stored_digest, data = snap
        if (
            key != snapshot_key(store)
            or digest(data) != stored_digest
            or seq > (events[-1].seq if events else 0)
        ):
            return None
        prefix = [e for e in events if e.seq <= seq]
        kept, problems = valid_log(store.base_scene, prefix)
        tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
        st = tracker.states(now)
        if states_signature(st) != signature:
            return None
        try:
            learner = snapshot_learner(store, data)
        except SnapshotError:  # a pickle, or data that does not validate
            return None
        check = LogCheck(store.base_scene)
        for e in kept:
            check.apply(e)
        return cls(seq, tuple(prefix), tuple(kept), tuple(problems), tuple(st), learner,
                   check, now, 0, "snapshot", tracker)  # fmt: skip

    def advance(
        self,
        new: list[Event],
        store: Log,
        now: datetime | None,
        *,
        strict: bool = False,
        defer: bool = False,
    ) -> LiveState:
        """The state after ``new`` events (the log's next ones), as one update.

        Answers, skips and owner changes that leave every earlier answer's status alone are
        folded into a new learner, which is what the replay does next; anything else
        (an edit, an undo, earlier answers going stale, answers that go on a batch the
        learner has ended, :func:`~actowl.app.replay.continues`) rebuilds from the log once.
        With ``strict`` an event the rules refuse raises (a new write); otherwise it is left
        out and named in ``problems`` (an old log).

        ``defer``: a rebuild that replays every answer is left pending (the module
        docstring): the state returned is provisional, with the stand-in learner. A
        provisional state stays so, its stand-in told the later answers, until
        :meth:`settled`.
        """
        if not new:
            return self.at(store, now, defer=defer)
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
        # a relation told ("my dad is Taro") changes how answers are read, not the learner;
        # a sighting where the object is changes nothing the learner reads
        simple = all(
            e.kind in (ANSWER, REPLY, SKIP, OWNER_CHANGED, RELATION_SET, OBJECT_SEEN) for e in added
        )
        fresh = states[len(old) :]
        learner, rebuilds, pending = self.learner, self.rebuilds, self.pending
        # the earlier answers' states are mostly the very same objects: a quick comparison
        if (
            simple
            and states[: len(old)] == old
            and all(s.status == IN_EFFECT for s in fresh)
            and (pending is not None or not continues(old, fresh))
        ):
            if fresh:
                learner = replay(self.learner, fresh)  # a new learner; the old one is kept
        else:
            learner, pending = self._rebuilt(store, kept, now, states, defer, new[-1].seq)
            rebuilds += pending is None
        events = (*self.events, *new)
        return LiveState(new[-1].seq, events, tuple(kept), tuple(problems), states,
                         learner, check, now, rebuilds, self.source, tracker,
                         pending)  # fmt: skip

    @staticmethod
    def _rebuilt(
        store: Log,
        kept: list[Event],
        now: datetime | None,
        states: tuple[AnswerState, ...],
        defer: bool,
        seq: int,
    ) -> tuple[Learner, int | None]:
        """(learner, pending) of a rebuild at ``seq``: the replay, or with ``defer`` the
        stand-in (which is the replay itself where the settings are path-independent)."""
        learner = rebuild_learner(store.base_scene, store.config, store.seed, kept, now=now,
                                  states=states, approximate=defer)  # fmt: skip
        if defer and not replay_is_path_free(learner):
            return learner, seq
        return learner, None

    def leads(self, base: LiveState) -> bool:
        """Whether :meth:`settled` can make this state whole from ``base``: ``base`` is at or
        after :attr:`pending` and not past this state, the answers' states up to it are
        this state's (not so when the clock moved, or the log was rewritten after it), every
        answer after it is in effect, and no batch goes on across it
        (:func:`~actowl.app.replay.continues`)."""
        if base.seq > self.seq or (self.pending is not None and base.seq < self.pending):
            return False
        n = len(base.states)
        if self.states[:n] != base.states:
            return False
        fresh = self.states[n:]
        return all(s.status == IN_EFFECT for s in fresh) and not continues(base.states, fresh)

    def settled(self, base: LiveState) -> LiveState | None:
        """This state made whole from ``base``, the replay of the log up to a seq at or
        after :attr:`pending`: ``base``'s learner told this state's later answers (one
        :func:`replay`, as the replay of the whole log tells them). None when ``base`` does
        not lead here (:meth:`leads`).
        """
        if not self.leads(base):
            return None
        fresh = self.states[len(base.states) :]
        learner = base.learner
        if fresh:
            learner = replay(base.learner, fresh)  # a new learner; base's is kept
        return replace(self, learner=learner, rebuilds=self.rebuilds + 1, pending=None)

    def _tracker(self, store: Log) -> AnswerTracker:
        if self.tracker is not None:
            return self.tracker
        return AnswerTracker.walk(store.base_scene, self.kept, store.config)

    def at(self, store: Log, now: datetime | None, *, defer: bool = False) -> LiveState:
        """The same log at another clock: rebuilt only if an answer aged in between
        (``defer``: as for :meth:`advance`, the rebuild due at this state's seq)."""
        if store.config.max_age_days is None or now == self.now:
            return self
        states = tuple(self._tracker(store).states(now))
        if states == self.states:
            return replace(self, now=now)
        learner, pending = self._rebuilt(store, list(self.kept), now, states, defer, self.seq)
        return replace(self, states=states, learner=learner, now=now,
                       rebuilds=self.rebuilds + (pending is None), pending=pending)  # fmt: skip

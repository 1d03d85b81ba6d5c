"""Staleness: which answers of the log are still in effect.

Ownership changes over time (docs/robot.md, "Ownership that changes"): an answer stays in
effect until the object moves to another area or further than ``move_distance`` from where it
was when answered, until an ``owner_changed`` event ("this is now Jiro's") supersedes it,
until the object is removed, or (optionally) until it is older than ``max_age_days``. An
answer out of effect is kept in the log but not replayed, so the object becomes a candidate
again. :func:`answer_states` computes this as a pure function of scene + log + configuration
(+ the clock when an age limit is set); :class:`AnswerTracker` is the same rule carried
forward one event at a time, which an open store keeps. Where each object is follows the one
edit rule (:func:`~actowl.app.edits.apply_edit`).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from dataclasses import dataclass, replace
from datetime import datetime, timedelta

from actowl.app.config import StoreConfig
from actowl.app.edits import Objects, apply_edit, objects_of
from actowl.app.events import (
    ANSWER,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    OWNER_CHANGED,
    REPLY,
    SKIP,
    UNDO,
    Event,
    answer_like,
    parse_time,
    undone_seqs,
)
from actowl.scenes.scene import Scene

#: What happened to an answer (:func:`answer_states`).
IN_EFFECT, UNDONE, SUPERSEDED, MOVED, AGED, REMOVED = (
    "in-effect", "undone", "superseded", "moved", "aged", "removed"
)  # fmt: skip


@dataclass(frozen=True)
class AnswerState:
    """One answer (or skip, or owner change) of the log and whether it is still in effect.

    Attributes
    ----------
    seq : int
    object_id : str
    word : str or None
        The owner, ``shared`` or a group label; None for a skip ("I don't know").
    responder : str or None
    status : str
        ``in-effect``; ``undone``; ``superseded`` (a later owner change); ``moved`` (the
        object moved to another area or further than the move distance since it was
        answered); ``aged`` (older than the age limit); ``removed`` (the object is gone).
    replace_old : bool
        An owner change ("this is now Jiro's").
    seen_at : str
    why : str
        For ``moved``: where to ("the kitchen", or "2.3 m"); for ``aged``: the age in days.
    batch : int or None
        The batch it was committed in (:meth:`~actowl.app.store.Store.append_many`): answers
        of one batch are replayed with one model update. The states of one ``reply`` event
        (one per object it is about) are its batch.
    denied : bool
        A denial ("no, it's not Mei's"): ``word`` is the owner the object is not.
    """

    seq: int
    object_id: str
    word: str | None
    responder: str | None
    status: str
    replace_old: bool = False
    seen_at: str = ""
    why: str = ""
    batch: int | None = None
    denied: bool = False


def area_at(scene: Scene, x: float, y: float, area: str | None = None) -> str | None:
    """The declared area, else the first of the scene's area boxes containing (x, y)."""
    if area is not None:
        return area
    for a in scene.areas:
        if a.contains(x, y):
            return a.name
    return None


def answer_states(
    scene: Scene,
    events: Iterable[Event],
    config: StoreConfig | None = None,
    now: datetime | None = None,
) -> list[AnswerState]:
    """What happened to every answer, skip and owner change of the log, in log order.

    The rule (docs/robot.md, "Ownership that changes"): an answer is in effect until

    * it is undone;
    * an owner change about the same object comes later (``superseded``);
    * the object moves, after it, to another area, or further than ``config.move_distance``
      from where it was when last answered (``moved``; only with ``config.forget_moved``);
    * the object is removed (``removed``; an object added again under the same id starts
      afresh);
    * with ``config.max_age_days`` and ``now``: it was seen longer ago than that (``aged``).

    Computed by one walk over the log (:class:`AnswerTracker`, which an open store carries
    forward one event at a time).

    Parameters
    ----------
    scene : Scene
        The stored scene (before any edit).
    events : iterable of Event
        The log, in order.
    config : StoreConfig, optional
        The staleness rule (default :class:`StoreConfig`'s).
    now : datetime, optional
        The clock for the age rule (ignored without ``max_age_days``).
    """
    return AnswerTracker.walk(scene, events, config).states(now)


class AnswerTracker:
    """:func:`answer_states` kept up to date one event at a time.

    It holds the scene's objects (:func:`~actowl.app.edits.apply_edit`), which answers are in
    effect (per object) and where each object was when last answered, so that a new answer,
    skip, owner change or edit is applied in time independent of the length of the log (an
    edit shares every object it leaves alone): a new answer is appended; an owner change, a
    move that makes answers stale or a removal closes the object's answers in effect. Only an undo rewrites the past (the undone answer never counted: it did not
    supersede, anchor or get closed), so :meth:`add` refuses it and the caller walks the
    log again (:meth:`walk`). The age rule is applied on reading (:meth:`states`), as it
    depends on the clock. :meth:`add` changes this tracker; :meth:`copy` first to keep one.
    """

    def __init__(self, scene: Scene, config: StoreConfig | None = None):
        self.scene = scene
        self.config = config or StoreConfig()
        self.objects: Objects = objects_of(scene)  # never changed in place: shared by copies
        self._states: list[AnswerState] = []
        self.live: dict[str, list[int]] = {}  # object -> indexes into states still in effect
        self.anchor: dict[str, tuple[float, float, str | None]] = {}  # where when last answered

    @classmethod
    def walk(
        cls, scene: Scene, events: Iterable[Event], config: StoreConfig | None = None
    ) -> AnswerTracker:
        """The tracker after the whole log (undos included)."""
        evs = list(events)
        tracker = cls(scene, config)
        undone = undone_seqs(evs)
        for e in evs:
            tracker._step(e, e.seq in undone)
        return tracker

    def copy(self) -> AnswerTracker:
        other = copy.copy(self)
        other._states = list(self._states)
        other.live = {k: list(v) for k, v in self.live.items()}
        other.anchor = dict(self.anchor)
        return other

    def add(self, e: Event) -> None:
        """Apply the log's next event (not an undo: that one needs :meth:`walk`)."""
        if e.kind == UNDO:
            raise ValueError("an undo rewrites earlier answers: walk the log again")
        self._step(e, False)

    def _close(self, oid: str, status: str, why: str = "") -> None:
        for j in self.live.pop(oid, []):
            self._states[j] = replace(self._states[j], status=status, why=why)
        self.anchor.pop(oid, None)

    def where(self, oid: str) -> tuple[float, float, str | None]:
        """Where an object of the scene is now: (x, y, its area or None, :func:`area_at`)."""
        o = self.objects[oid]
        x, y = float(o["x"]), float(o["y"])
        return x, y, area_at(self.scene, x, y, o.get("area"))

    def _step(self, e: Event, undone: bool) -> None:
        oid, states = e.object_id, self._states
        if e.kind == REPLY:
            if answer_like(e):
                self._reply(e, undone)
            return
        if answer_like(e) and oid is not None:
            if e.kind == OWNER_CHANGED:
                word: str | None = str(e.data["owner"])
            elif e.kind == SKIP or e.data.get("effect") == "skip":
                word = None
            else:
                word = str(e.data["owner"])
            status = UNDONE if undone else (REMOVED if oid not in self.objects else IN_EFFECT)
            states.append(
                AnswerState(e.seq, oid, word, e.data.get("responder"), status,
                            replace_old=e.kind == OWNER_CHANGED, seen_at=e.seen,
                            batch=e.data.get("batch") if e.kind == ANSWER else None)
            )  # fmt: skip
            if status != IN_EFFECT:
                return
            if e.kind == OWNER_CHANGED:
                self._close(oid, SUPERSEDED)
            self.live.setdefault(oid, []).append(len(states) - 1)
            self.anchor[oid] = self.where(oid)
            return
        objects = apply_edit(self.objects, e)
        if oid is None or objects is self.objects:  # not an edit, or of no object there
            return
        self.objects = objects
        if e.kind == OBJECT_REMOVED:
            self._close(oid, REMOVED)
        elif e.kind == OBJECT_MOVED and self.config.forget_moved and oid in self.anchor:
            why = moved_since(self.anchor[oid], self.where(oid), self.config.move_distance)
            if why:
                self._close(oid, MOVED, why)

    def _reply(self, e: Event, undone: bool) -> None:
        """The states of a ``reply``: per object, its denial, its answer (the owner asked
        about) or its skip, denials first (as ``Learner.tell_reply`` records them)."""
        d = e.data
        word = str(d["owner"])
        parts: list[tuple[str, str | None, bool]]
        if d.get("effect") == "skip":
            parts = [(o, None, False) for o in d["objects"]]
        else:
            parts = [(o, word, True) for o in d["denied"]] + [(o, word, False) for o in d["named"]]
        for oid, w, denied in parts:
            status = UNDONE if undone else (REMOVED if oid not in self.objects else IN_EFFECT)
            self._states.append(
                AnswerState(e.seq, oid, w, d.get("responder"), status, seen_at=e.seen,
                            batch=e.seq, denied=denied)
            )  # fmt: skip
            if status == IN_EFFECT:
                self.live.setdefault(oid, []).append(len(self._states) - 1)
                self.anchor[oid] = self.where(oid)

    def states(self, now: datetime | None = None) -> list[AnswerState]:
        """Every answer's state, in log order; with an age limit and ``now``, answers in
        effect seen longer ago than the limit are ``aged`` (the tracker itself is unchanged)."""
        out = list(self._states)
        cfg = self.config
        if cfg.max_age_days is not None and now is not None:
            limit = timedelta(days=cfg.max_age_days)
            for js in self.live.values():
                for j in js:
                    age = now - parse_time(out[j].seen_at)
                    if age > limit:
                        out[j] = replace(out[j], status=AGED, why=f"{age.days} days")
        return out


def moved_since(
    before: tuple[float, float, str | None], after: tuple[float, float, str | None], distance: float
) -> str:
    """Why a move makes answers stale ("the kitchen", "2.3 m"), or "" when it does not.

    ``before``/``after`` are (x, y, area or None); a change of known area counts, else a
    straight-line distance above ``distance`` metres.
    """
    if before[2] is not None and after[2] is not None and before[2] != after[2]:
        return "the " + after[2].replace("_", " ")
    d = float(((after[0] - before[0]) ** 2 + (after[1] - before[1]) ** 2) ** 0.5)
    if d > distance:
        return f"{d:.1f} m"
    return ""


def effective_answers(
    events: Iterable[Event],
    scene: Scene,
    config: StoreConfig | None = None,
    now: datetime | None = None,
) -> list[tuple[str, str | None]]:
    """(object id, answer word or None for a skip) still in effect, in log order.

    ``scene`` is the stored scene (before edits); see :func:`answer_states` for the rule.
    An object answered twice keeps both here (the learner decides: with trusted answers the
    latest replaces the earlier).
    """
    return [
        (s.object_id, s.word)
        for s in answer_states(scene, events, config, now)
        if s.status == IN_EFFECT
    ]

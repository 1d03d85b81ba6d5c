"""The log's event type: its kinds, one entry (:class:`Event`), one to append (:class:`Append`).

Every entry of a store's log is an :class:`Event`: its position (``seq``), its kind (one of
:data:`EVENT_KINDS`), its object, its kind-specific data, and two times: ``time``, when it was
committed, and ``seen_at``, when it happened (a robot's observation, a person's statement;
given by the caller, default the commit time). Times are ISO 8601 UTC text
(:func:`format_time`, :func:`parse_time`).

This module holds the type and the pure facts of one event or of a list of them (what an
undo undoes, what is left to undo); what an event does to the scene is
:mod:`actowl.app.edits`, whether it may be applied at all :mod:`actowl.app.validation`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

from actowl.app.errors import StoreError

#: The longest text an event may carry (an answer, a question, an owner change).
MAX_TEXT = 2000

#: Event kinds of the log.
ANSWER, SKIP, UNDO = "answer", "skip", "undo"
OBJECT_ADDED, OBJECT_MOVED, OBJECT_REMOVED = "object_added", "object_moved", "object_removed"
OWNER_CHANGED = "owner_changed"
SEEN_USING = "seen_using"
#: A robot saw an object where the scene has it (``actowl observe``): when and where it was
#: seen, nothing else; it leaves the scene and the learner as they are.
OBJECT_SEEN = "object_seen"
#: A relation someone told the robot ("my dad is Taro"): used to read answers from then on.
RELATION_SET = "relation_set"
#: A profile someone told ("Taro is a student"): the owner's profile and the owner prior
#: it gives (docs/profiles.md).
PROFILE_SET = "profile_set"
#: The reply to a question of another kind than "whose is this?" (docs/kinds.md): "no, it's
#: not Mei's", "the same owner", "these are mine".
REPLY = "reply"
#: The question kinds a ``reply`` event answers, and the structured replies each takes
#: (which-mine: the list of the objects that are the person's).
REPLY_KINDS: dict[str, tuple[str, ...]] = {
    "confirm-owner": ("yes", "no"),
    "same-owner": ("same", "different"),
    "which-mine": (),
}
EVENT_KINDS = (
    ANSWER,
    SKIP,
    UNDO,
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    OWNER_CHANGED,
    SEEN_USING,
    RELATION_SET,
    PROFILE_SET,
    OBJECT_SEEN,
    REPLY,
)
#: The event kinds that say where an object was seen (its last-seen time, :func:`last_seen`).
SIGHTINGS = (OBJECT_ADDED, OBJECT_MOVED, OBJECT_SEEN)
#: The longest ``source`` an observed event may name (a bag, a topic, a stream).
MAX_SOURCE = 500
#: What an answer event does to the learner: ``tell`` (an owner or shared), ``skip`` ("I don't
#: know") or ``none`` (not understood; the question is asked again).
EFFECTS = ("tell", "skip", "none")
#: The event kinds :meth:`~actowl.app.store.Store.append_many` commits together as one batch.
BATCHED = (ANSWER,)


@dataclass(frozen=True)
class Event:
    """One entry of the log.

    Attributes
    ----------
    seq : int
        Position in the log (1, 2, ...), the order the learner replays.
    kind : str
        One of :data:`EVENT_KINDS`.
    object_id : str or None
    data : dict
        Kind-specific fields. ``answer``: text, responder, owner (owner name, ``shared`` or
        ``unknown``), confidence, effect (:data:`EFFECTS`), question, reason. ``skip``:
        question. ``undo``: undoes (the seq undone). ``object_added``: object (scene-file
        form) and optionally p_owned (its class's P(owned) when the stored priors lack it).
        ``object_moved``: x, y and optionally area. ``owner_changed``: owner, responder, text
        (a new answer that supersedes every earlier one about the object). ``object_seen``:
        x, y (where it was seen). Edits and sightings from ``actowl observe`` also carry
        ``source`` (the bag or stream they came from). ``reply``
        (:func:`reply_event`): question kind, objects, owner asked about, reference,
        responder, reply, effect, named (told as that owner's), denied (not that owner's),
        text, question; ``object`` is its first object.
    time : str
        ISO 8601 UTC time of the commit.
    seen_at : str
        ISO 8601 UTC time the event happened (default: ``time``); the age rule uses it.
    """

    seq: int
    kind: str
    object_id: str | None
    data: dict[str, Any]
    time: str
    seen_at: str = ""

    @property
    def seen(self) -> str:
        return self.seen_at or self.time

    def to_json(self) -> dict[str, Any]:
        """Flat JSON; an added object's scene-file form is under ``fields`` (``object`` is
        its id, as in every event)."""
        data = dict(self.data)
        if self.kind == OBJECT_ADDED and "object" in data:
            data["fields"] = data.pop("object")
        return {
            "seq": self.seq,
            "kind": self.kind,
            "object": self.object_id,
            "time": self.time,
            "seen_at": self.seen,
            **data,
        }


@dataclass(frozen=True)
class Append:
    """One event to append (:meth:`~actowl.app.store.Store.append_many`): its kind, object,
    data, when it happened (None: now) and the idempotency (key, request, reply) or None."""

    kind: str
    object_id: str | None
    data: Mapping[str, Any]
    seen_at: str | datetime | None = None
    idempotency: tuple[str, str, Callable[[Event], Mapping[str, Any]]] | None = None


def answer_event(
    object_id: str,
    *,
    text: str,
    responder: str | None,
    owner: str,
    confidence: float,
    effect: str,
    question: str = "",
    reason: str = "",
    seen_at: str | datetime | None = None,
    idempotency: tuple[str, str, Callable[[Event], Mapping[str, Any]]] | None = None,
) -> Append:
    """An answer to append (:meth:`~actowl.app.store.Store.record_answer`,
    :meth:`~actowl.app.store.Store.append_many`).
    ``effect`` says what it does to the learner (:data:`EFFECTS`)."""
    if effect not in EFFECTS:
        raise ValueError(f"unknown effect {effect!r}")
    data = {
        "text": text,
        "responder": responder,
        "owner": owner,
        "confidence": round(float(confidence), 6),
        "effect": effect,
        "question": question,
        "reason": reason,
    }
    return Append(ANSWER, object_id, data, seen_at, idempotency)


def reply_parts(
    kind: str, objects: Sequence[str], reply: str | Sequence[str]
) -> tuple[list[str], list[str]]:
    """(named, denied) of a structured ``reply`` to a question of ``kind`` about ``objects``:
    the objects told as the asked owner's and those said not to be.

    Raises
    ------
    ValueError
        For a reply that does not fit the kind (a which-mine reply naming an object that
        was not asked about, a confirm-owner reply other than yes/no, ...).
    """
    if kind not in REPLY_KINDS:
        raise ValueError(f"reply: unknown question kind {kind!r} (one of {', '.join(REPLY_KINDS)})")
    if kind == "which-mine":
        if isinstance(reply, str) or not all(isinstance(o, str) for o in reply):
            raise ValueError("reply: which-mine takes the list of the objects that are theirs")
        extra = [o for o in reply if o not in objects]
        if extra:
            raise ValueError(f"reply: {extra[0]!r} was not asked about")
        named = [o for o in objects if o in set(reply)]
        return named, [o for o in objects if o not in set(reply)]
    yes, no = REPLY_KINDS[kind]
    if reply not in (yes, no):
        raise ValueError(f"reply: {kind} takes {yes!r} or {no!r}, not {reply!r}")
    return (list(objects), []) if reply == yes else ([], list(objects))


def reply_event(
    kind: str,
    objects: Sequence[str],
    *,
    owner: str,
    responder: str | None,
    reply: str | Sequence[str] | None,
    reference: str | None = None,
    text: str = "",
    question: str = "",
    confidence: float = 1.0,
    seen_at: str | datetime | None = None,
) -> Append:
    """A reply to a question of another kind to append (:meth:`Session.reply`).

    ``reply`` None is not understood (effect ``none``: nothing learned, the question comes
    again); ``unknown`` is "I don't know" (effect ``skip``: its objects wait); otherwise
    :func:`reply_parts` (effect ``tell``)."""
    named: list[str] = []
    denied: list[str] = []
    if reply is None or reply == "unknown":
        effect = "none" if reply is None else "skip"
    else:
        effect = "tell"
        named, denied = reply_parts(kind, objects, reply)
    data = {
        "question_kind": kind,
        "objects": list(objects),
        "owner": owner,
        "reference": reference,
        "responder": responder,
        "reply": reply if isinstance(reply, str) or reply is None else list(reply),
        "effect": effect,
        "named": named,
        "denied": denied,
        "confidence": round(float(confidence), 6),
        "text": text,
        "question": question,
    }
    return Append(REPLY, objects[0], data, seen_at)


def format_time(when: datetime) -> str:
    """ISO 8601 UTC with milliseconds and ``Z`` (a naive time is taken as UTC)."""
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return when.astimezone(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def parse_time(value: str | datetime) -> datetime:
    """An ISO 8601 time (``2025-03-01``, ``2025-03-01T09:30:00Z``, ...) as an aware UTC time.

    Raises
    ------
    StoreError
        For text that is not such a time.
    """
    if isinstance(value, datetime):
        when = value
    else:
        try:
            when = datetime.fromisoformat(str(value).strip())
        except ValueError:
            raise StoreError(
                f"seen_at: {value!r} is not an ISO 8601 time (e.g. 2025-03-01T09:30:00Z)"
            ) from None
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return when.astimezone(UTC)


def answer_like(e: Event) -> bool:
    """Whether ``e`` changes what the learner was told: a skip, an owner change, or an answer
    or a reply that tells (an owner or shared, a denial) or skips ("I don't know"); one not
    understood does not."""
    if e.kind in (SKIP, OWNER_CHANGED):
        return True
    return e.kind in (ANSWER, REPLY) and e.data.get("effect") in ("tell", "skip")


def undone_seqs(events: Iterable[Event]) -> set[int]:
    """The seqs the log's undos undo."""
    return {int(e.data["undoes"]) for e in events if e.kind == UNDO}


def undoable(events: Sequence[Event]) -> Event | None:
    """The last answer, skip or owner change that changed the learner and is not undone yet."""
    undone = undone_seqs(events)
    for e in reversed(events):
        if e.seq not in undone and answer_like(e):
            return e
    return None


def last_seen(events: Iterable[Event]) -> dict[str, dict[str, Any]]:
    """Where and when each object was last seen: object id -> ``{"time", "x", "y",
    "source"}``, from the last :data:`SIGHTINGS` event about it that names a ``source`` (an
    observation; an object typed in by a person was never seen). ``time`` is the event's
    ``seen_at``; ``x``, ``y`` where it was seen. Objects removed since are left out."""
    out: dict[str, dict[str, Any]] = {}
    for e in events:
        oid = e.object_id
        if oid is None:
            continue
        if e.kind == OBJECT_REMOVED:
            out.pop(oid, None)
        elif e.kind in SIGHTINGS and "source" in e.data:
            where = e.data["object"] if e.kind == OBJECT_ADDED else e.data
            out[oid] = {"time": e.seen, "x": float(where["x"]), "y": float(where["y"]),
                        "source": str(e.data["source"])}  # fmt: skip
    return out

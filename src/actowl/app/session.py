"""The question-and-answer loop over a store, independent of any terminal or HTTP I/O.

``actowl ask`` and the HTTP API both drive a :class:`Session`: it rebuilds the learner from the
store's log (and again whenever another process has appended to it), phrases the next question
with the language backend, understands free-text answers, logs each answer in its own
transaction and says when to stop.

Stopping rule: the learner's one stop rule (:meth:`actowl.engine.learner.Learner.stop_reason`),
the same that ``simulate`` and ``benchmark`` apply: the session is finished when no candidate
is left, or when every remaining candidate's most probable label (an owner or ``shared``) has
probability ≥ ``confidence``.

Scene edits (an object added, moved or removed, "this is now Jiro's") go through the session
too. An object whose answers went stale (it moved to another area, or too far; or they aged)
is a candidate again, and its question says why: "The red cup moved to the kitchen since
Taro said it was Taro's. Whose is it now?"

An answer that names the owner through a relation nobody has told the robot ("It's my dad's"
in a scene without relations) is logged as not understood and opens a
:class:`Clarification`: "Who is your dad: taro, hanako or jiro?". :meth:`Session.clarify`
reads the reply, logs the relation (a ``relation_set`` event of the store) and reads the
waiting answer again; every later answer of that person uses the relation too.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

from actowl.app.store import (
    AGED,
    IN_EFFECT,
    MOVED,
    AnswerState,
    Event,
    Store,
    logged_relations,
)
from actowl.language.base import UNKNOWN, SceneContext
from actowl.scenes.scene import SHARED, Scene, SceneError, normalise_owner

#: Default probability the owner of every owned object must reach before the session stops.
DEFAULT_CONFIDENCE = 0.9
#: Interpretation reasons that mean "I don't know" (logged, the object is skipped).
DONT_KNOW_REASONS = ("unsure",)


@dataclass(frozen=True)
class Pending:
    """The question to ask now.

    Attributes
    ----------
    object_id : str
    text : str
        The question in natural language (language backend, Prompt 2).
    utility : float
        The selector's utility of the object (IG in nats).
    tied : int
        Candidates sharing the best utility.
    """

    object_id: str
    text: str
    utility: float
    tied: int


@dataclass(frozen=True)
class Clarification:
    """A question to ask before an answer can be read: "Who is your dad: taro or jiro?".

    Attributes
    ----------
    object_id : str
        The object the waiting answer is about.
    text : str
        The question.
    relation : str
        The relation word as said (``"dad"``).
    relative_to : str
        Whose relation it is (an owner).
    responder : str or None
        Who gave the waiting answer.
    answer_text : str
        The waiting answer, read again once the relation is known.
    candidates : tuple of str
        The owners the reply may name.
    """

    object_id: str
    text: str
    relation: str
    relative_to: str
    responder: str | None
    answer_text: str
    candidates: tuple[str, ...]
    seen_at: str | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "object": self.object_id,
            "question": self.text,
            "relation": self.relation,
            "relative_to": self.relative_to,
            "candidates": list(self.candidates),
        }


def clarification_text(
    relation: str, relative_to: str, responder: str | None, names: list[str]
) -> str:
    """ "Who is your dad: taro, hanako or jiro?" ("Who is Jiro's sister: ...?" for another)."""
    whose = "your" if relative_to == responder else f"{relative_to[:1].upper()}{relative_to[1:]}'s"
    listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + f" or {names[-1]}"
    return f"Who is {whose} {relation}: {listed}?"


@dataclass(frozen=True)
class Outcome:
    """What an answer did.

    Attributes
    ----------
    effect : str
        ``tell`` (an owner or shared was recorded), ``skip`` ("I don't know") or ``none``
        (not understood: nothing changed, the same question comes again).
    owner : str
        The understood owner, ``shared`` or ``unknown``.
    confidence : float
    reason : str
    event : Event
    clarification : Clarification or None
        Set when the answer named someone through a relation nobody has told the robot:
        the question to ask (:meth:`Session.clarify` reads its reply).
    """

    effect: str
    owner: str
    confidence: float
    reason: str
    event: Event
    clarification: Clarification | None = None


@dataclass(frozen=True)
class Status:
    """Whether the session is finished, and why (``confident`` or ``no-candidates``)."""

    done: bool
    reason: str | None
    message: str


class Session:
    """Ask and answer over a store.

    Parameters
    ----------
    store : Store
    backend : language backend
        Used for ``question`` and ``understand`` (see :mod:`actowl.language.base`).
    confidence : float
        The stopping threshold (see the module docstring).
    clock : callable returning a datetime, optional
        "Now" for the store's age limit (default: the system clock, UTC).
    """

    def __init__(
        self,
        store: Store,
        backend: Any,
        confidence: float = DEFAULT_CONFIDENCE,
        clock: Callable[[], datetime] | None = None,
    ):
        if not 0.0 < confidence <= 1.0:
            raise ValueError("confidence must be in (0, 1]")
        self.store = store
        self.backend = backend
        self.confidence = float(confidence)
        self.clock = clock or (lambda: datetime.now(UTC))
        self._seq = -1
        self._events: list[Event] = []
        self._states: list[AnswerState] = []
        self._learner: Any = None
        self._pending: Pending | None = None
        self._clarification: Clarification | None = None
        self.sync()

    # -- state -------------------------------------------------------------------------
    def sync(self) -> bool:
        """Rebuild the learner if the log has grown, or answers have aged, since; True when
        it was rebuilt."""
        last = self.store.last_seq()
        now = self.clock()
        if last == self._seq:
            if self.store.config.max_age_days is None:
                return False
            states = self.store.answer_states(self._events, now)
            if states == self._states:
                return False
        self._events = self.store.events()
        self._states = self.store.answer_states(self._events, now)
        self._learner = self.store.learner(self._events, now)
        self._seq = last
        self._pending = None
        return True

    @property
    def answer_states(self) -> list[AnswerState]:
        """Every answer of the log and whether it is still in effect (see :mod:`actowl.app.store`)."""
        return list(self._states)

    def stale(self) -> dict[str, AnswerState]:
        """Objects with no answer in effect whose latest answer went stale (moved or aged)."""
        ids = set(self.scene.object_ids)
        latest: dict[str, AnswerState] = {}
        live: set[str] = set()
        for st in self._states:
            if st.object_id not in ids:
                continue
            if st.status == IN_EFFECT:
                live.add(st.object_id)
            elif st.status in (MOVED, AGED):
                latest[st.object_id] = st
        return {o: st for o, st in latest.items() if o not in live}

    @property
    def learner(self) -> Any:
        return self._learner

    @property
    def scene(self) -> Scene:
        return self._learner.scene

    @property
    def events(self) -> list[Event]:
        return list(self._events)

    @property
    def relations(self) -> dict[str, dict[str, str]]:
        """The scene's relations with those told since (:meth:`clarify`)."""
        return logged_relations(self.scene, self._events)

    @property
    def clarification(self) -> Clarification | None:
        """The question to ask before the last answer can be read, if any."""
        return self._clarification

    def known_owners(self) -> dict[str, str]:
        """Answers so far and the pre-classified shared objects (for question wording)."""
        known = dict.fromkeys(self._learner.pseudo_shared, SHARED)
        known.update(self._learner.answers)
        return known

    def ownership(self) -> dict[str, Any]:
        """Object id → :class:`~actowl.engine.learner.Belief`."""
        return self._learner.ownership()

    def status(self) -> Status:
        """Finished or not, by the learner's stop rule (see the module docstring)."""
        reason = self._learner.stop_reason(self.confidence)
        if reason == "no-candidates":
            return Status(True, reason, "No object is left to ask about.")
        if reason == "confident":
            return Status(
                True,
                reason,
                f"Every object left to ask about is known with probability ≥ {self.confidence:g}.",
            )
        left = len(self._learner.candidates())
        return Status(
            False,
            None,
            f"{left} object(s) left to ask about, some below {self.confidence:g}",
        )

    # -- asking ------------------------------------------------------------------------
    def question(self) -> Pending | None:
        """The next question, or None when :meth:`status` says the session is finished."""
        self.sync()
        if self._pending is not None:
            return self._pending
        if self.status().done:
            return None
        q = self._learner.ask()
        if q is None:
            return None
        stale = self.stale().get(q.object_id)
        if stale is not None:
            text = reask_text(self.scene, q.object_id, stale)
        else:
            context = SceneContext(self.scene, self.known_owners())
            text = self.backend.question(q.object_id, context)
        self._pending = Pending(q.object_id, text, q.utility, q.tied)
        return self._pending

    def _question_text(self, object_id: str) -> str:
        if self._pending is not None and self._pending.object_id == object_id:
            return self._pending.text
        return ""

    def answer(
        self,
        object_id: str,
        text: str,
        responder: str | None,
        seen_at: str | datetime | None = None,
    ) -> Outcome:
        """Understand a free-text answer about ``object_id``, log it and update the learner.

        Raises
        ------
        SceneError
            For an unknown object or a responder who is not an owner of the scene.
        """
        self.sync()
        scene = self.scene
        scene.index_of(object_id)
        who = self._responder(responder)
        question = self._question_text(object_id)
        groups: dict[str, Any] = {"groups": tuple(scene.group_labels)} if scene.group_labels else {}
        if scene.aliases:
            groups["aliases"] = scene.aliases
        result = self.backend.understand(
            question, text, who, scene.owners, self.relations, **groups
        )
        self._clarification = None
        if result.owner == UNKNOWN:
            effect = "skip" if result.reason in DONT_KNOW_REASONS else "none"
        else:
            effect = "tell"
        event = self.store.record_answer(
            object_id,
            text=text,
            responder=who,
            owner=result.owner,
            confidence=result.confidence,
            effect=effect,
            question=question,
            reason=result.reason,
            seen_at=seen_at,
        )
        self.sync()
        clarification = None
        if result.owner == UNKNOWN and result.relation and result.relative_to in scene.owners:
            names = [o for o in scene.owners if o != result.relative_to]
            clarification = Clarification(
                object_id,
                clarification_text(result.relation, result.relative_to, who, names),
                result.relation,
                result.relative_to,
                who,
                text,
                tuple(names),
                event.seen,
            )
            self._clarification = clarification
        return Outcome(
            effect, result.owner, float(result.confidence), result.reason, event, clarification
        )

    def clarify(self, text: str) -> Outcome | None:
        """Read the reply to :attr:`clarification`; None when it names none of the candidates.

        A reply naming one candidate ("Taro", "it's taro", an alias) logs the relation for
        the person it is relative to and reads the waiting answer again with it (that
        answer's :class:`Outcome` is returned). Otherwise nothing is logged and the
        clarification stays open.

        Raises
        ------
        ValueError
            When no clarification is open.
        """
        c = self._clarification
        if c is None:
            raise ValueError("no clarification is open: there is nothing to answer")
        scene = self.scene
        extra: dict[str, Any] = {"aliases": scene.aliases} if scene.aliases else {}
        got = self.backend.understand(c.text, text, None, list(c.candidates), {}, **extra)
        if got.owner not in c.candidates:
            return None
        self.store.record_relation(c.relative_to, c.relation, got.owner)
        self.sync()
        self._clarification = None
        return self.answer(c.object_id, c.answer_text, c.responder, seen_at=c.seen_at)

    def answer_structured(
        self,
        object_id: str,
        owner: str,
        responder: str | None = None,
        seen_at: str | datetime | None = None,
    ) -> Outcome:
        """Log a structured answer (an owner's name or ``shared``)."""
        self.sync()
        self.scene.index_of(object_id)
        who = self._responder(responder) if responder is not None else None
        word = normalise_owner(self.scene, owner)
        event = self.store.record_answer(
            object_id,
            text=owner,
            responder=who,
            owner=word,
            confidence=1.0,
            effect="tell",
            question=self._question_text(object_id),
            reason="structured",
            seen_at=seen_at,
        )
        self.sync()
        return Outcome("tell", word, 1.0, "structured", event)

    def skip(self, object_id: str) -> Event:
        """Skip the object without an answer (logged; it is not asked again)."""
        self._clarification = None
        self.sync()
        event = self.store.record_skip(object_id, self._question_text(object_id))
        self.sync()
        return event

    def undo(self) -> Event | None:
        """Undo the last answer or skip (logged as an ``undo`` event); None if nothing to undo."""
        self.sync()
        event = self.store.record_undo()
        self.sync()
        return event

    # -- scene edits -----------------------------------------------------------------------
    def add_object(self, obj: Mapping[str, Any], seen_at: str | datetime | None = None) -> Event:
        """Log a new object (scene-file form); it becomes a candidate.

        A class the stored priors do not know is classified by the language backend now
        (Prompt 1) and its P(owned) is logged with the event.
        """
        self.sync()
        cls = str(obj.get("class", ""))
        p_owned = None
        if cls and cls not in self.store.config.priors:
            p_owned = float(self.backend.classify([cls], self.scene.environment).get(cls, 1.0))
        event = self.store.add_object(obj, p_owned=p_owned, seen_at=seen_at)
        self.sync()
        return event

    def move_object(
        self,
        object_id: str,
        x: float,
        y: float,
        area: str | None = None,
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log a move (its answers go stale when it changed area or moved far)."""
        self.sync()
        event = self.store.move_object(object_id, x, y, area, seen_at=seen_at)
        self.sync()
        return event

    def remove_object(self, object_id: str, seen_at: str | datetime | None = None) -> Event:
        """Log that an object is gone (out of the questions, the table and resolve)."""
        self.sync()
        event = self.store.remove_object(object_id, seen_at=seen_at)
        self.sync()
        return event

    def change_owner(
        self,
        object_id: str,
        owner: str,
        responder: str | None = None,
        text: str = "",
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log "this is now Jiro's": it supersedes every earlier answer about the object."""
        self.sync()
        who = self._responder(responder)
        event = self.store.change_owner(object_id, owner, who, text=text, seen_at=seen_at)
        self.sync()
        return event

    def _responder(self, responder: str | None) -> str | None:
        if responder is None:
            return None
        for owner in self.scene.owners:
            if owner.lower() == responder.strip().lower():
                return owner
        raise SceneError([f"responder: {responder!r} is not in owners"])


def belief_rows(scene: Scene, beliefs: Mapping[str, Any]) -> list[dict[str, Any]]:
    """One row per object for tables: id, class, colour, owner, confidence."""
    return [
        {
            "id": o.id,
            "class": o.class_,
            "color": o.color,
            "owner": beliefs[o.id].owner,
            "confidence": beliefs[o.id].confidence,
        }
        for o in scene.objects
    ]


def describe(scene: Scene, object_id: str) -> str:
    """\"the red cup\": the colour and the class, lower case."""
    obj = scene.object(object_id)
    words = [obj.color] if obj.color else []
    return "the " + " ".join([*words, obj.class_.lower()])


def owner_phrase(word: str | None) -> str:
    """How to say an answer word: "Taro's", "shared", "Taro and Hanako's"."""
    if word is None:
        return "unknown"
    if word == SHARED:
        return "shared"
    names = [w.capitalize() for w in word.split("+")]
    if len(names) == 1:
        return f"{names[0]}'s"
    return ", ".join(names[:-1]) + f" and {names[-1]}'s"


def reask_text(scene: Scene, object_id: str, state: AnswerState) -> str:
    """The question for an object whose answer went stale, saying why.

    Examples
    --------
    "The red cup moved to the kitchen since Taro said it was Taro's. Whose is it now?"
    """
    what = describe(scene, object_id)
    said = (
        f"{state.responder.capitalize()} said it was {owner_phrase(state.word)}"
        if state.responder
        else f"it was said to be {owner_phrase(state.word)}"
    )
    if state.word is None:
        said = "it was last asked about"
    if state.status == MOVED:
        where = f"to {state.why}" if state.why.startswith("the ") else state.why
        head = f"{what[0].upper()}{what[1:]} moved {where} since {said}."
    else:
        head = f"It is {state.why} since {said} (about {what})."
    return f"{head} Whose is it now?"

"""The question-and-answer loop over a store, independent of any terminal or HTTP I/O.

``actowl ask`` and the HTTP API both drive a :class:`Session`: it rebuilds the learner from the
store's log (and again whenever another process has appended to it), phrases the next question
with the language backend, understands free-text answers, logs each answer in its own
transaction and says when to stop.

Stopping rule: the session is finished when no candidate is left, or when every object that is
not pre-classified as shared has a most probable label (an owner or ``shared``) with probability
≥ ``confidence``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from actowl.language.base import UNKNOWN, SceneContext
from actowl.scene import SHARED, Scene, SceneError, normalise_owner
from actowl.store import Event, Store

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
    """

    effect: str
    owner: str
    confidence: float
    reason: str
    event: Event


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
    """

    def __init__(self, store: Store, backend: Any, confidence: float = DEFAULT_CONFIDENCE):
        if not 0.0 < confidence <= 1.0:
            raise ValueError("confidence must be in (0, 1]")
        self.store = store
        self.backend = backend
        self.confidence = float(confidence)
        self._seq = -1
        self._events: list[Event] = []
        self._learner: Any = None
        self._pending: Pending | None = None
        self.sync()

    # -- state -------------------------------------------------------------------------
    def sync(self) -> bool:
        """Rebuild the learner if the log has grown since; True when it was rebuilt."""
        last = self.store.last_seq()
        if last == self._seq:
            return False
        self._events = self.store.events()
        self._learner = self.store.learner(self._events)
        self._seq = last
        self._pending = None
        return True

    @property
    def learner(self) -> Any:
        return self._learner

    @property
    def scene(self) -> Scene:
        return self._learner.scene

    @property
    def events(self) -> list[Event]:
        return list(self._events)

    def known_owners(self) -> dict[str, str]:
        """Answers so far and the pre-classified shared objects (for question wording)."""
        known = dict.fromkeys(self._learner.pseudo_shared, SHARED)
        known.update(self._learner.answers)
        return known

    def ownership(self) -> dict[str, Any]:
        """Object id → :class:`~actowl.learner.Belief`."""
        return self._learner.ownership()

    def status(self) -> Status:
        """Finished or not (see the module docstring for the rule)."""
        if not self._learner.candidates():
            return Status(True, "no-candidates", "No object is left to ask about.")
        pseudo = set(self._learner.pseudo_shared)
        beliefs = self.ownership()
        unsure = [
            o for o, b in beliefs.items() if o not in pseudo and b.confidence < self.confidence
        ]
        if not unsure:
            return Status(
                True,
                "confident",
                f"Every object's owner is known with probability ≥ {self.confidence:g}.",
            )
        return Status(False, None, f"{len(unsure)} object(s) below {self.confidence:g}")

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
        text = self.backend.question(q.object_id, SceneContext(self.scene, self.known_owners()))
        self._pending = Pending(q.object_id, text, q.utility, q.tied)
        return self._pending

    def _question_text(self, object_id: str) -> str:
        if self._pending is not None and self._pending.object_id == object_id:
            return self._pending.text
        return ""

    def answer(self, object_id: str, text: str, responder: str | None) -> Outcome:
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
        result = self.backend.understand(question, text, who, scene.owners, scene.relations)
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
        )
        self.sync()
        return Outcome(effect, result.owner, float(result.confidence), result.reason, event)

    def answer_structured(
        self, object_id: str, owner: str, responder: str | None = None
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
        )
        self.sync()
        return Outcome("tell", word, 1.0, "structured", event)

    def skip(self, object_id: str) -> Event:
        """Skip the object without an answer (logged; it is not asked again)."""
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

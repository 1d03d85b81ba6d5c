"""The question-and-answer loop over a store, independent of any terminal or HTTP I/O.

``actowl ask`` and the HTTP API both drive a :class:`Session`: it serves the store's live learner
(:class:`~actowl.app.store.LiveState`, brought up to date when another process has appended to
the log), phrases the next question with the language backend, understands free-text answers,
logs each answer in its own transaction and says when to stop.

Threads: one write at a time (a lock held only while the event is checked, applied to a copy
and committed; never during a language-backend call). Answers that arrive while another write
holds the lock wait for it together and are then committed by one of them as one batch: one
model update for all of them (:meth:`~actowl.app.store.Store.append_many`, which marks the
batch in the log so that every replay does the same), so the work per answer falls as the
answers come faster. One answer at a time (``actowl ask``, one client) is never batched.
Reads never wait: they serve the last applied state, which a write replaces whole once it
has committed. On a store that rebuilds in the background (``actowl serve``,
:mod:`actowl.app.rebuild`) an edit that rewrites the past is committed at once and served
provisionally; the rebuilt state replaces it with no write (:meth:`Session.current` notices).

Stopping rule: the learner's one stop rule (:meth:`actowl.engine.learner.Learner.stop_reason`),
the same that ``simulate`` and ``benchmark`` apply: the session is finished when no candidate
is left, or when every remaining candidate's most probable label (an owner or ``shared``) has
probability ≥ ``confidence``.

What is **left to ask** (:meth:`Session.left_to_ask`, the one count every command shows) is what
stands between the session and that stop: nothing once it is finished; otherwise every object
it may still ask about — a candidate, or an object skipped once, which comes back after the
cool-down (``skip_cooldown`` questions) — whose most probable label is below ``confidence``.
So a skip leaves the count as it was (the object is still to be asked), a second skip of the
same object takes it out (it is not asked again), an answer takes its object out, and an undo
puts back what the undone event took out. An answer can also move other objects across
``confidence``, in or out of the count.

Scene edits (an object added, moved or removed, "this is now Jiro's") go through the session
too. An object whose answers went stale (it moved to another area, or too far; or they aged)
is a candidate again, and its question says why: "The red cup moved to the kitchen since
Taro said it was Taro's. Whose is it now?"

An answer that names the owner through a relation nobody has told the robot ("It's my dad's"
in a scene without relations) is logged as not understood and opens a
:class:`Clarification`: "Who is your dad: taro, hanako or jiro?". :meth:`Session.clarify`
reads the reply, logs the relation (a ``relation_set`` event of the store) and reads the
waiting answer again; every later answer of that person uses the relation too.

Several people at once (the HTTP API serves every phone from one session): a clarification
belongs to whoever gave the answer that raised it, the **party** of that answer. That is its
*client* when the caller names one (the page makes one id per tab; ``client=`` here), else its
*responder*. A party has at most one clarification open; its next answer in words closes it
(and may open another), as one person moving on always did, and nobody else's answer, skip
or reply touches it. :meth:`Session.clarification_of` is the party's own question,
:meth:`Session.clarify` answers it. A caller that names neither a client nor a responder
answers the last question opened without a client (:attr:`Session.clarification`): what
``actowl ask``, one person at a terminal, does. :meth:`Session.undo` with a ``responder`` or a
``client`` undoes that one's last answer, skip or owner change not undone yet; without
either, the last one of anybody's. Which events a client made is remembered by the session
(the log names responders, not clients): the last :data:`CLIENT_EVENTS` of each of the last
:data:`CLIENTS` clients, since the session started.

A question back instead of a guess (:mod:`actowl.app.confirm`): an answer understood below the
confirmation threshold ("Es mía" read by the one-name fallback, a name one letter off) is
logged as not understood and opens a :class:`~actowl.app.confirm.Confirmation` for its party,
"So it's Mia's?"; :meth:`Session.confirm` reads the reply ("yes" stores the owner, "no" closes
it and the object is asked again, a reply naming an owner is a new answer). An answer that
defers ("ask Mei") carries the suggested person (:attr:`Outcome.suggest`), and the next
:meth:`Session.question` for that responder is about that object.
"""

from __future__ import annotations

import json
import threading
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from typing import Any

from actowl.app.confirm import Confirmation, confirmation_text, yes_no
from actowl.app.store import (
    AGED,
    IN_EFFECT,
    MOVED,
    UNDO,
    AnswerState,
    Append,
    Event,
    IdempotencyConflict,
    LiveState,
    Store,
    StoreBusy,
    StoreError,
    answer_event,
    logged_relations,
    undoable,
)
from actowl.language.base import UNKNOWN, SceneContext
from actowl.scenes.scene import SHARED, Scene, SceneError, normalise_owner, owner_named

#: Default probability the owner of every owned object must reach before the session stops.
DEFAULT_CONFIDENCE = 0.9
#: Interpretation reasons that mean "I don't know" (logged, the object is skipped).
DONT_KNOW_REASONS = ("unsure",)
#: Clients whose events a session remembers (for :meth:`Session.undo` by client; the least
#: recently active is forgotten first), the events remembered per client, and the
#: clarifications open at most (the oldest is dropped first).
CLIENTS = 1024
CLIENT_EVENTS = 1000
OPEN_CLARIFICATIONS = 1024

#: Whose a clarification is: ``("client", id)`` or ``("responder", name or None)``.
Party = tuple[str, str | None]


def party_of(responder: str | None, client: str | None) -> Party:
    """The party of a request: its client when it names one, else its responder."""
    return ("client", client) if client is not None else ("responder", responder)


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
    kind : str
        The question's kind (docs/kinds.md): ``whose``, or with the settings' ``kinds``
        ``confirm-owner``, ``same-owner`` or ``which-mine`` (replied to with :meth:`Session.reply`).
    objects : tuple of str
        The objects it is about (``object_id`` first).
    owner : str or None
        The owner asked about (which-mine: the person asked); None for whose.
    reference : str or None
        Same-owner's "that one".
    responder : str or None
        Whom to ask (chosen with the question among the people present); None: whoever answers.
    """

    object_id: str
    text: str
    utility: float
    tied: int
    kind: str = "whose"
    objects: tuple[str, ...] = ()
    owner: str | None = None
    reference: str | None = None
    responder: str | None = None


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
    seen_at : str or None
        When the waiting answer was given.
    client : str or None
        The client that gave it, if it named one: the clarification is that client's,
        else the responder's (see the module docstring).
    """

    object_id: str
    text: str
    relation: str
    relative_to: str
    responder: str | None
    answer_text: str
    candidates: tuple[str, ...]
    seen_at: str | None = None
    client: str | None = None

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
    replayed : bool
        The answer was stored before under the same idempotency key (nothing was added).
    confirmation : Confirmation or None
        Set when the owner was understood below the confirmation threshold: nothing was
        stored yet; ask its question ("So it's Mei's?") and pass the reply to
        :meth:`Session.confirm`.
    suggest : str or None
        The owner the person deferred to ("ask Mei"): whom to ask about this object next.
    """

    effect: str
    owner: str
    confidence: float
    reason: str
    event: Event
    clarification: Clarification | None = None
    replayed: bool = False
    confirmation: Confirmation | None = None
    suggest: str | None = None


@dataclass(frozen=True)
class ReplyOutcome:
    """What a reply to a question of another kind did (:meth:`Session.reply`).

    ``effect``: ``tell``, ``skip`` ("I don't know") or ``none`` (not understood); ``reply``
    the structured reply (None: not understood); ``named`` the objects told as the owner's,
    ``denied`` those said not to be; ``event`` the logged ``reply`` event.
    """

    effect: str
    reply: str | list[str] | None
    named: list[str]
    denied: list[str]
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
        self._write = threading.Lock()
        self._waiting: list[_Ticket] = []  # answers waiting for the write lock
        self._waiting_lock = threading.Lock()
        self._asking = threading.Lock()
        self._live: LiveState = store.live(self.clock())
        self._pending: tuple[LiveState, Pending] | None = None
        self._people = threading.Lock()  # guards the two below
        self._clarifications: OrderedDict[Party, Clarification] = OrderedDict()
        self._made: OrderedDict[str, list[int]] = OrderedDict()  # client -> seqs it wrote
        self._confirmations: OrderedDict[Party, Confirmation] = OrderedDict()
        self._suggested: OrderedDict[str, str] = OrderedDict()  # object -> whom to ask next

    # -- state -------------------------------------------------------------------------
    def sync(self) -> bool:
        """Catch up with the store (another process appended, or answers aged); True when
        the state changed. Never waits: while a write is under way the last applied state
        stays (the write brings it up to date)."""
        if not self._write.acquire(blocking=False):
            return False
        try:
            before = self._live
            self._live = self.store.live(self.clock())
            return self._live is not before
        finally:
            self._write.release()

    @property
    def live(self) -> LiveState:
        """The state every read serves (replaced whole by each write)."""
        return self._live

    def current(self) -> LiveState | None:
        """The state to serve now when that needs no work, else None (then :meth:`sync`).

        While a write is under way: the last applied state (as :meth:`sync` gives). Else the
        live state when the file holds no event after it and answers cannot age (no age
        limit); a read of the file's last position is the only work, and never waits."""
        if not self._write.acquire(blocking=False):
            return self._live
        try:
            if self.store.config.max_age_days is not None:
                return None
            live = self._live
            if live is not self.store.latest():  # made whole in the background meanwhile
                return None
            return live if self.store.last_seq() == live.seq else None
        except StoreError:
            return None  # sync() says what is wrong
        finally:
            self._write.release()

    @property
    def _learner(self) -> Any:
        return self._live.learner

    @property
    def answer_states(self) -> list[AnswerState]:
        """Every answer of the log and whether it is still in effect (see :mod:`actowl.app.store`)."""
        return list(self._live.states)

    def stale(self) -> dict[str, AnswerState]:
        """Objects with no answer in effect whose latest answer went stale (moved or aged)."""
        return stale_of(self._live)

    @property
    def learner(self) -> Any:
        return self._live.learner

    @property
    def scene(self) -> Scene:
        return self._live.scene

    @property
    def events(self) -> list[Event]:
        return list(self._live.events)

    @property
    def problems(self) -> list[str]:
        """Events of the log left out of the replay, and why (see :func:`~actowl.app.store.valid_log`)."""
        return list(self._live.problems)

    @property
    def relations(self) -> dict[str, dict[str, str]]:
        """The scene's relations with those told since (:meth:`clarify`)."""
        live = self._live
        return logged_relations(live.scene, live.kept)

    @property
    def clarification(self) -> Clarification | None:
        """The question to ask before the last answer can be read, if any: of the answers
        given without a client, the last one's (what :meth:`clarify` without a responder or
        a client answers)."""
        with self._people:
            return self._find(None, None)

    def clarification_of(
        self, *, responder: str | None = None, client: str | None = None
    ) -> Clarification | None:
        """The clarification open for a party (see the module docstring): the client's (when
        ``client`` is given; asked of ``responder`` when that is given too), else the
        responder's. None when they have none."""
        who = self._responder(responder)
        with self._people:
            return self._own(who, client)

    def _own(self, who: str | None, client: str | None) -> Clarification | None:
        c = self._clarifications.get(party_of(who, client))
        if c is not None and client is not None and who is not None and c.responder != who:
            return None
        return c

    def _find(self, who: str | None, client: str | None) -> Clarification | None:
        """What :meth:`clarify` answers: the party's own; with neither a responder nor a
        client, the last one opened without a client."""
        if who is not None or client is not None:
            return self._own(who, client)
        for party, c in reversed(self._clarifications.items()):
            if party[0] == "responder":
                return c
        return None

    def _open(self, party: Party, clarification: Clarification | None) -> None:
        """Close the party's clarification; open ``clarification`` in its place."""
        with self._people:
            self._clarifications.pop(party, None)
            if clarification is not None:
                self._clarifications[party] = clarification
                while len(self._clarifications) > OPEN_CLARIFICATIONS:
                    self._clarifications.popitem(last=False)

    def _remember(self, client: str | None, event: Event) -> None:
        """Note that ``client`` wrote ``event`` (for :meth:`undo` by client)."""
        if client is None:
            return
        with self._people:
            seqs = self._made.pop(client, [])
            if event.seq not in seqs:
                seqs.append(event.seq)
            self._made[client] = seqs[-CLIENT_EVENTS:]
            while len(self._made) > CLIENTS:
                self._made.popitem(last=False)

    def known_owners(self, live: LiveState | None = None) -> dict[str, str]:
        """Answers so far and the pre-classified shared objects (for question wording), in
        ``live`` (default: the state served now)."""
        learner = (live or self._live).learner
        known = dict.fromkeys(learner.pseudo_shared, SHARED)
        known.update(learner.answers)
        return known

    def ownership(self) -> dict[str, Any]:
        """Object id → :class:`~actowl.engine.learner.Belief`."""
        return self._live.learner.ownership()

    def status(self, live: LiveState | None = None) -> Status:
        """Finished or not, by the learner's stop rule (see the module docstring), in
        ``live`` (default: the state served now)."""
        learner = self._learner if live is None else live.learner
        reason = learner.stop_reason(self.confidence)
        if reason is not None:
            waiting = self._postponed(learner)
            note = f" Skipped and not asked again: {', '.join(waiting)}." if waiting else ""
            if reason == "no-candidates":
                return Status(True, reason, "No object is left to ask about." + note)
            if reason == "singletons":
                level = learner.config.stop_level
                return Status(
                    True,
                    reason,
                    "Every object left to ask about has a conformal owner set of one owner at "
                    f"level {level:g}." + note,
                )
            return Status(
                True,
                reason,
                f"Every object left to ask about is known with probability ≥ {self.confidence:g}."
                + note,
            )
        left = len(self._left(learner))
        return Status(
            False,
            None,
            f"{left} object{'s' if left != 1 else ''} left to ask about (known with probability "
            f"below {self.confidence:g})",
        )

    def left_to_ask(self) -> list[str]:
        """The objects left to ask about, in scene order (see the module docstring): [] once
        :meth:`status` says the session is finished; else every candidate, and every object
        skipped once (asked again after the cool-down), whose most probable label has
        probability below ``confidence``."""
        learner = self._learner
        if learner.stop_reason(self.confidence) is not None:
            return []
        return self._left(learner)

    def _left(self, learner: Any) -> list[str]:
        ids = set(learner.candidates()) | set(_skipped_once(learner))
        return _unsure(learner, ids, self.confidence)

    def _postponed(self, learner: Any) -> list[str]:
        """Objects skipped once, not yet back from the cool-down, below ``confidence``."""
        now = set(learner.candidates())
        waiting = {o for o in _skipped_once(learner) if o not in now}
        return _unsure(learner, waiting, self.confidence)

    def skipped_once(self) -> list[str]:
        """Objects skipped once and not answered since: asked again after the cool-down."""
        return _skipped_once(self._learner)

    def undone(self, event: Event) -> Event | None:
        """The event an ``undo`` event took back (an answer, a skip or an owner change)."""
        target = event.data.get("undoes")
        return next((e for e in self._live.events if e.seq == target), None)

    # -- asking ------------------------------------------------------------------------
    def question(
        self,
        live: LiveState | None = None,
        present: tuple[str, ...] | None = None,
        *,
        responder: str | None = None,
    ) -> Pending | None:
        """The next question, or None when :meth:`status` says the session is finished.

        With ``responder``: an object someone deferred to that person about ("ask Mei") and
        still to ask comes first (:meth:`suggested_for`; its ``utility`` is the selector's
        when it is the selector's pick too, else 0).

        Of ``live`` when given (a state the caller serves), else of the store now (after
        :meth:`sync`). Phrased by the language backend outside the write lock (writes and
        reads go on); worked out once per state: concurrent callers wait for it and share it.
        With the settings' ``kinds`` (other than ``whose`` alone) the question may be of any
        of them, asked of one of ``present`` (default: everyone) chosen with it
        (:meth:`~actowl.engine.learner.Learner.ask_question`).
        """
        if live is None:
            self.sync()
        target = self.suggested_for(self._responder(responder)) if responder else None
        if target is not None:
            best = self.question(live)
            if best is not None and best.object_id == target:
                return best
            current = live if live is not None else self._live
            context = SceneContext(current.scene, self.known_owners(current))
            return Pending(target, self.backend.question(target, context), 0.0, 1)
        with self._asking:  # one thread works out the question of a state; the others reuse it
            if live is None:
                live = self._live
            pending = self._pending
            if pending is not None and pending[0] is live and present is None:
                return pending[1]
            if self.status(live).done:
                return None
            if live.learner.config.kinds != "whose":
                made_kind = self._kind_question(live, present)
                if made_kind is not None and present is None:
                    self._pending = (live, made_kind)
                return made_kind
            q = live.learner.ask()
            if q is None:
                return None
            stale = stale_of(live).get(q.object_id)
            if stale is not None:
                text = reask_text(live.scene, q.object_id, stale)
            else:
                context = SceneContext(live.scene, self.known_owners(live))
                text = self.backend.question(q.object_id, context)
            made = Pending(q.object_id, text, q.utility, q.tied)
            self._pending = (live, made)
            return made

    def _kind_question(self, live: LiveState, present: tuple[str, ...] | None) -> Pending | None:
        """The next question of the settings' kinds, phrased (:mod:`actowl.language.kinds`)."""
        from actowl.language.kinds import phrase

        people = None if present is None else [self._responder(p) or "" for p in present]
        q = live.learner.ask_question(people)
        if q is None:
            return None
        scene = live.scene
        stale = stale_of(live).get(q.objects[0])
        if q.kind == "whose" and stale is not None:
            text = reask_text(scene, q.objects[0], stale)
        elif q.kind == "whose":
            text = self.backend.question(q.objects[0], SceneContext(scene, self.known_owners(live)))
            if q.responder:
                text = f"{q.responder.capitalize()}, {text[:1].lower()}{text[1:]}"
        else:
            assert q.word is not None
            text = phrase(
                q.kind, [describe(scene, o) for o in q.objects], owner=q.word,
                responder=q.responder,
                reference=describe(scene, q.reference) if q.reference else None,
            )  # fmt: skip
        return Pending(q.objects[0], text, q.utility, q.tied, q.kind, q.objects, q.word,
                       q.reference, q.responder)  # fmt: skip

    def _question_text(self, object_id: str) -> str:
        pending = self._pending
        if pending is not None and pending[1].object_id == object_id:
            return pending[1].text
        return ""

    def _commit(self, write: Callable[[], Event]) -> tuple[Event, bool]:
        """Run one store write under the write lock; (event, whether it was a replay)."""
        with self._write:
            before = self.store.live(self.clock())
            event = write()
            self._live = self.store.live(self.clock())
        return event, event.seq <= before.seq

    def _commit_answer(self, item: Append) -> tuple[Event, bool]:
        """Commit an answer, batched with the answers waiting at the same time.

        The answer joins the waiting list, then waits for the write lock; whoever gets it
        first commits every waiting answer in one batch (one model update), and the others
        find theirs done. A batch the store cannot apply is committed one answer at a time,
        so each answer gets its own result (an answer the rules refuse fails alone); a store
        busy with another process's write fails the whole batch at once (one busy wait, not
        one per answer)."""
        ticket = _Ticket(item)
        with self._waiting_lock:
            self._waiting.append(ticket)
        with self._write:
            if not ticket.done:
                with self._waiting_lock:
                    batch, self._waiting = self._waiting, []
                before = self.store.live(self.clock()).seq
                try:
                    results = self.store.append_many([t.item for t in batch])
                except Exception as exc:
                    if len(batch) == 1 or isinstance(exc, StoreBusy):  # no wait per answer
                        results = [exc] * len(batch)
                    else:
                        results = [self._one(t.item) for t in batch]
                self._live = self.store.live(self.clock())
                for t, r in zip(batch, results, strict=True):
                    t.result, t.done = r, True
                    t.replayed = isinstance(r, Event) and r.seq <= before
        if isinstance(ticket.result, Exception):
            raise ticket.result
        assert isinstance(ticket.result, Event)
        return ticket.result, ticket.replayed

    def _one(self, item: Append) -> Event | Exception:
        try:
            return self.store.append_many([item])[0]
        except Exception as exc:  # handed to the answer's own caller, which raises it
            return exc

    def _replayed(self, key: str | None, request: str) -> Outcome | None:
        """The outcome stored under ``key`` for this request (None: a new key)."""
        if key is None:
            return None
        found = self.store.committed_replay(key)  # never waits for a write under way
        if found is None:
            return None
        stored, event = found
        if stored != request:
            raise IdempotencyConflict(
                f"Idempotency-Key {key!r} was used for another request (event {event.seq})"
            )
        return _outcome(event, replayed=True)

    def answer(
        self,
        object_id: str,
        text: str,
        responder: str | None,
        seen_at: str | datetime | None = None,
        *,
        idempotency_key: str | None = None,
        client: str | None = None,
    ) -> Outcome:
        """Understand a free-text answer about ``object_id``, log it and update the learner.

        With ``idempotency_key``, an answer already stored under that key is not stored
        again (and not interpreted again): its outcome comes back with ``replayed``.
        ``client`` names the caller (see the module docstring): the answer closes that
        client's clarification (without one, the responder's) and may open another.

        Raises
        ------
        SceneError
            For an unknown object or a responder who is not an owner of the scene.
        IdempotencyConflict
            For a key already used for another request.
        """
        self.sync()
        scene = self.scene
        scene.index_of(object_id)
        who = self._responder(responder)
        request = json.dumps(["text", object_id, text, who])
        replay = self._replayed(idempotency_key, request)
        if replay is not None:
            return replay
        question = self._question_text(object_id)
        groups: dict[str, Any] = {"groups": tuple(scene.group_labels)} if scene.group_labels else {}
        if scene.aliases:
            groups["aliases"] = scene.aliases
        result = self.backend.understand(
            question, text, who, scene.owners, self.relations, **groups
        )
        party = party_of(who, client)
        self._open(party, None)
        self._open_confirmation(party, None)
        doubtful = result.owner != UNKNOWN and bool(getattr(result, "confirm", False))
        if result.owner == UNKNOWN:
            effect = "skip" if result.reason in DONT_KNOW_REASONS else "none"
        else:
            effect = "none" if doubtful else "tell"
        reason = f"to confirm: {result.owner}: {result.reason}" if doubtful else result.reason
        event, replayed = self._commit_answer(
            answer_event(
                object_id,
                text=text,
                responder=who,
                owner=UNKNOWN if doubtful else result.owner,
                confidence=result.confidence,
                effect=effect,
                question=question,
                reason=reason,
                seen_at=seen_at,
                idempotency=_key(idempotency_key, request),
            )
        )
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
                client,
            )
            self._open(party, clarification)
        confirmation = None
        if doubtful and not replayed:
            confirmation = Confirmation(
                object_id, result.owner, float(result.confidence),
                confirmation_text(result.owner, who), who, text, event.seen, client,
                result.reason,
            )  # fmt: skip
            self._open_confirmation(party, confirmation)
        suggest = getattr(result, "suggest", None)
        with self._people:
            if suggest is not None and suggest != who:
                self._suggested.pop(object_id, None)
                self._suggested[object_id] = suggest
                while len(self._suggested) > OPEN_CLARIFICATIONS:
                    self._suggested.popitem(last=False)
            elif effect == "tell" or self._suggested.get(object_id) == who:
                self._suggested.pop(object_id, None)  # answered, or by the one suggested
        if not replayed:
            self._remember(client, event)
        return replace(
            _outcome(event, replayed),
            clarification=clarification,
            confirmation=confirmation,
            suggest=suggest,
        )

    # -- confirmation ("So it's Mei's?") ---------------------------------------------------
    def confirmation_of(
        self, *, responder: str | None = None, client: str | None = None
    ) -> Confirmation | None:
        """The confirmation open for a party: the client's when ``client`` is given, else the
        responder's; with neither, the last one opened without a client."""
        who = self._responder(responder)
        with self._people:
            return self._find_confirmation(who, client)

    def _find_confirmation(self, who: str | None, client: str | None) -> Confirmation | None:
        if who is not None or client is not None:
            c = self._confirmations.get(party_of(who, client))
            if c is not None and client is not None and who is not None and c.responder != who:
                return None
            return c
        for party, c in reversed(self._confirmations.items()):
            if party[0] == "responder":
                return c
        return None

    def _open_confirmation(self, party: Party, confirmation: Confirmation | None) -> None:
        with self._people:
            self._confirmations.pop(party, None)
            if confirmation is not None:
                self._confirmations[party] = confirmation
                while len(self._confirmations) > OPEN_CLARIFICATIONS:
                    self._confirmations.popitem(last=False)

    def confirm(
        self, reply: str, *, responder: str | None = None, client: str | None = None
    ) -> Outcome | None:
        """Read the reply to the caller's confirmation ("So it's Mei's?").

        "yes" stores the owner (an answer event with the waiting answer's words, effect
        ``tell``); "no" closes it, nothing is stored, and None is returned (the object is
        asked again); any other reply is read as a new answer about the object by the same
        person (it may open another confirmation).

        Raises
        ------
        ValueError
            When the caller has no confirmation open.
        """
        who = self._responder(responder)
        with self._people:
            c = self._find_confirmation(who, client)
            party = party_of(c.responder, c.client) if c is not None else None
            if c is None or party is None or self._confirmations.get(party) is not c:
                raise ValueError("no confirmation is open: there is nothing to answer")
            del self._confirmations[party]
        said = yes_no(reply)
        if said is None:
            return self.answer(c.object_id, reply, c.responder, seen_at=c.seen_at, client=c.client)
        if not said:
            return None
        event, replayed = self._commit_answer(
            answer_event(
                c.object_id,
                text=c.answer_text,
                responder=c.responder,
                owner=c.owner,
                confidence=c.confidence,
                effect="tell",
                question=c.text,
                reason=f"confirmed: {c.reason}",
                seen_at=c.seen_at,
            )
        )
        if not replayed:
            self._remember(c.client, event)
        return _outcome(event, replayed)

    def suggested_for(self, responder: str | None) -> str | None:
        """The object someone deferred to ``responder`` about ("ask Mei"), still to ask."""
        if responder is None:
            return None
        with self._people:
            objects = [o for o, who in self._suggested.items() if who == responder]
        if not objects:
            return None
        left = set(self.left_to_ask())
        return next((o for o in reversed(objects) if o in left), None)

    def tell_profile(
        self, text: str, seen_at: str | datetime | None = None
    ) -> tuple[str, dict[str, Any], Event] | None:
        """Log a profile statement ("Taro is a student", "Jiro is a child", "Hanako likes
        cooking": :func:`~actowl.language.profiles.parse_statement`) with the owner prior it
        gives; (owner, fields, event), or None when ``text`` is no such statement.

        Raises
        ------
        SceneError
            When the statement's fields are no valid profile.
        """
        from actowl.language.profiles import parse_statement

        self.sync()
        found = parse_statement(text, self.scene)
        if found is None:
            return None
        who, fields = found
        event, _ = self._commit(
            lambda: self.store.record_profile(who, fields, self.backend, seen_at=seen_at)
        )
        return who, fields, event

    def clarify(
        self, text: str, *, responder: str | None = None, client: str | None = None
    ) -> Outcome | None:
        """Read the reply to the caller's clarification; None when it names none of the
        candidates.

        The caller's is the client's (asked of ``responder`` when that is given too), else
        the responder's (:meth:`clarification_of`); with neither, the last one opened without
        a client (:attr:`clarification`). A reply naming one candidate ("Taro", "it's taro",
        an alias) logs the relation for the person it is relative to and reads the waiting
        answer again with it, for the same party (that answer's :class:`Outcome` is
        returned). Otherwise nothing is logged and the clarification stays open.

        Raises
        ------
        ValueError
            When the caller has no clarification open.
        """
        who = self._responder(responder)
        with self._people:
            c = self._find(who, client)
        if c is None:
            raise ValueError("no clarification is open: there is nothing to answer")
        scene = self.scene
        extra: dict[str, Any] = {"aliases": scene.aliases} if scene.aliases else {}
        got = self.backend.understand(c.text, text, None, list(c.candidates), {}, **extra)
        if got.owner not in c.candidates:
            return None
        party = party_of(c.responder, c.client)
        with self._people:
            if self._clarifications.get(party) is not c:  # answered or closed meanwhile
                raise ValueError("no clarification is open: there is nothing to answer")
            del self._clarifications[party]
        try:
            self._commit(lambda: self.store.record_relation(c.relative_to, c.relation, got.owner))
        except BaseException:
            with self._people:  # not logged: still open
                self._clarifications.setdefault(party, c)
            raise
        return self.answer(
            c.object_id, c.answer_text, c.responder, seen_at=c.seen_at, client=c.client
        )

    def answer_structured(
        self,
        object_id: str,
        owner: str,
        responder: str | None = None,
        seen_at: str | datetime | None = None,
        *,
        idempotency_key: str | None = None,
        client: str | None = None,
    ) -> Outcome:
        """Log a structured answer (an owner's name or ``shared``); ``client`` names the
        caller (see the module docstring; a structured answer leaves clarifications open)."""
        self.sync()
        self.scene.index_of(object_id)
        who = self._responder(responder) if responder is not None else None
        word = normalise_owner(self.scene, owner)
        request = json.dumps(["answer", object_id, word, who])
        replay = self._replayed(idempotency_key, request)
        if replay is not None:
            return replay
        event, replayed = self._commit_answer(
            answer_event(
                object_id,
                text=owner,
                responder=who,
                owner=word,
                confidence=1.0,
                effect="tell",
                question=self._question_text(object_id),
                reason="structured",
                seen_at=seen_at,
                idempotency=_key(idempotency_key, request),
            )
        )
        if not replayed:
            self._remember(client, event)
        return _outcome(event, replayed)

    def skip(self, object_id: str, *, client: str | None = None) -> Event:
        """Skip the object without an answer (logged; it is not asked again).

        It closes the clarification of ``client``; without a client, those opened without
        one about the skipped object (the waiting answer is dropped with its question)."""
        self.scene.index_of(object_id)
        with self._people:
            for party, c in list(self._clarifications.items()):
                if (
                    (party == ("client", client))
                    if client is not None
                    else (party[0] == "responder" and c.object_id == object_id)
                ):
                    del self._clarifications[party]
        question = self._question_text(object_id)
        event = self._commit(lambda: self.store.record_skip(object_id, question))[0]
        self._remember(client, event)
        return event

    def undo(self, *, responder: str | None = None, client: str | None = None) -> Event | None:
        """Undo an answer, skip or owner change (logged as an ``undo`` event); None if there
        is nothing to undo.

        With ``responder`` or ``client`` (or both), the last one still undoable that this
        responder gave, or this client wrote through the session (see the module docstring;
        a skip names no responder); without either, the last one of the log, whoever gave it.
        """
        who = self._responder(responder)
        with self._write:
            if who is None and client is None:
                event = self.store.record_undo()
            else:
                live = self.store.live(self.clock())
                with self._people:
                    made = None if client is None else set(self._made.get(client, ()))

                def mine(e: Event) -> bool:
                    return (made is None or e.seq in made) and (
                        who is None or e.data.get("responder") == who
                    )

                target = undoable([e for e in live.kept if e.kind == UNDO or mine(e)])
                event = None
                if target is not None:
                    event = self.store.append(UNDO, target.object_id, {"undoes": target.seq})
            self._live = self.store.live(self.clock())
        return event

    # -- scene edits -----------------------------------------------------------------------
    def add_object(self, obj: Mapping[str, Any], seen_at: str | datetime | None = None) -> Event:
        """Log a new object (scene-file form); it becomes a candidate.

        A class the stored priors do not know is classified by the language backend now
        (Prompt 1, outside the write lock) and its P(owned) is logged with the event.
        """
        self.sync()
        cls = obj.get("class")
        p_owned = None
        if isinstance(cls, str) and cls.strip() and cls not in self.store.config.priors:
            p_owned = float(self.backend.classify([cls], self.scene.environment).get(cls, 1.0))
        return self._commit(lambda: self.store.add_object(obj, p_owned=p_owned, seen_at=seen_at))[0]

    def move_object(
        self,
        object_id: str,
        x: float,
        y: float,
        area: str | None = None,
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log a move (its answers go stale when it changed area or moved far)."""
        return self._commit(lambda: self.store.move_object(object_id, x, y, area, seen_at=seen_at))[
            0
        ]

    def remove_object(self, object_id: str, seen_at: str | datetime | None = None) -> Event:
        """Log that an object is gone (out of the questions, the table and resolve)."""
        return self._commit(lambda: self.store.remove_object(object_id, seen_at=seen_at))[0]

    def record_use(self, object_id: str, user: str, seen_at: str | datetime | None = None) -> Event:
        """Log that ``user`` was seen using the object."""
        return self._commit(lambda: self.store.record_use(object_id, user, seen_at=seen_at))[0]

    def change_owner(
        self,
        object_id: str,
        owner: str,
        responder: str | None = None,
        text: str = "",
        seen_at: str | datetime | None = None,
        *,
        client: str | None = None,
    ) -> Event:
        """Log "this is now Jiro's": it supersedes every earlier answer about the object.
        ``client`` names the caller (its :meth:`undo` can take it back)."""
        who = self._responder(responder)
        event = self._commit(
            lambda: self.store.change_owner(object_id, owner, who, text=text, seen_at=seen_at)
        )[0]
        self._remember(client, event)
        return event

    # -- replies to questions of other kinds (docs/kinds.md) ----------------------------
    def reply(
        self,
        kind: str,
        objects: list[str],
        *,
        owner: str,
        responder: str | None,
        reply: str | list[str] | None = None,
        text: str | None = None,
        reference: str | None = None,
        seen_at: str | datetime | None = None,
        client: str | None = None,
    ) -> ReplyOutcome:
        """Log the reply to a question of ``kind`` (confirm-owner, same-owner, which-mine)
        and update the learner: structured (``reply``: yes/no, same/different, the list of
        the objects that are ``owner``'s, or ``unknown``) or free text (``text``, read by
        :func:`actowl.language.kinds.understand`; not understood: logged, nothing learned).
        A "no" is a denial; a "yes" an answer; a which-mine reply both (one model update).
        ``client`` names the caller (its :meth:`undo` can take the reply back).

        Raises
        ------
        SceneError
            For an unknown object, owner or responder, or a reply that does not fit the kind.
        """
        from actowl.app.events import REPLY_KINDS, reply_event
        from actowl.language.kinds import understand

        self.sync()
        scene = self.scene
        if kind not in REPLY_KINDS:
            raise SceneError([f"kind: {kind!r} is not one of {', '.join(REPLY_KINDS)}"])
        for o in [*objects, *([reference] if reference else [])]:
            scene.index_of(o)
        who = self._responder(responder)
        word = normalise_owner(scene, owner)
        if (reply is None) == (text is None or not text.strip()):
            raise SceneError(["reply: give 'reply' (structured) or 'text'"])
        confidence, reason = 1.0, "structured"
        if text is not None and reply is None:
            got = understand(kind, text, [(o, describe(scene, o)) for o in objects])
            if got is not None:
                reply, confidence, reason = got.reply, got.confidence, got.reason
            else:
                confidence, reason = 0.0, "not understood"
        pending = self._pending
        question = pending[1].text if pending is not None and pending[1].objects == tuple(
            objects) else ""  # fmt: skip
        try:
            item = reply_event(
                kind, objects, owner=word, responder=who, reply=reply, reference=reference,
                text=text if text is not None else "", question=question,
                confidence=confidence, seen_at=seen_at,
            )  # fmt: skip
        except ValueError as exc:
            raise SceneError([str(exc)]) from None
        event = self._commit(
            lambda: self.store.append(item.kind, item.object_id, item.data, item.seen_at)
        )[0]
        self._remember(client, event)
        d = event.data
        return ReplyOutcome(str(d["effect"]), d["reply"], list(d["named"]), list(d["denied"]),
                            float(d["confidence"]), reason, event)  # fmt: skip

    def _responder(self, responder: str | None) -> str | None:
        """The owner ``responder`` names (:func:`~actowl.scenes.scene.owner_named`: any case,
        an alias), as every command reads a person's name."""
        if responder is None:
            return None
        who = owner_named(self.scene, responder)
        if who is None:
            raise SceneError([f"responder: {responder!r} is not in owners"])
        return who


@dataclass
class _Ticket:
    """An answer waiting to be committed, and then its result."""

    item: Append
    done: bool = False
    result: Event | Exception | None = None
    replayed: bool = False


def _unsure(learner: Any, ids: set[str], confidence: float) -> list[str]:
    """Those of ``ids`` whose most probable label is below ``confidence``, in scene order
    (the top probability the stop rule reads, :meth:`Learner.least_confidence`)."""
    if not ids:
        return []
    top = learner.owner_probabilities().max(axis=1)
    return [o for n, o in enumerate(learner.scene.object_ids) if o in ids and top[n] < confidence]


def _skipped_once(learner: Any) -> list[str]:
    """Objects skipped once and not answered since: the learner asks them again after its
    cool-down (:meth:`~actowl.engine.learner.Learner.candidates`), in scene order."""
    record = learner.record
    ids = learner.scene.object_ids
    return [
        ids[n]
        for n in sorted(record.skipped)
        if record.skips.get(n, 0) <= 1
        and n not in record.history
        and (n not in record.pseudo or n in record.soft)
    ]


def stale_of(live: LiveState) -> dict[str, AnswerState]:
    """Objects of ``live``'s scene with no answer in effect whose latest answer went stale
    (moved or aged), with that answer."""
    ids = set(live.scene.object_ids)
    latest: dict[str, AnswerState] = {}
    current: set[str] = set()
    for st in live.states:
        if st.object_id not in ids:
            continue
        if st.status == IN_EFFECT:
            current.add(st.object_id)
        elif st.status in (MOVED, AGED):
            latest[st.object_id] = st
    return {o: st for o, st in latest.items() if o not in current}


def _key(key: str | None, request: str) -> Any:
    if key is None:
        return None
    return (key, request, lambda e: {k: e.data.get(k) for k in ("effect", "owner", "confidence")})


def _outcome(event: Event, replayed: bool = False) -> Outcome:
    d = event.data
    return Outcome(
        str(d["effect"]),
        str(d["owner"]),
        float(d["confidence"]),
        str(d.get("reason", "")),
        event,
        replayed=replayed,
    )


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

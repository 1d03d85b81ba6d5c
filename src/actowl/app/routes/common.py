# The request bodies are made per store (api_models), so mypy sees their classes as
# variables, not types.
# mypy: disable-error-code="valid-type,attr-defined,typeddict-item"
"""What every router of the API shares (:class:`Api`), and the pieces of its schema.

:class:`Api` holds the session, the read-outs of its states (:class:`Readouts`), the request
models made for the store (:func:`actowl.app.routes.models.api_models`) and the token; each
router (:mod:`actowl.app.routes`) is made with it, and :func:`actowl.app.server.create_app`
keeps it as ``app.state.api``. Every name here is importable from :mod:`actowl.app.server`
too.
"""

import re
import threading
from collections.abc import Callable
from datetime import datetime
from types import SimpleNamespace
from typing import Annotated, Any

from fastapi import Header
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import Response
from pydantic import BaseModel, BeforeValidator, Field, TypeAdapter, WithJsonSchema

from actowl.app.events import last_seen
from actowl.app.session import Session
from actowl.app.status import map_layer
from actowl.app.store import (
    MAX_TEXT,
    IdempotencyConflict,
    StoreBusy,
    StoreError,
    StoreFull,
    StoreUnavailable,
    ownership_json,
)
from actowl.scenes.scene import SceneError

SEEN_AT = "When it happened (ISO 8601; default: now). The age limit counts from it."


class ApiError(Exception):
    """An error reply: status, one-line message and headers."""

    def __init__(self, status: int, message: str, headers: dict[str, str] | None = None):
        super().__init__(message)
        self.status = status
        self.message = message
        self.headers = headers or {}


#: Seconds a client is asked to wait (``Retry-After``) when the store was busy with another
#: process's write for longer than the server waits (``actowl.app.store.SERVE_BUSY_TIMEOUT``).
RETRY_AFTER = 1


#: Longest id, name or class the API takes, and longest text.
MAX_NAME = 200
NOT_BLANK = r"\S"
Name = Annotated[str, Field(min_length=1, max_length=MAX_NAME, pattern=NOT_BLANK)]
Words = Annotated[str, Field(min_length=1, max_length=MAX_TEXT, pattern=NOT_BLANK)]

#: Largest request body, in bytes. Every body the schema allows is smaller (the longest, an
#: instruction with 20 clarification answers of 2000 characters each, is about 500 kB with
#: every character written as an escaped surrogate pair), and a larger one is refused with 413: on its ``Content-Length``
#: before a byte of it is read, or once the bytes of a body without one pass the limit. Before
#: the limit, ten 50 MB answers took the server to 1.2 GB.
MAX_BODY = 1 << 20


class ErrorOut(BaseModel):
    """Every error reply."""

    error: str = Field(..., description="What is wrong, in one line.")


_RFC3339 = re.compile(r"\d{4}-\d{2}-\d{2}[Tt ]\d{2}:\d{2}:\d{2}(\.\d+)?([Zz]|[+-]\d{2}:\d{2})")


def _rfc3339(value: Any) -> Any:
    if not isinstance(value, str) or not _RFC3339.fullmatch(value):
        raise ValueError("must be an RFC 3339 time, e.g. 2025-03-01T09:30:00Z")
    return value


#: When something happened: RFC 3339 text only (no bare numbers, no date without a time).
SeenAt = Annotated[
    datetime,
    BeforeValidator(_rfc3339),
    WithJsonSchema({"type": "string", "format": "date-time", "description": SEEN_AT}),
]


def error_replies(*codes: int) -> dict[int | str, dict[str, Any]]:
    text = {
        400: "No Host header",
        401: "Missing or wrong token",
        403: "A write from another site (its Origin or Sec-Fetch-Site is not this server)",
        404: "Unknown object",
        408: "The request's body came slower than the server waits for",
        409: "A conflict: the id is in use, nothing to undo, or an Idempotency-Key reused",
        413: f"The body is larger than {MAX_BODY} bytes",
        415: "The body is not sent as Content-Type: application/json",
        421: "The Host header is not one this server answers to",
        422: "A bad body or value (or a field the body does not have)",
        503: "The store is busy, read-only or damaged, or too many connections are open",
        507: "The disk cannot take the write (full, a file-size limit, an I/O error): not kept",
    }
    replies: dict[int | str, dict[str, Any]] = {
        c: {"model": ErrorOut, "description": text[c]} for c in (400, 401, 421, 503, 507, *codes)
    }
    replies[503]["headers"] = {
        "Retry-After": {
            "description": "Seconds to wait before trying again (when the store was busy)",
            "schema": {"type": "integer", "minimum": 1},
        }
    }
    return replies


#: What every write with a body can get besides its own statuses (POST, PATCH).
BODY_WRITE = (403, 408, 413, 415, 422)


_REPLY: TypeAdapter[dict[str, Any]] = TypeAdapter(dict[str, Any])


def json_bytes(data: dict[str, Any]) -> bytes:
    """The reply's JSON text, as FastAPI renders a ``dict`` reply (the same serialiser)."""
    return _REPLY.dump_json(data)


class JSONText(Response):
    """A reply whose JSON text is already made (:func:`json_bytes`)."""

    media_type = "application/json"


class Readouts:
    """The read-outs of the applied states, each worked out once.

    :meth:`get` returns the read-out ``kind`` of ``state`` (any object that stands for one
    applied state: the session's :class:`~actowl.app.store.LiveState`): the first caller
    computes it, callers at the same time wait for that computation and share it, later
    callers get the kept value. :meth:`peek` returns it only when it is already there. The
    last :data:`KEEP` states are kept (a reader still on the previous state does not evict
    the current one).
    """

    KEEP = 2

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._states: dict[int, tuple[Any, dict[str, Any], dict[str, threading.Lock]]] = {}

    def _entry(self, state: Any) -> tuple[Any, dict[str, Any], dict[str, threading.Lock]]:
        entry = self._states.get(id(state))
        if entry is None or entry[0] is not state:
            entry = (state, {}, {})
            self._states[id(state)] = entry
            while len(self._states) > self.KEEP:
                del self._states[next(iter(self._states))]
        return entry

    def peek(self, state: Any, kind: str) -> Any:
        entry = self._states.get(id(state))
        if entry is None or entry[0] is not state:
            return None
        return entry[1].get(kind)

    def get(self, state: Any, kind: str, compute: Callable[[], Any]) -> Any:
        with self._lock:
            _, done, busy = self._entry(state)
            if kind in done:
                return done[kind]
            lock = busy.setdefault(kind, threading.Lock())
        with lock:
            with self._lock:
                if kind in done:
                    return done[kind]
            value = compute()
            with self._lock:
                done[kind] = value
            return value


#: The ``X-Actowl-Client`` header: which client (a phone, a tab of the page) sends a write. A
#: clarification belongs to the client whose answer raised it, and ``POST /api/undo`` undoes
#: the client's own last answer (:mod:`actowl.app.session`, "Several people at once").
CLIENT_HEADER = "X-Actowl-Client"
Client = Annotated[
    str | None,
    Header(
        alias=CLIENT_HEADER,
        min_length=1,
        max_length=MAX_NAME,
        pattern=r"^[\x21-\x7e]+$",
        description="Who sends it: an id the client makes once (the page: one per tab). "
        "Clarifications and undo are then this client's own.",
    ),
]


def ownership_of(live: Any) -> dict[str, Any]:
    """The ownership table of a state (``actowl ownership --json``, with the scene's name and
    :func:`rebuilding`)."""
    data = ownership_json(live.learner)
    data["scene"] = live.scene.name
    data["rebuilding"] = rebuilding(live)
    layer = map_layer(live.scene, last_seen(live.kept))
    for row in data["objects"]:
        row.update(layer[row["id"]])
    return data


def rebuilding(live: Any) -> bool:
    """Whether the state is provisional: the store is rebuilding its learner from the log
    after an edit that rewrote the past, and serves a stand-in with the same answers in
    effect (:attr:`~actowl.app.store.LiveState.pending`; the probabilities move a little
    when the rebuild is swapped in)."""
    return live.pending is not None


class Api:
    """What the routers share: the session, the read-outs of its states, the request models
    made for the store, and the token (None without one).

    Reads serve the state the session serves now (:attr:`Session.live`) without a lock; each
    read-out of a state is worked out once (:meth:`readout`) and, for the replies of reads,
    kept as its JSON text (:meth:`served`)."""

    def __init__(self, session: Session, models: SimpleNamespace, token: str | None):
        self.session = session
        self.models = models
        self.token = token
        self.readouts = Readouts()

    def guarded(self, func: Callable[[], Any], *, edit: bool = False) -> Any:
        """Run ``func`` with the store's errors as replies (reads: no lock, no wait)."""
        try:
            return func()
        except StoreBusy as exc:  # waited a short while only: the client may try again
            raise ApiError(503, str(exc), {"Retry-After": str(RETRY_AFTER)}) from None
        except StoreFull as exc:  # the cause in the reply; the write was not kept
            raise ApiError(507, str(exc)) from None
        except StoreUnavailable as exc:
            raise ApiError(503, str(exc)) from None
        except IdempotencyConflict as exc:
            raise ApiError(409, str(exc)) from None
        except SceneError as exc:
            raise ApiError(422, "; ".join(exc.problems)) from None
        except StoreError as exc:
            raise ApiError(422 if edit else 503, str(exc)) from None

    def read(self, func: Callable[[], Any]) -> Any:
        """``func`` on the store as it is now (:meth:`Session.sync` first), guarded."""

        def run() -> Any:
            self.session.sync()
            return func()

        return self.guarded(run)

    def readout(self, kind: str, compute: Callable[[Any], Any]) -> Any:
        """Read-out ``kind`` of the state served now (worked out once per state)."""
        live = self.session.live
        return self.readouts.get(live, kind, lambda: compute(live))

    async def served(self, kind: str, compute: Callable[[Any], Any]) -> Response:
        """The JSON reply of read-out ``kind``: from the kept text when the state served now
        has it (on the event loop), else worked out in a worker thread."""
        session, readout = self.session, self.readout
        live = session.current()
        if live is not None:
            text = self.readouts.peek(live, kind + ".json")
            if text is not None:
                return JSONText(text)

        def work() -> Response:
            def run() -> Any:
                session.sync()
                return JSONText(
                    readout(kind + ".json", lambda _: json_bytes(readout(kind, compute)))
                )

            return self.guarded(run)

        return await run_in_threadpool(work)

    def check_object(self, object_id: str) -> None:
        session = self.session
        if object_id not in session.scene.object_ids:
            raise ApiError(404, f"unknown object {object_id!r}")

    def check_person(self, who: str | None, field: str) -> None:
        session = self.session
        if who is not None and who not in session.scene.owners:
            owners = ", ".join(session.scene.owners)
            raise ApiError(422, f"{field}: {who!r} is not an owner ({owners})")

    def question_of(self, live: Any, present: tuple[str, ...] | None = None) -> dict[str, Any]:
        """The next question of the state ``live`` (the reply of ``GET /api/question``),
        asked of one of ``present`` (default: everyone) with the settings' ``kinds``."""
        q = self.session.question(live, present)
        status = self.session.status(live)
        if q is None:
            return {"object": None, "text": None, "done": True, "reason": status.reason,
                    "message": status.message, "rebuilding": rebuilding(live)}  # fmt: skip
        return {"object": q.object_id, "text": q.text, "utility": round(q.utility, 6),
                "tied": q.tied, "done": False, "reason": None, "message": status.message,
                "kind": q.kind, "objects": list(q.objects) or [q.object_id], "owner": q.owner,
                "reference": q.reference, "responder": q.responder,
                "rebuilding": rebuilding(live)}  # fmt: skip

    def ownership_data(self) -> dict[str, Any]:
        return self.readout("ownership", ownership_of)

    def question_data(self) -> dict[str, Any]:
        return self.readout("question", self.question_of)

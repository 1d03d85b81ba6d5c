# The request bodies are made per store (api_models: the scene's owners, areas and bounds
# are in the schema), so mypy sees their classes as variables, not types.
# mypy: disable-error-code="valid-type,attr-defined,typeddict-item"
"""The HTTP API and the map page over a store (``actowl serve``).

Endpoints (JSON; errors are ``{"error": message}`` with the status):

=======  ==================  ==========================================================
GET      /api/scene          the current scene, and the colour of every owner
GET      /api/question       the next question, or ``done`` with the reason
POST     /api/answer         ``{object, text, responder}`` or ``{object, answer}``
POST     /api/clarify        ``{text}``: the reply to the question an answer raised
POST     /api/skip           ``{object}``
POST     /api/undo           undo the last answer or skip
GET      /api/ownership      every object's owner probabilities
POST     /api/resolve        ``{speaker, text, answers?}`` → the object an instruction means
GET      /api/log            the answer log (every event)
GET      /api/answers        every answer and whether it is still in effect (or stale, why)
POST     /api/objects        a new object (scene-file form, optional ``seen_at``)
PATCH    /api/objects/{id}   it moved: ``{x, y, area?, seen_at?}``
DELETE   /api/objects/{id}   it is gone
POST     /api/objects/{id}/owner  "this is now Jiro's": ``{owner, responder?, seen_at?}``
GET      /                   the map page (``static/``; no build step, nothing fetched)
GET      /openapi.json       the OpenAPI schema
GET      /docs               an offline endpoint list made from the schema
=======  ==================  ==========================================================

FastAPI's own ``/docs`` and ``/redoc`` pages load their scripts from a CDN, so they are
turned off; ``/docs`` here is a self-contained page generated from ``/openapi.json``.

Status codes (each declared in the schema where it can occur): 400 no Host header, 401 a
missing or wrong token, 403 a write from another site (``Origin`` or ``Sec-Fetch-Site``), 404
unknown object, 408 a request body slower than :data:`READ_TIMEOUT`, 409 an object id already
in use, nothing to undo, the last object, or an Idempotency-Key reused for another body, 413 a
body over :data:`MAX_BODY`, 415 a write without ``Content-Type: application/json``, 421 a Host
this server does not answer to, 422 a bad answer or edit (an owner not in the scene, an
unknown responder or area, a position off the map, a malformed body, a field the body does
not have), 503 the store is busy, read-only or damaged, or too many connections are open,
507 the disk cannot take a write (full, a file-size limit, an I/O error: the reply names the
cause; that write is not kept, every one acknowledged before it is).

Writes are guarded against other web pages (:class:`HostAndToken`): a POST or PATCH needs
``Content-Type: application/json``, which a page of another site cannot send without the
browser asking first (a CORS preflight, never granted here), and a write whose ``Origin`` is
not this server or whose ``Sec-Fetch-Site`` is not ``same-origin`` is refused. The
connections are guarded against slow clients (:func:`serve_config`): at most
:data:`MAX_CONNECTIONS` open, and each must send its request within :data:`READ_TIMEOUT`.

Reads serve the last applied state without waiting for a lock; writes go one at a time
through the session (see :mod:`actowl.app.session`). Each read-out of a state (the ownership
table, the next question, the answers, the scene, the log) is worked out once, by the first
request that needs it, and kept as the JSON text of the reply (:class:`Readouts`): a read of
a state already worked out is answered from that text on the event loop, without a worker
thread, so reads never queue behind writes waiting for their turn. The request models are
made per store (:func:`api_models`), so the schema names the scene's owners, areas and map
bounds.

With a token every request must carry it, as ``Authorization: Bearer T`` or ``?token=T``.
"""

import asyncio
import hmac
import html
import logging
import re
import socket
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from datetime import datetime
from importlib import resources
from pathlib import Path
from types import SimpleNamespace
from typing import Annotated, Any, Literal
from urllib.parse import quote, urlsplit

from fastapi import FastAPI, Header, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, Response
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    TypeAdapter,
    WithJsonSchema,
    model_validator,
)
from starlette.datastructures import Headers, QueryParams
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import Match
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from actowl.app.mapplot import label_layout, map_svg, owner_colors
from actowl.app.resolve import DEFAULT_THRESHOLD, clarify, resolve_instruction
from actowl.app.session import DEFAULT_CONFIDENCE, Session, stale_of
from actowl.app.store import (
    MAX_TEXT,
    IdempotencyConflict,
    Store,
    StoreBusy,
    StoreError,
    StoreFull,
    StoreUnavailable,
    ownership_json,
    with_logged_relations,
)
from actowl.scenes.scene import COLORS, SHAPES, SIZES, Scene, SceneError

SEEN_AT = "When it happened (ISO 8601; default: now). The age limit counts from it."


class ApiError(Exception):
    """An error reply: status and one-line message."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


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
#: Seconds a connection has to send a request's line and headers (from when it opened, or
#: from the end of its previous reply) and, once they are in, the request's body. Any client
#: sends them at once; one that trickles them is cut off (a body: 408) instead of holding its
#: connection, and with it a file descriptor, for ever.
READ_TIMEOUT = 10.0
#: Open connections at most. One more is answered 503 and closed at once, so slow or idle
#: clients cannot take every file descriptor of the process (at 1024 of them, before this, the
#: server stopped answering anyone and wrote a traceback per refused accept to stderr). It is
#: lowered to what the process's file limit leaves after :data:`FD_RESERVE`.
MAX_CONNECTIONS = 256
#: Refused connections (over :data:`MAX_CONNECTIONS`) kept open at most, each for at most a
#: second so that its client reads the 503 before the connection goes; any more are closed at
#: once. Their file descriptors come out of :data:`FD_RESERVE`.
LINGER = 16
#: Connections taken from the kernel's queue at a time (uvicorn's ``backlog``, also the
#: length of that queue, Linux's old default). The event loop accepts up to this many before
#: any of them is looked at, so they need file descriptors beyond the open ones.
ACCEPT_BURST = 128
#: File descriptors kept for everything but open connections: two bursts of accepts (a second
#: can come before the first is looked at), the refused connections that linger, and 32 for
#: the rest (the store's files: database, WAL and shared
#: memory of two connections; the event loop, the standard streams; a served process uses 12).
FD_RESERVE = 32 + LINGER + 2 * ACCEPT_BURST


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


def _one_of(*names: str) -> Any:
    """``Literal[names]``, or ``NoneType`` (only null allowed) for no names (a scene without
    areas), which can still be written ``X | None``."""
    return Literal[tuple(names)] if names else type(None)


def api_models(scene: Scene) -> SimpleNamespace:
    """The request bodies for a store's scene: the schema names its owners, answer words,
    areas and the map's bounds, so it declares exactly what the server accepts."""
    xmin, ymin, xmax, ymax = scene.bounds()
    where = "Metres, on the map (the scene's areas and furniture, with a margin)."
    X = Annotated[
        float, Field(strict=True, allow_inf_nan=False, ge=xmin, le=xmax, description=where)
    ]
    Y = Annotated[
        float, Field(strict=True, allow_inf_nan=False, ge=ymin, le=ymax, description=where)
    ]
    Owner = _one_of(*scene.owners)
    Word = _one_of(*scene.answer_words)
    AreaName = _one_of(*(a.name for a in scene.areas))
    Color, Size, Shape = _one_of(*COLORS), _one_of(*SIZES), _one_of(*SHAPES)
    either = {
        "anyOf": [
            {"required": ["text"], "properties": {"text": {"type": "string"}}},
            {"required": ["answer"], "properties": {"answer": {"type": "string"}}},
        ]
    }

    class AnswerIn(BaseModel):
        """An answer: free text with the responder, or a structured owner name / ``shared``."""

        model_config = ConfigDict(extra="forbid", json_schema_extra=either)

        object: Name = Field(..., description="The object the answer is about.")
        text: Words | None = Field(None, description='The answer in words, e.g. "it\'s mine".')
        responder: Owner | None = Field(None, description="Who answered (an owner).")
        answer: Word | None = Field(None, description="Structured: an owner's name or 'shared'.")

        @model_validator(mode="after")
        def _text_or_answer(self) -> Any:
            if self.text is None and self.answer is None:
                raise ValueError("give 'text' (with 'responder') or 'answer'")
            return self

    class ObjectIn(BaseModel):
        model_config = ConfigDict(extra="forbid")

        object: Name

    class UndoIn(BaseModel):
        """Nothing: an undo names no object. The body is ``{}``."""

        model_config = ConfigDict(extra="forbid")

    class ObjectNew(BaseModel):
        """A new object, in the scene-file form."""

        model_config = ConfigDict(extra="forbid", populate_by_name=True)

        id: Name
        class_: Name = Field(..., alias="class", description="Its class, e.g. Cup.")
        x: X
        y: Y
        color: Color | None = None
        size: Size | None = None
        shape: Shape | None = None
        area: AreaName | None = None
        seen_at: SeenAt | None = None

    class ObjectMove(BaseModel):
        """Where an object is now."""

        model_config = ConfigDict(extra="forbid")

        x: X
        y: Y
        area: AreaName | None = Field(None, description="Its area now (None: from the boxes).")
        seen_at: SeenAt | None = None

    class OwnerChange(BaseModel):
        """\"This is now Jiro's\"."""

        model_config = ConfigDict(extra="forbid")

        owner: Word = Field(..., description="An owner's name, 'shared' or a group label.")
        responder: Owner | None = Field(None, description="Who says so (an owner).")
        text: str = Field("", max_length=MAX_TEXT, description="What was said, for the log.")
        seen_at: SeenAt | None = None

    class ResolveIn(BaseModel):
        """An instruction, and answers to earlier clarification questions (in order)."""

        model_config = ConfigDict(extra="forbid")

        text: Words = Field(..., description='The instruction, e.g. "bring me my cup".')
        speaker: Owner | None = Field(None, description="Who gives it (an owner).")
        answers: list[Words] = Field(
            default_factory=list, max_length=20, description="Clarification answers."
        )
        confidence: float = Field(DEFAULT_THRESHOLD, gt=0.0, le=1.0, strict=True)

    class ClarifyIn(BaseModel):
        """The reply to the open clarification question ("Who is your dad: ...?")."""

        model_config = ConfigDict(extra="forbid")

        text: Words = Field(..., description='The reply, e.g. "taro" or "it\'s Taro".')

    return SimpleNamespace(
        ClarifyIn=ClarifyIn,
        AnswerIn=AnswerIn,
        ObjectIn=ObjectIn,
        UndoIn=UndoIn,
        ObjectNew=ObjectNew,
        ObjectMove=ObjectMove,
        OwnerChange=OwnerChange,
        ResolveIn=ResolveIn,
    )


def first_paint(page: str, state: Mapping[str, Any]) -> str:
    """The page with its initial state filled in: the map's SVG, the question, the scene name
    and the owners, and the state as inline JSON for ``app.js`` (nothing waits for a fetch)."""
    import html as _html
    import json as _json

    from actowl.scenes.scene import scene_from_data

    data = dict(state["scene"])
    data.pop("colors", None)
    scene = scene_from_data(data)
    beliefs = {o["id"]: o["probabilities"] for o in state["ownership"]["objects"]}
    q = state["question"]
    svg = map_svg(scene, beliefs, question=q.get("object"), layout=state["labels"])
    said = q["text"] if not q.get("done") else f"{q['message']} Done."
    options = "".join(f'<option value="{_html.escape(o)}">{_html.escape(o)}</option>'
                      for o in scene.owners)  # fmt: skip
    inline = _json.dumps(state, ensure_ascii=False).replace("<", "\\u003c")
    replacements = {
        '<svg id="map" role="img" aria-label="map of the objects, coloured by their most '
        'probable owner"></svg>': svg,
        '<p id="question-text">…</p>': f'<p id="question-text" data-object="'
        f'{_html.escape(q.get("object") or "")}">{_html.escape(said)}</p>',
        '<span id="scene-name"></span>': f'<span id="scene-name">{_html.escape(scene.name)}</span>',
        '<select id="responder" name="responder"></select>':
            f'<select id="responder" name="responder">{options}</select>',
        '<select id="speaker" name="speaker"></select>':
            f'<select id="speaker" name="speaker">{options}</select>',
        '<script src="static/app.js">': '<script id="initial-state" type="application/json">'
        f'{inline}</script>\n<script src="static/app.js">',
    }  # fmt: skip
    for old, new in replacements.items():
        if old not in page:
            raise RuntimeError(f"index.html lacks {old!r}")
        page = page.replace(old, new)
    return page


def _static(name: str) -> str:
    return resources.files("actowl.app").joinpath("static", name).read_text("utf-8")


#: Host names every server answers to (loopback); ``allowed_hosts`` adds more.
LOOPBACK_HOSTS = ("localhost", "127.0.0.1", "::1")


def host_name(header: str) -> str:
    """The host part of a ``Host`` header, lower case, without the port or IPv6 brackets."""
    h = header.strip().lower()
    if h.startswith("["):
        return h[1 : h.index("]")] if "]" in h else h
    if h.count(":") == 1:
        return h.rsplit(":", 1)[0]
    return h


def check_token(token: str | None) -> str | None:
    """The token, or None; a blank one, or one with spaces around it, is refused."""
    if token is None:
        return None
    if not token.strip() or token != token.strip() or any(c.isspace() for c in token):
        raise ValueError("the token must not be blank or contain spaces")
    return token


def _errors(*codes: int) -> dict[int | str, dict[str, Any]]:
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
    return {
        c: {"model": ErrorOut, "description": text[c]} for c in (400, 401, 421, 503, 507, *codes)
    }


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


#: Methods that change the store (checked against other sites), and those with a body (no
#: route takes PUT: it is 405 whatever it carries).
WRITE_METHODS = frozenset({"POST", "PATCH", "DELETE"})
BODY_METHODS = frozenset({"POST", "PATCH"})
#: ``Sec-Fetch-Site`` values of a request the server's own page (or no page) made.
OWN_SITE = ("same-origin", "none")


def is_json_type(value: str) -> bool:
    """Whether a ``Content-Type`` is JSON (``application/json`` or ``application/*+json``,
    parameters such as ``charset`` allowed): a type a page of another site cannot send
    without a CORS preflight."""
    media = value.split(";", 1)[0].strip().lower()
    return media == "application/json" or (
        media.startswith("application/") and media.endswith("+json")
    )


def _host_port(header: str) -> tuple[str, int | None] | None:
    """A ``Host`` header's name (lower case, no brackets) and port (None when it names none);
    None when it is malformed."""
    h = header.strip().lower()
    if h.startswith("["):
        end = h.find("]")
        if end < 0:
            return None
        name, rest = h[1:end], h[end + 1 :]
    elif h.count(":") == 1:
        name, rest = h.split(":")
        rest = ":" + rest
    else:  # a name, or a bare IPv6 address
        return h, None
    if not rest:
        return name, None
    port = rest[1:]
    return (name, int(port)) if rest.startswith(":") and port.isdigit() else None


def same_origin(origin: str, host: str) -> bool:
    """Whether an ``Origin`` header names the server that the ``Host`` header names.

    Scheme, name and port must agree; a ``Host`` without a port agrees with an origin that
    uses its scheme's default port (a proxy in front may end TLS), and ``null`` (a sandboxed
    frame, a file) never agrees."""
    parts = urlsplit(origin.strip())
    served = _host_port(host)
    if parts.scheme not in ("http", "https") or not parts.hostname or served is None:
        return False
    try:
        port = parts.port
    except ValueError:
        return False
    default = 443 if parts.scheme == "https" else 80
    name, served_port = served
    if parts.hostname != name:
        return False
    return (port or default) == served_port if served_port is not None else port in (None, default)


def _json_error(status: int, message: str, **headers: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=status, headers=headers or None)


class HostAndToken:
    """ASGI middleware: the ``Host`` allow-list, the token, writes from other sites, the body
    (its type, size and pace), and a JSON 500 for a bug.

    In order, each refusal as JSON ``{"error": ...}``: no ``Host`` (400) or one not served
    (421); a missing or wrong token (401); a write (POST, PATCH, DELETE) whose ``Origin`` is
    not this server or whose ``Sec-Fetch-Site`` is neither ``same-origin`` nor ``none``
    (403); a POST or PATCH without ``Content-Type: application/json`` (415; with a token,
    a POST with no body and no ``Content-Type`` is let through, as ``POST /api/undo`` always
    was); a ``Content-Length`` over ``max_body`` (413, before reading); then the body is read
    here, at most ``max_body`` bytes (413) within ``read_timeout`` seconds (408), and handed
    to the application whole. 408 and 413 close the connection. The checks of writes apply
    to requests that a route of ``router`` takes (method and path); any other is left to the
    router's 404 or 405.

    Without a token the JSON type is what keeps a web page of another site from writing:
    a cross-site request with another type, or none, is "simple" and sent without asking;
    this one needs a CORS preflight, which the server never grants. The ``Origin`` and
    ``Sec-Fetch-Site`` checks refuse the same requests once more, in the browsers that send
    those headers.

    A plain ASGI layer (not Starlette's ``BaseHTTPMiddleware``, which costs a task group and
    a stream per request)."""

    def __init__(
        self,
        app: ASGIApp,
        hosts: set[str],
        token: str | None,
        max_body: int = MAX_BODY,
        read_timeout: float = READ_TIMEOUT,
        router: Any = None,
    ):
        self.app = app
        self.hosts = hosts
        self.token = token
        self.max_body = max_body
        self.read_timeout = read_timeout
        self.router = router

    def _routed(self, scope: Scope) -> bool:
        """Whether a route takes this method at this path (no router: every request)."""
        if self.router is None:
            return True
        return any(route.matches(scope)[0] == Match.FULL for route in self.router.routes)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        refusal = self._refusal(scope)
        write = refusal is None and scope["method"] in WRITE_METHODS and self._routed(scope)
        if write:
            refusal = self._write_refusal(scope)
        if write and refusal is None and scope["method"] in BODY_METHODS:
            body = await self._body(receive)
            if body is None:  # the client went away while sending it
                return
            if isinstance(body, Response):
                refusal = body
            else:
                receive = _replay(body, receive)
        if refusal is not None:
            await refusal(scope, receive, send)
            return
        started = False

        async def sending(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, sending)
        except asyncio.CancelledError:  # the server stops (SIGTERM) under a waiting request
            return
        except Exception as exc:  # a bug must still answer JSON, and say what failed
            if started:
                raise
            reply = JSONResponse(
                {"error": f"internal error: {type(exc).__name__}: {exc}".splitlines()[0]},
                status_code=500,
            )
            await reply(scope, receive, send)

    def _refusal(self, scope: Scope) -> Response | None:
        headers = Headers(scope=scope)
        header = headers.get("host")
        if not header:
            return JSONResponse({"error": "a Host header is required"}, status_code=400)
        if host_name(header) not in self.hosts:
            return JSONResponse(
                {"error": f"this server does not answer to host {host_name(header)!r} "
                          "(actowl serve --allowed-host adds one)"},
                status_code=421,
            )  # fmt: skip
        token = self.token
        if token:
            given = QueryParams(scope.get("query_string", b"")).get("token", "")
            auth = headers.get("authorization", "")
            if auth.lower().startswith("bearer "):
                given = auth[7:].strip()
            if not hmac.compare_digest(given.encode(), token.encode()):
                return JSONResponse(
                    {"error": "missing or wrong token (Authorization: Bearer T, or ?token=T)"},
                    status_code=401,
                    headers={"WWW-Authenticate": "Bearer"},
                )
        return None

    def _write_refusal(self, scope: Scope) -> Response | None:
        """403 from another site, 415 without the JSON type, 413 on the ``Content-Length``."""
        headers = Headers(scope=scope)
        site = headers.get("sec-fetch-site")
        if site is not None and site.strip().lower() not in OWN_SITE:
            return _json_error(
                403, f"a write from another site is refused (Sec-Fetch-Site: {site[:40]})"
            )
        origin = headers.get("origin")
        if origin is not None and not same_origin(origin, headers.get("host", "")):
            return _json_error(
                403, f"a write from another site is refused (Origin: {origin[:100]})"
            )
        method = scope["method"]
        if method not in BODY_METHODS:
            return None
        kind = headers.get("content-type")
        bodyless = headers.get("content-length", "0").strip() == "0" and (
            "transfer-encoding" not in headers
        )
        if (kind is None and (self.token is None or not bodyless)) or (
            kind is not None and not is_json_type(kind)
        ):
            return _json_error(
                415,
                f"a {method} needs Content-Type: application/json "
                f"(given: {(kind or 'none')[:100]})",
            )
        length = headers.get("content-length", "").strip()
        if length.isdigit() and int(length) > self.max_body:
            return _json_error(
                413,
                f"the body is {int(length)} bytes; at most {self.max_body} are taken",
                Connection="close",
            )
        return None

    async def _body(self, receive: Receive) -> bytes | Response | None:
        """The whole body (None when the client left), or the 413 or 408 refusal."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + self.read_timeout
        chunks, size = [], 0
        while True:
            try:
                message = await asyncio.wait_for(receive(), max(0.0, deadline - loop.time()))
            except TimeoutError:
                return _json_error(
                    408,
                    f"the body did not arrive within {self.read_timeout:g} s",
                    Connection="close",
                )
            if message["type"] == "http.disconnect":
                return None
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.max_body:
                return _json_error(
                    413, f"the body is over {self.max_body} bytes", Connection="close"
                )
            chunks.append(chunk)
            if not message.get("more_body", False):
                return b"".join(chunks)


def _replay(body: bytes, receive: Receive) -> Receive:
    """A ``receive`` that gives ``body`` whole, then whatever the connection says next."""
    given = False

    async def replay() -> Message:
        nonlocal given
        if not given:
            given = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()

    return replay


def create_app(
    db: str | Path,
    *,
    token: str | None = None,
    backend: Any = None,
    confidence: float = DEFAULT_CONFIDENCE,
    allowed_hosts: Sequence[str] = (),
    max_body: int = MAX_BODY,
    read_timeout: float = READ_TIMEOUT,
) -> FastAPI:
    """The FastAPI application serving the store at ``db``.

    Parameters
    ----------
    db : path of an existing store
        Opened read-only when the file cannot be written (writes then answer 503).
    token : str, optional
        When given, every request must carry it (a blank token is refused).
    backend : language backend, optional
        Default: ``rules``.
    confidence : float
        The session's stopping threshold.
    allowed_hosts : host names
        Answered to besides the loopback names (:data:`LOOPBACK_HOSTS`); any other ``Host``
        header gets 421 (a defence against DNS rebinding).
    max_body : int
        Largest request body in bytes (413 above it).
    read_timeout : float
        Seconds a request's body may take to arrive (408 after them).
    """
    token = check_token(token)
    hosts = {h.strip().lower().strip("[]") for h in (*LOOPBACK_HOSTS, *allowed_hosts) if h.strip()}
    if backend is None:
        from actowl.language.registry import get_backend

        backend = get_backend("rules")
    path = Path(db)
    try:
        store = Store.open(path)
    except StoreUnavailable:
        store = Store.open(path, readonly=True)
    session = Session(store, backend, confidence)
    models = api_models(store.base_scene)
    AnswerIn, ObjectIn, ObjectNew = models.AnswerIn, models.ObjectIn, models.ObjectNew
    UndoIn = models.UndoIn
    ObjectMove, OwnerChange, ResolveIn = models.ObjectMove, models.OwnerChange, models.ResolveIn
    ClarifyIn = models.ClarifyIn
    app = FastAPI(
        title="actowl",
        version="1",
        description="Who owns which object: questions, answers, ownership and instructions.",
        docs_url=None,
        redoc_url=None,
    )
    app.state.store = store
    app.state.session = session

    # -- errors, the Host header and the token -----------------------------------------
    @app.exception_handler(ApiError)
    def _api_error(request: Request, exc: ApiError) -> JSONResponse:
        return JSONResponse({"error": exc.message}, status_code=exc.status)

    @app.exception_handler(RequestValidationError)
    def _bad_body(request: Request, exc: RequestValidationError) -> JSONResponse:
        problems = []
        for err in exc.errors():
            where = ".".join(str(p) for p in err.get("loc", ()) if p != "body") or "body"
            given = err.get("input")
            if err.get("type") == "extra_forbidden":
                problems.append(f"{where}: not a field of this body")
                continue
            if err.get("type") == "literal_error":
                expected = str(err.get("ctx", {}).get("expected", "")).replace("'", "")
                problems.append(f"{where}: {given!r} is not one of {expected}"[:300])
                continue
            shown = f" {given!r}"[:60] if isinstance(given, str | int | float) else ""
            problems.append(f"{where}:{shown} {err.get('msg', 'invalid')}".replace("\n", " "))
        return JSONResponse({"error": "; ".join(problems)}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    def _http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        headers = dict(exc.headers or {})
        if exc.status_code == 405:  # every method of the path, not only the first route's
            methods: set[str] = set()
            for route in app.router.routes:
                if route.matches(request.scope)[0] != Match.NONE:
                    methods |= set(getattr(route, "methods", None) or ())
            headers["Allow"] = ", ".join(sorted(methods))
        return JSONResponse(
            {"error": str(exc.detail)}, status_code=exc.status_code, headers=headers
        )

    app.add_middleware(
        HostAndToken,
        hosts=hosts,
        token=token,
        max_body=max_body,
        read_timeout=read_timeout,
        router=app.router,
    )

    def guarded(func: Callable[[], Any], *, edit: bool = False) -> Any:
        """Run ``func`` with the store's errors as replies (reads: no lock, no wait)."""
        try:
            return func()
        except StoreBusy as exc:
            raise ApiError(503, str(exc)) from None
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

    def read(func: Callable[[], Any]) -> Any:
        def run() -> Any:
            session.sync()
            return func()

        return guarded(run)

    readouts = Readouts()

    def readout(kind: str, compute: Callable[[Any], Any]) -> Any:
        """Read-out ``kind`` of the state served now (worked out once per state)."""
        live = session.live
        return readouts.get(live, kind, lambda: compute(live))

    async def served(kind: str, compute: Callable[[Any], Any]) -> Response:
        """The JSON reply of read-out ``kind``: from the kept text when the state served now
        has it (on the event loop), else worked out in a worker thread."""
        live = session.current()
        if live is not None:
            text = readouts.peek(live, kind + ".json")
            if text is not None:
                return JSONText(text)

        def work() -> Response:
            def run() -> Any:
                session.sync()
                return JSONText(
                    readout(kind + ".json", lambda _: json_bytes(readout(kind, compute)))
                )

            return guarded(run)

        return await run_in_threadpool(work)

    def check_object(object_id: str) -> None:
        if object_id not in session.scene.object_ids:
            raise ApiError(404, f"unknown object {object_id!r}")

    def check_person(who: str | None, field: str) -> None:
        if who is not None and who not in session.scene.owners:
            owners = ", ".join(session.scene.owners)
            raise ApiError(422, f"{field}: {who!r} is not an owner ({owners})")

    def ownership_of(live: Any) -> dict[str, Any]:
        data = ownership_json(live.learner)
        data["scene"] = live.scene.name
        return data

    def ownership_data() -> dict[str, Any]:
        return readout("ownership", ownership_of)

    def question_of(live: Any) -> dict[str, Any]:
        q = session.question()
        status = session.status()
        if q is None:
            return {"object": None, "text": None, "done": True, "reason": status.reason,
                    "message": status.message}  # fmt: skip
        return {"object": q.object_id, "text": q.text, "utility": round(q.utility, 6),
                "tied": q.tied, "done": False, "reason": None, "message": status.message}  # fmt: skip

    def question_data() -> dict[str, Any]:
        return readout("question", question_of)

    def page_state() -> dict[str, Any]:
        """What the page shows first, computed here so that its first paint shows it."""
        scene = session.scene
        return {
            "scene": {**scene.to_dict(), "colors": owner_colors(scene)},
            "ownership": ownership_data(),
            "question": question_data(),
            "labels": label_layout(scene),
        }

    # -- the page ----------------------------------------------------------------------
    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def page() -> HTMLResponse:
        text = first_paint(_static("index.html"), read(page_state))
        if token:  # the page's own asset requests carry the token too
            q = "?token=" + quote(token, safe="")
            text = text.replace('static/style.css"', f'static/style.css{q}"')
            text = text.replace('static/app.js"', f'static/app.js{q}"')
        return HTMLResponse(text)

    types = {"js": "text/javascript", "css": "text/css", "html": "text/html"}
    served_files = {
        f.name
        for f in resources.files("actowl.app").joinpath("static").iterdir()
        if f.name.rsplit(".", 1)[-1] in types
    }

    @app.get("/static/{name}", include_in_schema=False)
    def static(name: str) -> Response:
        # only the page's own files: a name is looked up, never opened as given ("x%00.css")
        if name not in served_files:
            raise ApiError(404, f"no such file {name[:100]!r}")
        kind = types[name.rsplit(".", 1)[-1]]
        return Response(_static(name), media_type=f"{kind}; charset=utf-8")

    @app.get("/docs", response_class=HTMLResponse, include_in_schema=False)
    def docs() -> HTMLResponse:
        schema = app.openapi()
        rows = []
        for path, methods in schema.get("paths", {}).items():
            for method, op in methods.items():
                rows.append(
                    f"<tr><td><code>{method.upper()}</code></td><td><code>{html.escape(path)}"
                    f"</code></td><td>{html.escape(op.get('summary', ''))}</td>"
                    f"<td>{html.escape(op.get('description', '').splitlines()[0] if op.get('description') else '')}</td></tr>"
                )
        body = (
            "<!doctype html><meta charset='utf-8'><title>actowl API</title>"
            "<style>body{font-family:sans-serif;margin:2em}td{padding:.2em .8em;"
            "border-bottom:1px solid #ddd}</style><h1>actowl API</h1>"
            "<p>The full schema is at <a href='openapi.json'>/openapi.json</a> (OpenAPI 3; "
            "load it into any OpenAPI viewer). This page works offline.</p>"
            "<table><tr><th>method</th><th>path</th><th>summary</th><th>description</th></tr>"
            + "".join(rows)
            + "</table>"
        )
        return HTMLResponse(body)

    # -- the API -----------------------------------------------------------------------
    def scene_of(live: Any) -> dict[str, Any]:
        scene = live.scene
        return {**scene.to_dict(), "colors": owner_colors(scene)}

    @app.get(
        "/api/scene",
        summary="The current scene and the owners' colours",
        responses=_errors(),
        response_model=dict[str, Any],
    )
    async def get_scene() -> Response:
        """The scene (in the scene-file form, with logged edits applied) and map colours."""
        return await served("scene", scene_of)

    @app.get(
        "/api/question",
        summary="The next question",
        responses=_errors(),
        response_model=dict[str, Any],
    )
    async def get_question() -> Response:
        """The best next question in natural language, or ``done: true`` and why.

        Phrasing it may wait for the language backend (within its deadline); every other
        endpoint answers meanwhile."""
        return await served("question", question_of)

    @app.post(
        "/api/answer",
        summary="Post an answer",
        responses=_errors(404, 409, *BODY_WRITE),
        response_model=dict[str, Any],
    )
    def post_answer(
        body: AnswerIn,
        idempotency_key: Annotated[
            str | None,
            Header(
                alias="Idempotency-Key",
                min_length=1,
                max_length=MAX_NAME,
                pattern=r"^[\x21-\x7e]+$",
                description="Give the same key when retrying: the answer is stored once.",
            ),
        ] = None,
    ) -> Response:
        """Free text (``text`` + ``responder``) or structured (``answer``: owner or shared).

        The reply says what the answer was understood as (``effect``: tell, skip for "I don't
        know", none when not understood) and the updated ownership. With an
        ``Idempotency-Key`` header a retried request is stored once (``replayed: true`` on
        the retries); the same key with another body is refused with 409.
        """

        def run() -> Response:
            check_object(body.object)
            check_person(body.responder, "responder")
            if body.answer is not None:
                try:
                    outcome = session.answer_structured(
                        body.object, body.answer, body.responder, idempotency_key=idempotency_key
                    )
                except SceneError as exc:
                    if "answer:" not in exc.problems[0]:
                        raise
                    raise ApiError(
                        422, f"answer: {body.answer!r} is not an owner of this scene (nor 'shared')"
                    ) from None
            elif body.text is not None and body.text.strip():
                outcome = session.answer(
                    body.object, body.text, body.responder, idempotency_key=idempotency_key
                )
            else:
                raise ApiError(422, "give 'text' (with 'responder') or 'answer'")
            return JSONText(json_bytes(answer_reply(body.object, outcome)))

        return guarded(run)

    def clarification_data() -> dict[str, Any] | None:
        c = session.clarification
        if c is None:
            return None
        return {"object": c.object_id, "question": c.text, "candidates": list(c.candidates)}

    def answer_reply(object_id: str, outcome: Any) -> dict[str, Any]:
        return {
            "object": object_id,
            "effect": outcome.effect,
            "owner": outcome.owner,
            "confidence": round(outcome.confidence, 6),
            "reason": outcome.reason,
            "seq": outcome.event.seq,
            "replayed": outcome.replayed,
            "ownership": ownership_data()["objects"],
            "question": question_data(),
            "clarification": clarification_data(),
        }

    @app.post(
        "/api/clarify",
        summary="Answer the clarification question",
        responses=_errors(409, *BODY_WRITE),
    )
    def post_clarify(body: ClarifyIn) -> dict[str, Any]:
        """Reply to the question an answer raised ("Who is your dad: taro or jiro?").

        The reply is stored as that person's relation (used for every later answer) and the
        waiting answer is read again with it; the reply is that answer's, as for
        ``/api/answer``. 409 when no clarification is open, 422 when the reply names none of
        the candidates (the question stays open).
        """

        def run() -> dict[str, Any]:
            c = session.clarification
            if c is None:
                raise ApiError(409, "no clarification is open: there is nothing to answer")
            outcome = session.clarify(body.text)
            if outcome is None:
                raise ApiError(422, f"the reply names none of {', '.join(c.candidates)}: {c.text}")
            return answer_reply(c.object_id, outcome)

        return guarded(run)

    @app.post("/api/skip", summary="Skip an object", responses=_errors(404, *BODY_WRITE))
    def post_skip(body: ObjectIn) -> dict[str, Any]:
        """Mark the object as asked without an answer; it is not asked again."""

        def run() -> dict[str, Any]:
            check_object(body.object)
            event = session.skip(body.object)
            return {"seq": event.seq, "question": question_data()}

        return guarded(run)

    # Without a token the body ``{}`` (and its JSON type) is required: that is what keeps a
    # page of another site from undoing answers. With one, a POST without a body still works.
    @app.post(
        "/api/undo",
        summary="Undo the last answer",
        responses=_errors(409, *BODY_WRITE),
        openapi_extra={"requestBody": {"required": True}} if token is None else None,
    )
    def post_undo(body: UndoIn | None = None) -> dict[str, Any]:
        """Undo the last answer or skip (logged as an undo event). The body is ``{}``, sent
        as ``application/json``; a server with a token also takes a POST without a body."""

        def run() -> dict[str, Any]:
            event = session.undo()
            if event is None:
                raise ApiError(409, "nothing to undo")
            return {"seq": event.seq, "undid": event.data["undoes"], "object": event.object_id,
                    "question": question_data()}  # fmt: skip

        return guarded(run)

    @app.get(
        "/api/ownership",
        summary="The ownership table",
        responses=_errors(),
        response_model=dict[str, Any],
    )
    async def get_ownership() -> Response:
        """Every object's owner probabilities (as ``actowl ownership --json``)."""
        return await served("ownership", ownership_of)

    @app.post("/api/resolve", summary="Resolve an instruction", responses=_errors(*BODY_WRITE))
    def post_resolve(body: ResolveIn) -> dict[str, Any]:
        """The object an instruction means, its probability, the alternatives, or the
        clarification question to ask instead."""

        def run() -> dict[str, Any]:
            check_person(body.speaker, "speaker")
            scene, beliefs = readout(
                "resolve", lambda live: (with_logged_relations(live.scene, live.kept),
                                         live.learner.ownership())
            )  # fmt: skip
            result = resolve_instruction(
                scene, beliefs, body.speaker, body.text, threshold=body.confidence
            )
            for reply in body.answers:
                if result.clarification is None:
                    break
                result = clarify(
                    scene, beliefs, body.speaker, result, reply, threshold=body.confidence
                )
            return {**result.to_json(), "options": list(result.options)}

        return read(run)

    def log_of(live: Any) -> dict[str, Any]:
        return {"events": [e.to_json() for e in live.events], "problems": list(live.problems)}

    @app.get(
        "/api/log", summary="The answer log", responses=_errors(), response_model=dict[str, Any]
    )
    async def get_log() -> Response:
        """Every event of the log, oldest first (and the events left out of the replay)."""
        return await served("log", log_of)

    def answers_of(live: Any) -> dict[str, Any]:
        rows = [
            {"seq": a.seq, "object": a.object_id, "owner": a.word, "responder": a.responder,
             "status": a.status, "why": a.why, "seen_at": a.seen_at}
            for a in live.states
        ]  # fmt: skip
        return {"answers": rows, "stale": sorted(stale_of(live))}

    @app.get(
        "/api/answers",
        summary="Which answers are in effect",
        responses=_errors(),
        response_model=dict[str, Any],
    )
    async def get_answers() -> Response:
        """Every answer, skip and owner change with its status: in-effect, undone,
        superseded, moved, aged or removed (and why, for moved and aged)."""
        return await served("answers", answers_of)

    # -- scene edits -------------------------------------------------------------------
    def edit_reply(event: Any) -> dict[str, Any]:
        stale = session.stale().get(event.object_id)
        return {
            "seq": event.seq,
            "event": event.to_json(),
            "stale": None if stale is None else {"status": stale.status, "why": stale.why},
            "ownership": ownership_data()["objects"],
            "question": question_data(),
        }

    def edit(func: Callable[[], Any]) -> dict[str, Any]:
        return guarded(lambda: edit_reply(func()), edit=True)

    @app.post(
        "/api/objects",
        summary="Add an object",
        status_code=201,
        responses=_errors(409, *BODY_WRITE),
    )
    def post_object(body: ObjectNew) -> dict[str, Any]:
        """A new object appeared (scene-file form); it becomes a candidate for questions."""
        obj = body.model_dump(by_alias=True, exclude_none=True, exclude={"seen_at"})

        def run() -> Any:
            if body.id in session.scene.object_ids:
                raise ApiError(409, f"an object {body.id!r} exists already")
            return session.add_object(obj, body.seen_at)

        return edit(run)

    @app.patch(
        "/api/objects/{object_id}", summary="Move an object", responses=_errors(404, *BODY_WRITE)
    )
    def patch_object(object_id: str, body: ObjectMove) -> dict[str, Any]:
        """It moved. A move to another area, or further than the store's move distance,
        makes its answers stale and it is asked about again. The position must be on the
        map (inside the scene's areas and furniture, with a margin)."""

        def run() -> Any:
            check_object(object_id)
            return session.move_object(object_id, body.x, body.y, body.area, body.seen_at)

        return edit(run)

    @app.delete(
        "/api/objects/{object_id}",
        summary="Remove an object",
        responses=_errors(403, 404, 409, 422),
    )
    def delete_object(object_id: str, seen_at: SeenAt | None = None) -> dict[str, Any]:
        """It is gone: out of the questions, the ownership table and resolve."""

        def run() -> Any:
            check_object(object_id)
            if len(session.scene.objects) == 1:
                raise ApiError(409, "the last object cannot be removed (a scene needs one)")
            return session.remove_object(object_id, seen_at)

        return edit(run)

    @app.post(
        "/api/objects/{object_id}/owner",
        summary="Change an object's owner",
        responses=_errors(404, *BODY_WRITE),
    )
    def post_owner(object_id: str, body: OwnerChange) -> dict[str, Any]:
        """\"This is now Jiro's\": a new answer that supersedes every earlier one."""

        def run() -> Any:
            check_object(object_id)
            check_person(body.responder, "responder")
            return session.change_owner(
                object_id, body.owner, body.responder, body.text, body.seen_at
            )

        return edit(run)

    return app


# ------------------------------------------------------------------------------------------
# Serving: connections guarded against slow clients; a server in a thread (tests, notebooks,
# robot code that embeds the API)
# ------------------------------------------------------------------------------------------
def connection_cap(requested: int = MAX_CONNECTIONS) -> int:
    """``requested``, lowered to what the process's open-file limit (``ulimit -n``) leaves
    after :data:`FD_RESERVE`; at least 1."""
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_NOFILE)
    except (ImportError, OSError, ValueError):  # no such limit on this system
        return requested
    if soft == resource.RLIM_INFINITY:
        return requested
    return max(1, min(requested, soft - FD_RESERVE))


def _raw_reply(status: int, message: str) -> bytes:
    """A whole HTTP/1.1 reply ``{"error": message}`` that closes the connection."""
    from http import HTTPStatus

    body = json_bytes({"error": message})
    head = (
        f"HTTP/1.1 {status} {HTTPStatus(status).phrase}\r\ncontent-type: application/json\r\n"
        f"content-length: {len(body)}\r\nconnection: close\r\n\r\n"
    )
    return head.encode("ascii") + body


def guarded_protocol(max_connections: int, read_timeout: float) -> type[asyncio.Protocol]:
    """uvicorn's h11 protocol with two guards against slow or idle clients.

    - At most ``max_connections`` open: one more gets a JSON 503 at once and is closed, before
      anything is parsed (after at most a second in which what it sends is dropped, so that
      its client reads the reply; with :data:`LINGER` such refused connections waiting
      already, at once).
    - A connection that has not sent a whole request line and headers within
      ``read_timeout`` seconds of opening, or of the end of its last reply, is closed (with a
      JSON 408 when it had sent part of one). uvicorn's keep-alive timeout closes idle
      connections between requests, but only until their first byte; this deadline holds
      until the last. A request being answered is never cut off.
    """
    from uvicorn.protocols.http.h11_impl import H11Protocol

    full = _raw_reply(
        503, f"too many open connections (at most {max_connections}); try again shortly"
    )
    slow = _raw_reply(408, f"the request did not arrive within {read_timeout:g} s")

    class GuardedH11(H11Protocol):
        lingering = 0  # refused connections not closed yet (one server's, as the class is)
        _deadline: asyncio.TimerHandle | None = None
        _refused = False
        _lingers = False  # refused, and counted in ``lingering``
        _heard = False  # bytes of a request whose headers are not all in yet

        def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            if len(self.connections) - GuardedH11.lingering > max_connections:
                self._refused = True
                transport.write(full)
                if GuardedH11.lingering >= LINGER or not transport.can_write_eof():
                    transport.close()
                    return
                GuardedH11.lingering += 1
                self._lingers = True
                transport.write_eof()  # the client reads the reply, then the connection goes
                self._deadline = self.loop.call_later(1.0, transport.close)
                return
            self._arm()

        def _arm(self) -> None:
            if self._deadline is not None:
                self._deadline.cancel()
            self._heard = False
            self._deadline = self.loop.call_later(read_timeout, self._too_slow)

        def _too_slow(self) -> None:
            self._deadline = None
            if self.transport.is_closing():
                return
            if self.cycle is not None and not self.cycle.response_complete:
                return  # being answered: the deadline starts again after the reply
            if self._heard:
                self.transport.write(slow)
            self.transport.close()

        def data_received(self, data: bytes) -> None:
            if self._refused:
                return
            self._heard = True
            super().data_received(data)

        def on_response_complete(self) -> None:
            super().on_response_complete()
            self._arm()

        def connection_lost(self, exc: Exception | None) -> None:
            if self._deadline is not None:
                self._deadline.cancel()
                self._deadline = None
            if self._lingers:
                self._lingers = False
                GuardedH11.lingering -= 1
            super().connection_lost(exc)

    return GuardedH11


class RateLimited(logging.Filter):
    """Lets at most ``burst`` records through per ``window`` seconds; the next one let
    through says how many were left out. With ``one_line``, a record's traceback is cut to
    the exception's message, on the record's first line.

    Installed by :func:`limit_log_floods`: a flood of bad or refused connections then writes
    a few lines a minute, not a traceback each."""

    def __init__(self, burst: int = 5, window: float = 60.0, *, one_line: bool = False):
        super().__init__()
        self.burst, self.window, self.one_line = burst, window, one_line
        self.start, self.passed, self.dropped = time.monotonic(), 0, 0
        self._lock = threading.Lock()

    def filter(self, record: logging.LogRecord) -> bool:
        with self._lock:
            now = time.monotonic()
            if now - self.start >= self.window:
                self.start, self.passed = now, 0
            if self.passed >= self.burst:
                self.dropped += 1
                return False
            self.passed += 1
            text = record.getMessage()
            if self.one_line:
                exc = record.exc_info[1] if record.exc_info else None
                text = text.splitlines()[0] if text else ""
                if exc is not None:
                    text = f"{text}: {type(exc).__name__}: {exc}"
                record.exc_info, record.exc_text, record.stack_info = None, None, None
            if self.dropped:
                text = f"{text} ({self.dropped} more like it left out)"
                self.dropped = 0
            record.msg, record.args = text, ()
            return True


def limit_log_floods() -> None:
    """Rate-limit the loggers that a flood of connections fills (:class:`RateLimited`):
    ``asyncio``, which logs an ``accept()`` refused for want of file descriptors with a
    traceback (cut to one line here), and ``uvicorn.error``, which logs every malformed
    request. A logger keeps the filter it has."""
    for name, one_line in (("asyncio", True), ("uvicorn.error", False)):
        logger = logging.getLogger(name)
        if not any(isinstance(f, RateLimited) for f in logger.filters):
            logger.addFilter(RateLimited(one_line=one_line))


def serve_config(
    app: ASGIApp,
    *,
    max_connections: int = MAX_CONNECTIONS,
    read_timeout: float = READ_TIMEOUT,
    **options: Any,
) -> Any:
    """The ``uvicorn.Config`` that ``actowl serve`` and :func:`running` use: the guarded
    protocol (:func:`guarded_protocol`, with :func:`connection_cap` of ``max_connections``),
    :data:`ACCEPT_BURST` as the backlog, warnings only, and ``options`` passed on."""
    import uvicorn

    options.setdefault("log_level", "warning")
    options.setdefault("backlog", ACCEPT_BURST)
    http = guarded_protocol(connection_cap(max_connections), read_timeout)
    return uvicorn.Config(app, http=http, **options)


@contextmanager
def running(
    app: FastAPI,
    host: str = "127.0.0.1",
    port: int = 0,
    timeout: float = 10.0,
    *,
    max_connections: int = MAX_CONNECTIONS,
    read_timeout: float = READ_TIMEOUT,
) -> Iterator[str]:
    """Serve ``app`` in a background thread; yield its base URL; stop it on exit.

    ``port=0`` picks a free port. The connections are guarded as ``actowl serve``'s are
    (:func:`serve_config`).
    """
    import uvicorn

    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((host, port))
    limit_log_floods()
    config = serve_config(
        app, max_connections=max_connections, read_timeout=read_timeout, lifespan="off"
    )
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + timeout
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            server.should_exit = True
            raise RuntimeError("the server did not start")
        time.sleep(0.02)
    try:
        yield f"http://{host}:{sock.getsockname()[1]}"
    finally:
        server.should_exit = True
        thread.join(timeout)
        sock.close()

"""The HTTP API and the map page over a store (``actowl serve``).

Endpoints (JSON; errors are ``{"error": message}`` with the status):

=======  ==================  ==========================================================
GET      /api/scene          the current scene, and the colour of every owner
GET      /api/question       the next question, or ``done`` with the reason
POST     /api/answer         ``{object, text, responder}`` or ``{object, answer}``
POST     /api/clarify        ``{text, responder?}``: the reply to the question an answer raised
POST     /api/skip           ``{object}``
POST     /api/undo           ``{responder?}``: undo the last answer or skip (the caller's own)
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

The routes are made by one router per concern (:mod:`actowl.app.routes`: the page, the
questions and answers, what the store believes, the scene edits), which share one
:class:`~actowl.app.routes.common.Api` (``app.state.api``); this module puts them together
(:func:`create_app`) behind the guards, and serves them.

Several people at once: a write may name its client in the ``X-Actowl-Client`` header (the
page makes one id per tab). A clarification belongs to whoever gave the answer that raised it
(its client, else its responder), a reply carries only its caller's, ``/api/clarify`` answers
only the caller's, and ``/api/undo`` with a client or a ``responder`` undoes that one's own
last answer, skip or owner change (:mod:`actowl.app.session`). A request naming neither is
answered as before: one conversation shared by all such requests.

FastAPI's own ``/docs`` and ``/redoc`` pages load their scripts from a CDN, so they are
turned off; ``/docs`` here is a self-contained page generated from ``/openapi.json``.

Status codes (each declared in the schema where it can occur): 400 no Host header, 401 a
missing or wrong token, 403 a write from another site (``Origin`` or ``Sec-Fetch-Site``), 404
unknown object, 408 a request body slower than :data:`READ_TIMEOUT`, 409 an object id already
in use, nothing (of the caller's) to undo, no clarification open (for the caller), the last
object, or an Idempotency-Key reused for another body, 413 a body over :data:`MAX_BODY`, 415 a write without ``Content-Type: application/json``, 421 a Host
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
made per store (:func:`~actowl.app.routes.models.api_models`), so the schema names the scene's owners, areas and map
bounds.

With a token every request must carry it, as ``Authorization: Bearer T`` or ``?token=T``.
"""

import asyncio
import hmac
import logging
import socket
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from starlette.datastructures import Headers, QueryParams
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.routing import Match
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from actowl.app.rebuild import open_background
from actowl.app.routes import ROUTERS
from actowl.app.routes.common import BODY_WRITE as BODY_WRITE
from actowl.app.routes.common import CLIENT_HEADER as CLIENT_HEADER
from actowl.app.routes.common import MAX_BODY as MAX_BODY
from actowl.app.routes.common import MAX_NAME as MAX_NAME
from actowl.app.routes.common import NOT_BLANK as NOT_BLANK
from actowl.app.routes.common import SEEN_AT as SEEN_AT
from actowl.app.routes.common import Api as Api
from actowl.app.routes.common import ApiError as ApiError
from actowl.app.routes.common import Client as Client
from actowl.app.routes.common import ErrorOut as ErrorOut
from actowl.app.routes.common import JSONText as JSONText
from actowl.app.routes.common import Name as Name
from actowl.app.routes.common import Readouts as Readouts
from actowl.app.routes.common import SeenAt as SeenAt
from actowl.app.routes.common import Words as Words
from actowl.app.routes.common import error_replies as error_replies
from actowl.app.routes.common import json_bytes as json_bytes
from actowl.app.routes.models import api_models as api_models
from actowl.app.routes.page import first_paint as first_paint
from actowl.app.session import DEFAULT_CONFIDENCE, Session
from actowl.app.store import SERVE_BUSY_TIMEOUT, Store, StoreUnavailable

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
        Opened read-only when the file cannot be written (writes then answer 503). Otherwise
        it rebuilds its learner in the background after an edit that rewrites the past, and
        a write waits :data:`~actowl.app.store.SERVE_BUSY_TIMEOUT` for another process's
        lock, then answers 503 with ``Retry-After``.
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

    The application's ``state`` holds the ``store``, the ``session`` and the ``api`` every
    router shares (:class:`~actowl.app.routes.common.Api`).
    """
    token = check_token(token)
    hosts = {h.strip().lower().strip("[]") for h in (*LOOPBACK_HOSTS, *allowed_hosts) if h.strip()}
    if backend is None:
        from actowl.language.registry import get_backend

        backend = get_backend("rules")
    path = Path(db)
    try:  # edits are rebuilt in the background; another process's write is waited for briefly
        store = open_background(path, busy_timeout=SERVE_BUSY_TIMEOUT)
    except StoreUnavailable:
        store = Store.open(path, readonly=True)
    session = Session(store, backend, confidence)
    api = Api(session, api_models(store.base_scene), token)
    app = FastAPI(
        title="actowl",
        version="1",
        description="Who owns which object: questions, answers, ownership and instructions.",
        docs_url=None,
        redoc_url=None,
    )
    app.state.store = store
    app.state.session = session
    app.state.api = api
    app.add_exception_handler(ApiError, _api_error)
    app.add_exception_handler(RequestValidationError, _bad_body)
    app.add_exception_handler(StarletteHTTPException, _http_error)
    app.add_middleware(
        HostAndToken,
        hosts=hosts,
        token=token,
        max_body=max_body,
        read_timeout=read_timeout,
        router=app.router,
    )
    # Each concern's routes go on the application's own router, not through include_router:
    # FastAPI 0.110 builds every included route a second time, and later versions keep an
    # included router as one route worked out on its first request, whose routes
    # ``app.router.routes`` (the guard's "does a route take this", the 405's Allow) misses.
    for module in ROUTERS:
        module.router(api, app.router)
    return app


# -- errors as JSON ---------------------------------------------------------------------------
def _api_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, ApiError)
    return JSONResponse({"error": exc.message}, status_code=exc.status, headers=exc.headers or None)


def _bad_body(request: Request, exc: Exception) -> Response:
    """A body or parameter the schema refuses: 422, one line per problem."""
    assert isinstance(exc, RequestValidationError)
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


def _http_error(request: Request, exc: Exception) -> Response:
    """Starlette's own errors (404, 405) as JSON; a 405 names every method of the path."""
    assert isinstance(exc, StarletteHTTPException)
    headers = dict(exc.headers or {})
    if exc.status_code == 405:  # every method of the path, not only the first route's
        methods: set[str] = set()
        for route in request.app.router.routes:
            if route.matches(request.scope)[0] != Match.NONE:
                methods |= set(getattr(route, "methods", None) or ())
        headers["Allow"] = ", ".join(sorted(methods))
    return JSONResponse({"error": str(exc.detail)}, status_code=exc.status_code, headers=headers)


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

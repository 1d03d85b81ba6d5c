"""The HTTP API and the map page over a store (``actowl serve``).

Endpoints (JSON; errors are ``{"error": message}`` with the status):

=======  ==================  ==========================================================
GET      /api/scene          the current scene, and the colour of every owner
GET      /api/question       the next question, or ``done`` with the reason
POST     /api/answer         ``{object, text, responder}`` or ``{object, answer}``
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

Status codes: 404 unknown object, 409 an object id already in use (or nothing to undo), 422
a bad answer or edit (an owner not in the scene, an unknown responder or area, a malformed
body), 401 a missing or wrong token, 503 the store is busy.

With a token every request must carry it, as ``Authorization: Bearer T`` or ``?token=T``.
"""

from __future__ import annotations

import hmac
import html
import socket
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from datetime import datetime
from importlib import resources
from pathlib import Path
from typing import Any
from urllib.parse import quote

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import HTMLResponse, JSONResponse, Response
from pydantic import BaseModel, ConfigDict, Field
from starlette.exceptions import HTTPException as StarletteHTTPException

from actowl.app.mapplot import label_layout, map_svg, owner_colors
from actowl.app.resolve import DEFAULT_THRESHOLD, clarify, resolve_instruction
from actowl.app.session import DEFAULT_CONFIDENCE, Session
from actowl.app.store import Store, StoreBusy, StoreError, ownership_json
from actowl.scenes.scene import SceneError

SEEN_AT = "When it happened (ISO 8601; default: now). The age limit counts from it."


class ApiError(Exception):
    """An error reply: status and one-line message."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


class AnswerIn(BaseModel):
    """An answer: free text with the responder, or a structured owner name / ``shared``."""

    object: str = Field(..., description="The object the answer is about.")
    text: str | None = Field(None, description='The answer in words, e.g. "it\'s mine".')
    responder: str | None = Field(None, description="Who answered (an owner).")
    answer: str | None = Field(None, description="Structured: an owner's name or 'shared'.")


class ObjectIn(BaseModel):
    object: str


class ObjectNew(BaseModel):
    """A new object, in the scene-file form."""

    model_config = ConfigDict(populate_by_name=True)

    id: str
    class_: str = Field(..., alias="class", description="Its class, e.g. Cup.")
    x: float
    y: float
    color: str | None = None
    size: str | None = None
    shape: str | None = None
    area: str | None = None
    seen_at: datetime | None = Field(None, description=SEEN_AT)


class ObjectMove(BaseModel):
    """Where an object is now."""

    x: float
    y: float
    area: str | None = Field(None, description="Its area now (None: found from the boxes).")
    seen_at: datetime | None = Field(None, description=SEEN_AT)


class OwnerChange(BaseModel):
    """\"This is now Jiro's\"."""

    owner: str = Field(..., description="An owner's name, 'shared' or a group label.")
    responder: str | None = Field(None, description="Who says so (an owner).")
    text: str = Field("", description="What was said, for the log.")
    seen_at: datetime | None = Field(None, description=SEEN_AT)


class ResolveIn(BaseModel):
    """An instruction, and answers to earlier clarification questions (in order)."""

    text: str = Field(..., description='The instruction, e.g. "bring me my cup".')
    speaker: str | None = Field(None, description="Who gives it (an owner).")
    answers: list[str] = Field(default_factory=list, description="Clarification answers.")
    confidence: float = Field(DEFAULT_THRESHOLD, gt=0.0, le=1.0)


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


def create_app(
    db: str | Path,
    *,
    token: str | None = None,
    backend: Any = None,
    confidence: float = DEFAULT_CONFIDENCE,
) -> FastAPI:
    """The FastAPI application serving the store at ``db``.

    Parameters
    ----------
    db : path of an existing store
    token : str, optional
        When given, every request must carry it.
    backend : language backend, optional
        Default: ``rules``.
    confidence : float
        The session's stopping threshold.
    """
    if backend is None:
        from actowl.language.registry import get_backend

        backend = get_backend("rules")
    store = Store.open(db)
    session = Session(store, backend, confidence)
    lock = threading.Lock()
    app = FastAPI(
        title="actowl",
        version="1",
        description="Who owns which object: questions, answers, ownership and instructions.",
        docs_url=None,
        redoc_url=None,
    )
    app.state.store = store
    app.state.session = session

    # -- errors and the token ----------------------------------------------------------
    @app.exception_handler(ApiError)
    def _api_error(request: Request, exc: ApiError) -> JSONResponse:
        return JSONResponse({"error": exc.message}, status_code=exc.status)

    @app.exception_handler(RequestValidationError)
    def _bad_body(request: Request, exc: RequestValidationError) -> JSONResponse:
        problems = []
        for err in exc.errors():
            where = ".".join(str(p) for p in err.get("loc", ()) if p != "body") or "body"
            problems.append(f"{where}: {err.get('msg', 'invalid')}")
        return JSONResponse({"error": "; ".join(problems)}, status_code=422)

    @app.exception_handler(StarletteHTTPException)
    def _http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return JSONResponse({"error": str(exc.detail)}, status_code=exc.status_code)

    @app.middleware("http")
    async def _auth(request: Request, call_next: Any) -> Response:
        if token:
            given = request.query_params.get("token", "")
            header = request.headers.get("authorization", "")
            if header.lower().startswith("bearer "):
                given = header[7:].strip()
            if not hmac.compare_digest(given.encode(), token.encode()):
                return JSONResponse(
                    {"error": "missing or wrong token (Authorization: Bearer T, or ?token=T)"},
                    status_code=401,
                    headers={"WWW-Authenticate": "Bearer"},
                )
        return await call_next(request)

    def locked(func: Any) -> Any:
        def run() -> Any:
            with lock:
                try:
                    session.sync()
                    return func()
                except StoreBusy as exc:
                    raise ApiError(503, str(exc)) from None
                except StoreError as exc:
                    raise ApiError(500, str(exc)) from None

        return run()

    def check_object(object_id: str) -> None:
        if object_id not in session.scene.object_ids:
            raise ApiError(404, f"unknown object {object_id!r}")

    def check_person(who: str | None, field: str) -> None:
        if who is not None and who not in session.scene.owners:
            owners = ", ".join(session.scene.owners)
            raise ApiError(422, f"{field}: {who!r} is not an owner ({owners})")

    def ownership_data() -> dict[str, Any]:
        data = ownership_json(session.learner)
        data["scene"] = session.scene.name
        return data

    def question_data() -> dict[str, Any]:
        q = session.question()
        status = session.status()
        if q is None:
            return {"object": None, "text": None, "done": True, "reason": status.reason,
                    "message": status.message}  # fmt: skip
        return {"object": q.object_id, "text": q.text, "utility": round(q.utility, 6),
                "tied": q.tied, "done": False, "reason": None, "message": status.message}  # fmt: skip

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
        text = first_paint(_static("index.html"), locked(page_state))
        if token:  # the page's own asset requests carry the token too
            q = "?token=" + quote(token, safe="")
            text = text.replace('static/style.css"', f'static/style.css{q}"')
            text = text.replace('static/app.js"', f'static/app.js{q}"')
        return HTMLResponse(text)

    @app.get("/static/{name}", include_in_schema=False)
    def static(name: str) -> Response:
        types = {"js": "text/javascript", "css": "text/css", "html": "text/html"}
        kind = name.rsplit(".", 1)[-1]
        if "/" in name or kind not in types:
            raise ApiError(404, f"no such file {name!r}")
        try:
            return Response(_static(name), media_type=f"{types[kind]}; charset=utf-8")
        except FileNotFoundError:
            raise ApiError(404, f"no such file {name!r}") from None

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
    @app.get("/api/scene", summary="The current scene and the owners' colours")
    def get_scene() -> dict[str, Any]:
        """The scene (in the scene-file form, with logged edits applied) and map colours."""
        return locked(lambda: {**session.scene.to_dict(), "colors": owner_colors(session.scene)})

    @app.get("/api/question", summary="The next question")
    def get_question() -> dict[str, Any]:
        """The best next question in natural language, or ``done: true`` and why."""
        return locked(question_data)

    @app.post("/api/answer", summary="Post an answer")
    def post_answer(body: AnswerIn) -> dict[str, Any]:
        """Free text (``text`` + ``responder``) or structured (``answer``: owner or shared).

        The reply says what the answer was understood as (``effect``: tell, skip for "I don't
        know", none when not understood) and the updated ownership.
        """

        def run() -> dict[str, Any]:
            check_object(body.object)
            check_person(body.responder, "responder")
            if body.answer is not None:
                try:
                    outcome = session.answer_structured(body.object, body.answer, body.responder)
                except SceneError:
                    raise ApiError(
                        422, f"answer: {body.answer!r} is not an owner of this scene (nor 'shared')"
                    ) from None
            elif body.text is not None and body.text.strip():
                outcome = session.answer(body.object, body.text, body.responder)
            else:
                raise ApiError(422, "give 'text' (with 'responder') or 'answer'")
            return {
                "object": body.object,
                "effect": outcome.effect,
                "owner": outcome.owner,
                "confidence": round(outcome.confidence, 6),
                "reason": outcome.reason,
                "seq": outcome.event.seq,
                "ownership": ownership_data()["objects"],
                "question": question_data(),
            }

        return locked(run)

    @app.post("/api/skip", summary="Skip an object")
    def post_skip(body: ObjectIn) -> dict[str, Any]:
        """Mark the object as asked without an answer; it is not asked again."""

        def run() -> dict[str, Any]:
            check_object(body.object)
            event = session.skip(body.object)
            return {"seq": event.seq, "question": question_data()}

        return locked(run)

    @app.post("/api/undo", summary="Undo the last answer")
    def post_undo() -> dict[str, Any]:
        """Undo the last answer or skip (logged as an undo event)."""

        def run() -> dict[str, Any]:
            event = session.undo()
            if event is None:
                raise ApiError(409, "nothing to undo")
            return {"seq": event.seq, "undid": event.data["undoes"], "object": event.object_id,
                    "question": question_data()}  # fmt: skip

        return locked(run)

    @app.get("/api/ownership", summary="The ownership table")
    def get_ownership() -> dict[str, Any]:
        """Every object's owner probabilities (as ``actowl ownership --json``)."""
        return locked(ownership_data)

    @app.post("/api/resolve", summary="Resolve an instruction")
    def post_resolve(body: ResolveIn) -> dict[str, Any]:
        """The object an instruction means, its probability, the alternatives, or the
        clarification question to ask instead."""

        def run() -> dict[str, Any]:
            check_person(body.speaker, "speaker")
            scene = session.scene
            beliefs = session.ownership()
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

        return locked(run)

    @app.get("/api/log", summary="The answer log")
    def get_log() -> dict[str, Any]:
        """Every event of the log, oldest first."""
        return locked(lambda: {"events": [e.to_json() for e in session.events]})

    @app.get("/api/answers", summary="Which answers are in effect")
    def get_answers() -> dict[str, Any]:
        """Every answer, skip and owner change with its status: in-effect, undone,
        superseded, moved, aged or removed (and why, for moved and aged)."""

        def run() -> dict[str, Any]:
            rows = [
                {"seq": a.seq, "object": a.object_id, "owner": a.word, "responder": a.responder,
                 "status": a.status, "why": a.why, "seen_at": a.seen_at}
                for a in session.answer_states
            ]  # fmt: skip
            return {"answers": rows, "stale": sorted(session.stale())}

        return locked(run)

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
        def run() -> dict[str, Any]:
            try:
                return edit_reply(func())
            except SceneError as exc:
                raise ApiError(422, "; ".join(exc.problems)) from None
            except StoreBusy:
                raise
            except StoreError as exc:
                raise ApiError(422, str(exc)) from None

        return locked(run)

    @app.post("/api/objects", summary="Add an object", status_code=201)
    def post_object(body: ObjectNew) -> dict[str, Any]:
        """A new object appeared (scene-file form); it becomes a candidate for questions."""
        obj = body.model_dump(by_alias=True, exclude_none=True, exclude={"seen_at"})

        def run() -> Any:
            if body.id in session.scene.object_ids:
                raise ApiError(409, f"an object {body.id!r} exists already")
            return session.add_object(obj, body.seen_at)

        return edit(run)

    @app.patch("/api/objects/{object_id}", summary="Move an object")
    def patch_object(object_id: str, body: ObjectMove) -> dict[str, Any]:
        """It moved. A move to another area, or further than the store's move distance,
        makes its answers stale and it is asked about again."""

        def run() -> Any:
            check_object(object_id)
            return session.move_object(object_id, body.x, body.y, body.area, body.seen_at)

        return edit(run)

    @app.delete("/api/objects/{object_id}", summary="Remove an object")
    def delete_object(object_id: str, seen_at: datetime | None = None) -> dict[str, Any]:
        """It is gone: out of the questions, the ownership table and resolve."""

        def run() -> Any:
            check_object(object_id)
            return session.remove_object(object_id, seen_at)

        return edit(run)

    @app.post("/api/objects/{object_id}/owner", summary="Change an object's owner")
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
# Running a server in a thread (tests, notebooks, robot code that embeds the API)
# ------------------------------------------------------------------------------------------
@contextmanager
def running(
    app: FastAPI, host: str = "127.0.0.1", port: int = 0, timeout: float = 10.0
) -> Iterator[str]:
    """Serve ``app`` in a background thread; yield its base URL; stop it on exit.

    ``port=0`` picks a free port.
    """
    import uvicorn

    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.bind((host, port))
    config = uvicorn.Config(app, log_level="warning", lifespan="off")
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

"""The page and what it draws: ``/`` (the map page, its first paint rendered here), its own
files under ``/static/``, ``/docs`` (an offline endpoint list made from the schema) and
``GET /api/scene``."""

import html
from collections.abc import Mapping
from importlib import resources
from typing import Any
from urllib.parse import quote

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse, Response

from actowl.app.mapplot import label_layout, map_svg, owner_colors
from actowl.app.routes.common import Api, ApiError, error_replies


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


def scene_of(live: Any) -> dict[str, Any]:
    """The scene of a state (scene-file form, logged edits applied) and the owners' colours."""
    scene = live.scene
    return {**scene.to_dict(), "colors": owner_colors(scene)}


#: The page's own files, served by name under ``/static/``, and their types.
TYPES = {"js": "text/javascript", "css": "text/css", "html": "text/html"}


def router(api: Api, routes: APIRouter | None = None) -> APIRouter:
    """``/``, ``/static/{name}``, ``/docs`` and ``GET /api/scene``.

    Made on ``routes`` (``create_app`` gives the application's own router; default: a new
    :class:`~fastapi.APIRouter`), which is returned."""
    routes = APIRouter() if routes is None else routes
    session, token = api.session, api.token

    def page_state() -> dict[str, Any]:
        """What the page shows first, computed here so that its first paint shows it."""
        scene = session.scene
        return {
            "scene": {**scene.to_dict(), "colors": owner_colors(scene)},
            "ownership": api.ownership_data(),
            "question": api.question_data(),
            "labels": label_layout(scene),
        }

    @routes.get("/", response_class=HTMLResponse, include_in_schema=False)
    def page() -> HTMLResponse:
        text = first_paint(_static("index.html"), api.read(page_state))
        if token:  # the page's own asset requests carry the token too
            q = "?token=" + quote(token, safe="")
            text = text.replace('static/style.css"', f'static/style.css{q}"')
            text = text.replace('static/app.js"', f'static/app.js{q}"')
        return HTMLResponse(text)

    served_files = {
        f.name
        for f in resources.files("actowl.app").joinpath("static").iterdir()
        if f.name.rsplit(".", 1)[-1] in TYPES
    }

    @routes.get("/static/{name}", include_in_schema=False)
    def static(name: str) -> Response:
        # only the page's own files: a name is looked up, never opened as given ("x%00.css")
        if name not in served_files:
            raise ApiError(404, f"no such file {name[:100]!r}")
        kind = TYPES[name.rsplit(".", 1)[-1]]
        return Response(_static(name), media_type=f"{kind}; charset=utf-8")

    @routes.get("/docs", response_class=HTMLResponse, include_in_schema=False)
    def docs(request: Request) -> HTMLResponse:
        schema = request.app.openapi()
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

    @routes.get(
        "/api/scene",
        summary="The current scene and the owners' colours",
        responses=error_replies(),
        response_model=dict[str, Any],
    )
    async def get_scene() -> Response:
        """The scene (in the scene-file form, with logged edits applied) and map colours."""
        return await api.served("scene", scene_of)

    return routes

# The request bodies are made per store (api_models), so mypy sees their classes as
# variables, not types.
# mypy: disable-error-code="valid-type,attr-defined,typeddict-item"
"""What the store believes: ``GET /api/ownership``, ``POST /api/resolve``, ``GET /api/log``
and ``GET /api/answers`` (reads: they never wait for a write)."""

from typing import Any

from fastapi import APIRouter
from fastapi.responses import Response

from actowl.app.replay import conformal_json, conformal_of
from actowl.app.resolve import clarify, resolve_instruction
from actowl.app.routes.common import BODY_WRITE, Api, error_replies, ownership_of
from actowl.app.session import stale_of
from actowl.app.status import pose_of
from actowl.app.store import with_logged_relations


def log_of(live: Any) -> dict[str, Any]:
    """Every event of a state's log, and the events left out of its replay."""
    return {"events": [e.to_json() for e in live.events], "problems": list(live.problems)}


def answers_of(live: Any) -> dict[str, Any]:
    """Every answer of a state with its status, and the objects whose answers went stale."""
    rows = [
        {"seq": a.seq, "object": a.object_id, "owner": a.word, "responder": a.responder,
         "status": a.status, "why": a.why, "seen_at": a.seen_at, "denied": a.denied}
        for a in live.states
    ]  # fmt: skip
    return {"answers": rows, "stale": sorted(stale_of(live))}


def router(api: Api, routes: APIRouter | None = None) -> APIRouter:
    """The ownership table, instructions, the log and the answers' states.

    Made on ``routes`` (``create_app`` gives the application's own router; default: a new
    :class:`~fastapi.APIRouter`), which is returned."""
    routes = APIRouter() if routes is None else routes
    ResolveIn = api.models.ResolveIn

    @routes.get(
        "/api/ownership",
        summary="The ownership table",
        responses=error_replies(),
        response_model=dict[str, Any],
    )
    async def get_ownership() -> Response:
        """Every object's owner probabilities (as ``actowl ownership --json``)."""
        return await api.served("ownership", ownership_of)

    @routes.post(
        "/api/resolve", summary="Resolve an instruction", responses=error_replies(*BODY_WRITE)
    )
    def post_resolve(body: ResolveIn) -> dict[str, Any]:
        """The object an instruction means, its probability, the alternatives, or the
        clarification question to ask instead."""

        def run() -> dict[str, Any]:
            api.check_person(body.speaker, "speaker")
            scene, beliefs, conformal = api.readout(
                "resolve", lambda live: (with_logged_relations(live.scene, live.kept),
                                         live.learner.ownership(), conformal_json(live.learner))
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
            return {**result.to_json(), "options": list(result.options),
                    "pose": pose_of(scene, result.object),
                    **conformal_of(result.object, conformal)}  # fmt: skip

        return api.read(run)

    @routes.get(
        "/api/log",
        summary="The answer log",
        responses=error_replies(),
        response_model=dict[str, Any],
    )
    async def get_log() -> Response:
        """Every event of the log, oldest first (and the events left out of the replay)."""
        return await api.served("log", log_of)

    @routes.get(
        "/api/answers",
        summary="Which answers are in effect",
        responses=error_replies(),
        response_model=dict[str, Any],
    )
    async def get_answers() -> Response:
        """Every answer, skip and owner change with its status: in-effect, undone,
        superseded, moved, aged or removed (and why, for moved and aged)."""
        return await api.served("answers", answers_of)

    return routes

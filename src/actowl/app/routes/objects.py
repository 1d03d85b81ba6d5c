# The request bodies are made per store (api_models), so mypy sees their classes as
# variables, not types.
# mypy: disable-error-code="valid-type,attr-defined,typeddict-item"
"""Scene edits: ``POST /api/objects``, ``PATCH`` and ``DELETE /api/objects/{id}``, and
``POST /api/objects/{id}/owner`` ("this is now Jiro's")."""

from collections.abc import Callable
from typing import Any

from fastapi import APIRouter

from actowl.app.routes.common import BODY_WRITE, Api, ApiError, Client, SeenAt, error_replies


def router(api: Api, routes: APIRouter | None = None) -> APIRouter:
    """Objects added, moved, removed and changing hands; each reply says what went stale.

    Made on ``routes`` (``create_app`` gives the application's own router; default: a new
    :class:`~fastapi.APIRouter`), which is returned."""
    routes = APIRouter() if routes is None else routes
    session, models = api.session, api.models
    ObjectNew, ObjectMove, OwnerChange = models.ObjectNew, models.ObjectMove, models.OwnerChange
    check_object, check_person = api.check_object, api.check_person

    def edit_reply(event: Any) -> dict[str, Any]:
        stale = session.stale().get(event.object_id)
        ownership = api.ownership_data()
        return {
            "seq": event.seq,
            "event": event.to_json(),
            "stale": None if stale is None else {"status": stale.status, "why": stale.why},
            "ownership": ownership["objects"],
            "rebuilding": ownership["rebuilding"],
            "question": api.question_data(),
        }

    def edit(func: Callable[[], Any]) -> dict[str, Any]:
        return api.guarded(lambda: edit_reply(func()), edit=True)

    @routes.post(
        "/api/objects",
        summary="Add an object",
        status_code=201,
        responses=error_replies(409, *BODY_WRITE),
    )
    def post_object(body: ObjectNew) -> dict[str, Any]:
        """A new object appeared (scene-file form); it becomes a candidate for questions.
        409 when its id is in use, or its ``embedding`` has another dimension than the
        scene's."""
        obj = body.model_dump(by_alias=True, exclude_none=True, exclude={"seen_at"})

        def run() -> Any:
            if body.id in session.scene.object_ids:
                raise ApiError(409, f"an object {body.id!r} exists already")
            dims = {len(o.embedding) for o in session.scene.objects if o.embedding is not None}
            if body.embedding is not None and dims and len(body.embedding) not in dims:
                raise ApiError(  # the scene's objects hold another dimension: a conflict
                    409,
                    f"embedding: {len(body.embedding)} numbers, but the scene's embeddings "
                    f"have {min(dims)} (every embedding of a scene has one dimension)",
                )
            return session.add_object(obj, body.seen_at)

        return edit(run)

    @routes.patch(
        "/api/objects/{object_id}",
        summary="Move an object",
        responses=error_replies(404, *BODY_WRITE),
    )
    def patch_object(object_id: str, body: ObjectMove) -> dict[str, Any]:
        """It moved. A move to another area, or further than the store's move distance,
        makes its answers stale and it is asked about again. The position must be on the
        map (inside the scene's areas and furniture, with a margin)."""

        def run() -> Any:
            check_object(object_id)
            return session.move_object(object_id, body.x, body.y, body.area, body.seen_at)

        return edit(run)

    @routes.delete(
        "/api/objects/{object_id}",
        summary="Remove an object",
        responses=error_replies(403, 404, 409, 422),
    )
    def delete_object(object_id: str, seen_at: SeenAt | None = None) -> dict[str, Any]:
        """It is gone: out of the questions, the ownership table and resolve."""

        def run() -> Any:
            check_object(object_id)
            if len(session.scene.objects) == 1:
                raise ApiError(409, "the last object cannot be removed (a scene needs one)")
            return session.remove_object(object_id, seen_at)

        return edit(run)

    @routes.post(
        "/api/objects/{object_id}/owner",
        summary="Change an object's owner",
        responses=error_replies(404, *BODY_WRITE),
    )
    def post_owner(object_id: str, body: OwnerChange, client: Client = None) -> dict[str, Any]:
        """\"This is now Jiro's\": a new answer that supersedes every earlier one."""

        def run() -> Any:
            check_object(object_id)
            check_person(body.responder, "responder")
            return session.change_owner(
                object_id, body.owner, body.responder, body.text, body.seen_at, client=client
            )

        return edit(run)

    return routes

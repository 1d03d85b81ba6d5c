# The request body is made per store, so mypy sees its class as a variable, not a type.
# mypy: disable-error-code="valid-type,attr-defined"
"""Replies to questions of other kinds than "whose is this?": ``POST /api/reply``.

``GET /api/question`` says a question's ``kind`` (docs/kinds.md): a ``whose`` question is
answered with ``POST /api/answer``; a ``confirm-owner`` ("Is the red cup Mei's?"),
``same-owner`` ("... the same person's as the blue book?") or ``which-mine`` ("Mei, which of
these are yours?") question with ``POST /api/reply``, structured (``reply``) or in words
(``text``). The reply is logged as one ``reply`` event (undone by ``POST /api/undo`` as a
whole) and applied as one model update.
"""

from typing import Annotated, Any, Literal

from fastapi import APIRouter
from pydantic import BaseModel, ConfigDict, Field, model_validator

from actowl.app.routes.common import BODY_WRITE, Api, ApiError, Client, Name, Words, error_replies
from actowl.app.routes.models import _one_of
from actowl.engine.settings import SUBSET_SIZE_MAX
from actowl.scenes.scene import Scene


def reply_model(scene: Scene) -> type[BaseModel]:
    """The body of ``POST /api/reply`` for a store's scene (owners and words named)."""
    Owner = _one_of(*scene.owners)
    Word = _one_of(*scene.answer_words)
    Structured = Literal["yes", "no", "same", "different", "unknown"]

    class ReplyIn(BaseModel):
        """The reply to a question of ``kind`` about ``objects`` (as ``GET /api/question``
        gave them): ``reply`` (yes/no, same/different, the list of the objects that are
        ``owner``'s, or unknown) or ``text`` (in words, e.g. "no, it's Taro's" or "the
        first two")."""

        # exactly one of reply and text, in the schema too (a client sees which bodies fit)
        model_config = ConfigDict(
            extra="forbid",
            json_schema_extra={
                "oneOf": [
                    {"required": [name], "properties": {name: {"not": {"type": "null"}}}}
                    for name in ("reply", "text")
                ]
            },
        )

        kind: Literal["confirm-owner", "same-owner", "which-mine"]
        objects: list[Name] = Field(
            ..., min_length=1, max_length=SUBSET_SIZE_MAX, json_schema_extra={"uniqueItems": True}
        )
        owner: Word = Field(..., description="The owner asked about (which-mine: the person).")
        reference: Name | None = Field(None, description="Same-owner's answered object.")
        responder: Owner | None = Field(None, description="Who replies (an owner).")
        reply: Structured | Annotated[list[Name], Field(max_length=SUBSET_SIZE_MAX)] | None = None
        text: Words | None = None

        @model_validator(mode="after")
        def _reply_or_text(self) -> Any:
            if (self.reply is None) == (self.text is None):
                raise ValueError("give 'reply' (structured) or 'text', not both")
            return self

    return ReplyIn


def router(api: Api, routes: APIRouter | None = None) -> APIRouter:
    """``POST /api/reply``, made on ``routes`` (default: a new :class:`~fastapi.APIRouter`)."""
    routes = APIRouter() if routes is None else routes
    session = api.session
    ReplyIn = reply_model(session.scene)

    @routes.post(
        "/api/reply",
        summary="Reply to a question of another kind",
        responses=error_replies(404, 409, *BODY_WRITE),
        response_model=dict[str, Any],
    )
    def post_reply(body: ReplyIn, client: Client = None) -> dict[str, Any]:
        """Log the reply to a confirm-owner, same-owner or which-mine question.

        The reply says what it was understood as (``effect``: tell, skip for "I don't know",
        none when not understood — nothing learned, the question comes again), the objects
        told as the owner's (``named``) and those said not to be (``denied``), the updated
        ownership and the next question. 404 for an unknown object, 409 for a reply that does
        not fit a question of its kind (an object of a which-mine reply that was not asked about, a
        which-mine reply from another person than the one asked)."""

        def run() -> dict[str, Any]:
            for o in [*body.objects, *([body.reference] if body.reference else [])]:
                api.check_object(o)
            if len(set(body.objects)) != len(body.objects):
                raise ApiError(422, "objects: each object once")
            if body.kind != "which-mine" and len(body.objects) != 1:
                raise ApiError(409, f"objects: a {body.kind} question is about one object")
            if body.kind == "same-owner" and body.reference is None:
                raise ApiError(409, "reference: a same-owner question needs the answered object")
            if body.kind == "which-mine" and body.responder != body.owner:
                raise ApiError(409, "responder: a which-mine question is answered by its owner")
            outcome = session.reply(
                body.kind, list(body.objects), owner=body.owner, responder=body.responder,
                reply=body.reply, text=body.text, reference=body.reference, client=client,
            )  # fmt: skip
            return {
                "effect": outcome.effect,
                "reply": outcome.reply,
                "named": outcome.named,
                "denied": outcome.denied,
                "confidence": round(outcome.confidence, 6),
                "reason": outcome.reason,
                "seq": outcome.event.seq,
                "ownership": api.ownership_data()["objects"],
                "question": api.question_data(),
            }

        return api.guarded(run)

    return routes

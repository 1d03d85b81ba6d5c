# The request bodies are made per store, so mypy sees their classes as variables, not types.
# mypy: disable-error-code="valid-type,attr-defined,typeddict-item"
"""The request bodies of the API, made for a store's scene (:func:`api_models`)."""

from types import SimpleNamespace
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from actowl.app.resolve import DEFAULT_THRESHOLD
from actowl.app.routes.common import Name, SeenAt, Words
from actowl.app.store import MAX_TEXT
from actowl.scenes.scene import (
    COLORS,
    MAX_EMBEDDING_DIM,
    MAX_EMBEDDING_VALUE,
    SHAPES,
    SIZES,
    Scene,
)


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
        """An undo names no object. The body is ``{}``, or names whose answer to undo."""

        model_config = ConfigDict(extra="forbid")

        responder: Owner | None = Field(
            None, description="Undo this person's last answer or owner change (an owner)."
        )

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
        embedding: (
            list[
                Annotated[
                    float,
                    Field(
                        strict=True,
                        allow_inf_nan=False,
                        ge=-MAX_EMBEDDING_VALUE,
                        le=MAX_EMBEDDING_VALUE,
                    ),
                ]
            ]
            | None
        ) = Field(
            None,
            min_length=1,
            max_length=MAX_EMBEDDING_DIM,
            description="A visual embedding (e.g. CLIP), the dimension of the scene's others.",
        )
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
        responder: Owner | None = Field(
            None, description="Who replies: the question asked of them (an owner)."
        )

    class ProfileIn(BaseModel):
        """A profile statement ("Taro is a student", docs/profiles.md)."""

        model_config = ConfigDict(extra="forbid")

        text: Words = Field(..., description='The statement, e.g. "Taro is a student".')

    class ConfirmIn(BaseModel):
        """The reply to the open confirmation ("So it's Mei's?"): yes, no, or another answer."""

        model_config = ConfigDict(extra="forbid")

        text: Words = Field(..., description='The reply: "yes", "no" or e.g. "no, it\'s Taro\'s".')
        responder: Owner | None = Field(
            None, description="Who replies: the question asked of them (an owner)."
        )

    return SimpleNamespace(
        ProfileIn=ProfileIn,
        ConfirmIn=ConfirmIn,
        ClarifyIn=ClarifyIn,
        AnswerIn=AnswerIn,
        ObjectIn=ObjectIn,
        UndoIn=UndoIn,
        ObjectNew=ObjectNew,
        ObjectMove=ObjectMove,
        OwnerChange=OwnerChange,
        ResolveIn=ResolveIn,
    )

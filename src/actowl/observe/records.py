"""What a robot's perception reports: one detection, one frame of them, one person's position.

These are the values the rest of :mod:`actowl.observe` works on, whatever the source (a ROS 2
bag, :mod:`actowl.observe.sources`; a JSON-lines stream). A JSON line is checked by the
pydantic models :class:`DetectionLine` and :class:`PersonLine`, the one validation of the
format; ``detections.schema.json`` beside this module is their JSON Schema
(:func:`json_schema`, docs/interface.md "Detections as JSON lines").
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

#: The largest coordinate, size or time magnitude taken (metres; seconds since the epoch):
#: beyond it a number is a unit or frame mistake, not a home.
MAX_COORDINATE = 1.0e4
MAX_TIME = 1.0e11
#: The longest class, track id, person id and frame name.
MAX_NAME = 200
#: The longest embedding vector (CLIP and SigLIP give 512 to 1 152).
MAX_EMBEDDING = 4096

#: A box's size as the scene's words (``small``, ``medium``, ``large``): the edge of the cube
#: of the box's volume, in metres, below the first limit is small, at or above the second
#: large, else medium. A phone (0.15 x 0.07 x 0.01 m, edge 0.05) and a cup (0.08 x 0.08 x
#: 0.1, 0.09) are small; a book (0.24 x 0.17 x 0.03, 0.11), a bottle (0.07 x 0.07 x 0.25,
#: 0.11) and a ball (0.22) medium; a chair (0.5 x 0.5 x 0.9, 0.61) large.
SIZE_LIMITS = (0.1, 0.35)

#: Where the JSON Schema of a line is shipped.
SCHEMA_FILE = Path(__file__).with_name("detections.schema.json")

Coordinate = Annotated[float, Field(ge=-MAX_COORDINATE, le=MAX_COORDINATE, allow_inf_nan=False)]
Extent = Annotated[float, Field(ge=0.0, le=MAX_COORDINATE, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, max_length=MAX_NAME)]
Time = Annotated[float, Field(ge=0.0, le=MAX_TIME, allow_inf_nan=False)]


class DetectionLine(BaseModel):
    """One detection as a JSON line. Lines with the same ``time`` (and frame) are one frame."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, frozen=True)

    kind: Literal["detection"] = "detection"
    time: Time = Field(description="Seconds since the epoch (UTC) the frame was taken.")
    class_: Name = Field(alias="class", description="Class name, or a class id of --labels.")
    x: Coordinate = Field(description="Map-frame x (metres).")
    y: Coordinate = Field(description="Map-frame y (metres).")
    z: Coordinate | None = Field(None, description="Map-frame z (metres); not used.")
    score: float = Field(1.0, ge=0.0, le=1.0, allow_inf_nan=False)
    frame: Name | None = Field(None, description="The position's frame (header.frame_id).")
    bbox: tuple[Extent, Extent, Extent] | None = Field(
        None, description="Box size (metres, x y z)."
    )
    size: Literal["large", "medium", "small"] | None = None
    color: Literal["red", "blue", "yellow", "green", "black", "white"] | None = None
    shape: Literal["round", "square", "triangle"] | None = None
    track: Name | None = Field(None, description="The detector's tracking id.")
    embedding: list[Annotated[float, Field(allow_inf_nan=False)]] | None = Field(
        None, min_length=1, max_length=MAX_EMBEDDING, description="Appearance embedding."
    )

    @field_validator("embedding")
    @classmethod
    def _not_zero(cls, value: list[float] | None) -> list[float] | None:
        if value is not None and not any(value):
            raise ValueError("an embedding must not be all zeros")
        return value


class PersonLine(BaseModel):
    """One person's position as a JSON line (``kind: person``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    kind: Literal["person"]
    time: Time
    id: Name = Field(description="The person tracker's id (mapped to an owner by --people).")
    x: Coordinate
    y: Coordinate
    z: Coordinate | None = None
    frame: Name | None = None


@dataclass(frozen=True, slots=True)
class Detection:
    """One detection in the map frame, checked (:class:`DetectionLine`'s rules)."""

    class_: str
    x: float
    y: float
    score: float = 1.0
    size: str | None = None
    color: str | None = None
    shape: str | None = None
    track: str | None = None
    embedding: np.ndarray | None = None  # shape (E,), unit length


@dataclass(frozen=True, slots=True)
class Frame:
    """The detections of one moment (one Detection3DArray; JSON lines of one ``time``)."""

    time: float
    frame_id: str | None
    detections: tuple[Detection, ...]
    where: str = ""  # the input's place for messages: "line 12", "message 3"


@dataclass(frozen=True, slots=True)
class Person:
    """One person's position at one moment."""

    time: float
    id: str
    x: float
    y: float
    frame_id: str | None = None
    where: str = ""


def unit(vector: Any) -> np.ndarray:
    """The vector scaled to length 1 (for the cosine of two embeddings)."""
    v = np.asarray(vector, dtype=np.float64)
    return v / float(np.linalg.norm(v))


def size_word(extent: tuple[float, float, float] | None) -> str | None:
    """The scene's size word of a box of the given extent (metres; :data:`SIZE_LIMITS`);
    None when there is no box or one of its sizes is 0 (a detector that gives none)."""
    if extent is None or min(extent) <= 0.0:
        return None
    edge = (extent[0] * extent[1] * extent[2]) ** (1.0 / 3.0)
    small, large = SIZE_LIMITS
    return "small" if edge < small else "large" if edge >= large else "medium"


def detection_of(line: DetectionLine, class_name: str) -> Detection:
    """The :class:`Detection` of a checked line, its class already mapped; its size is the
    line's ``size`` word, else the word of its ``bbox`` (:func:`size_word`)."""
    emb = None if line.embedding is None else unit(line.embedding)
    size = line.size if line.size is not None else size_word(line.bbox)
    return Detection(class_name, line.x, line.y, line.score, size, line.color,
                     line.shape, line.track, emb)  # fmt: skip


def finite(*values: float) -> bool:
    return all(math.isfinite(v) and abs(v) <= MAX_COORDINATE for v in values)


def json_schema() -> dict[str, Any]:
    """The JSON Schema of one line: a detection or a person."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "actowl observe: one JSON line",
        "description": "A detection (kind 'detection', the default) or a person's position "
        "(kind 'person'), in the map frame. Lines with the same time form one frame; times "
        "never decrease.",
        "oneOf": [{"$ref": "#/$defs/DetectionLine"}, {"$ref": "#/$defs/PersonLine"}],
        "$defs": {
            "DetectionLine": DetectionLine.model_json_schema(by_alias=True),
            "PersonLine": PersonLine.model_json_schema(),
        },
    }


def schema_text() -> str:
    """:func:`json_schema` as the shipped file holds it."""
    return json.dumps(json_schema(), indent=2, sort_keys=True) + "\n"

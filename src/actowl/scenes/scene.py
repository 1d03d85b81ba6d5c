"""Scene files: the objects a robot has seen, the people who may own them, and the areas.

A scene is written in YAML or JSON (docs/interface.md §1). :func:`load_scene` validates it
completely before any work starts and raises :class:`SceneError` carrying one line per
problem, each naming the object and the field, so that the command line can print them and
exit with status 2.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, field_validator

COLORS: tuple[str, ...] = ("red", "blue", "yellow", "green", "black", "white")
SIZES: tuple[str, ...] = ("large", "medium", "small")
SHAPES: tuple[str, ...] = ("round", "square", "triangle")
SHARED = "shared"
#: Words an owner may not be called: ``shared`` and ``unknown`` are answer words of their own
#: (a shared object; an answer that was not understood).
RESERVED_NAMES: tuple[str, ...] = (SHARED, "unknown")
#: The largest coordinate (metres, in absolute value) any scene, edit or import may use.
MAX_COORDINATE = 1.0e4
#: How far (metres) beyond the map's extent an object may lie or move; the map's extent is the
#: bounding box of its areas and furniture (else of its objects), widened by its own span too.
MAP_MARGIN = 10.0
#: Upper limits on what a scene may ask the model to hold (the work grows with each).
MAX_OWNERS = 64
#: Twice the building size the engine is measured at (10 000 objects, docs/method.md): the
#: read-out and the answer predictive hold (R, N, L) arrays, ~1 GiB at R = 100 and 20 000
#: objects, within a 2 GiB budget; beyond that a scene is refused before any is allocated.
MAX_OBJECTS = 20_000
MAX_AREAS = 256
MAX_FURNITURE = 2000
MAX_CONCEPTS = 128
MAX_POSITION_COMPONENTS = 128
#: The largest modality weight (an exponent on a log-likelihood).
MAX_WEIGHT = 1.0e3
#: An owner's profile (``profiles``, docs/profiles.md): the longest free text, the longest
#: tag (a role, an interest), the most interests, and the age groups a profile may name.
MAX_PROFILE_TEXT = 300
MAX_PROFILE_TAG = 40
MAX_PROFILE_INTERESTS = 16
AGE_GROUPS: tuple[str, ...] = ("child", "teen", "adult", "senior")
#: The most numbers an object's ``embedding`` may hold (CLIP and SigLIP give 512 to 1 152;
#: the largest common image encoders 4 096), and the largest of them in absolute value.
MAX_EMBEDDING_DIM = 4096
MAX_EMBEDDING_VALUE = 1.0e6


class SceneError(ValueError):
    """A scene (or an answer file) that breaks the contract.

    Parameters
    ----------
    problems : list of str
        One human-readable line per problem, each naming the object and field.
    """

    def __init__(self, problems: Sequence[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


def check_number(value: Any, *, limit: float = MAX_COORDINATE) -> float:
    """A finite number within ``±limit`` as a float; text, booleans and the rest are refused.

    The one rule for every number of a scene, an edit, an API body and an import (a number
    given as text, ``"nan"`` or a 400-digit integer is a mistake, not a number).

    Raises
    ------
    ValueError
        With the reason, for the caller to name the field.
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"must be a number, not {type(value).__name__} {_short(value)}")
    if isinstance(value, int) and abs(value) > limit:
        raise ValueError(f"must be within ±{limit:g}")
    number = float(value)
    if not math.isfinite(number):
        raise ValueError("must be a finite number")
    if abs(number) > limit:
        raise ValueError(f"must be within ±{limit:g}")
    return number


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _weight(value: Any) -> float:
    number = check_number(value, limit=MAX_WEIGHT)
    if number < 0:
        raise ValueError("must be a finite number >= 0")
    return number


def _text(value: Any) -> str:
    if not isinstance(value, str):
        raise ValueError(f"must be text, not {type(value).__name__} {_short(value)}")
    return value


#: A coordinate (metres), a modality weight, a piece of text: checked by the functions above.
Coordinate = Annotated[float, BeforeValidator(check_number)]
WeightValue = Annotated[float, BeforeValidator(_weight)]
Text = Annotated[str, BeforeValidator(_text)]


def check_embedding(value: Any) -> tuple[float, ...] | None:
    """An object's embedding as a tuple of floats: a list of 1 to :data:`MAX_EMBEDDING_DIM`
    finite numbers within ±:data:`MAX_EMBEDDING_VALUE` (None: the object has none).

    The one rule for an embedding of a scene, an API body and a detection; the first bad
    entry is named, so that one mistake gives one line.

    Raises
    ------
    ValueError
        With the reason, for the caller to name the field.
    """
    if value is None:
        return None
    if isinstance(value, str | bytes) or not isinstance(value, Sequence):
        raise ValueError(f"must be a list of numbers, not {type(value).__name__} {_short(value)}")
    if not 1 <= len(value) <= MAX_EMBEDDING_DIM:
        raise ValueError(f"must hold 1 to {MAX_EMBEDDING_DIM} numbers, not {len(value)}")
    out = []
    for j, v in enumerate(value):
        try:
            out.append(check_number(v, limit=MAX_EMBEDDING_VALUE))
        except ValueError as exc:
            raise ValueError(f"entry {j} {exc}") from None
    return tuple(out)


Embedding = Annotated[tuple[float, ...] | None, BeforeValidator(check_embedding)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False)


class Area(_Strict):
    """A named region; objects in it share one position distribution i_n."""

    name: Text
    box: tuple[Coordinate, Coordinate, Coordinate, Coordinate]  # xmin, ymin, xmax, ymax

    def contains(self, x: float, y: float) -> bool:
        xmin, ymin, xmax, ymax = self.box
        return xmin <= x <= xmax and ymin <= y <= ymax

    @property
    def center(self) -> tuple[float, float]:
        xmin, ymin, xmax, ymax = self.box
        return ((xmin + xmax) / 2.0, (ymin + ymax) / 2.0)


class Furniture(_Strict):
    """A landmark the robot can name in a question ("on the desk in the bedroom")."""

    name: Text
    category: Text
    x: Coordinate
    y: Coordinate
    area: Text | None = None


class Weights(_Strict):
    """Modality weights: exponents on the log-likelihoods (docs/method.md)."""

    position: WeightValue = 1.0
    attribute: WeightValue = 1.0
    answer: WeightValue = 5.0
    use: WeightValue = 1.0
    #: None: 1, as the other modalities (written only when given).
    embedding: WeightValue | None = None


class ModelOverrides(_Strict):
    concepts: int | None = Field(default=None, ge=1, le=MAX_CONCEPTS, strict=True)
    position_components: int | None = Field(
        default=None, ge=1, le=MAX_POSITION_COMPONENTS, strict=True
    )
    weights: Weights | None = None


def _tag(value: Any) -> str:
    """A profile tag: one line of 1 to :data:`MAX_PROFILE_TAG` characters, folded to lower case
    with single spaces ("Night  Nurse" -> "night nurse")."""
    text = " ".join(_text(value).split()).lower()
    if not 0 < len(text) <= MAX_PROFILE_TAG:
        raise ValueError(f"must be 1 to {MAX_PROFILE_TAG} characters, not {_short(value)}")
    return text


Tag = Annotated[str, BeforeValidator(_tag)]


class Profile(_Strict):
    """Who an owner is (docs/profiles.md): free text and optional structured tags."""

    text: Text = Field(default="", max_length=MAX_PROFILE_TEXT)
    role: Tag | None = None
    age_group: Tag | None = None
    interests: tuple[Tag, ...] = Field(default=(), max_length=MAX_PROFILE_INTERESTS)

    @field_validator("text")
    @classmethod
    def _one_line(cls, value: str) -> str:
        return " ".join(value.split())

    @field_validator("age_group")
    @classmethod
    def _age(cls, value: str | None) -> str | None:
        return _choice(value, AGE_GROUPS, "age group")

    @property
    def empty(self) -> bool:
        return not (self.text or self.role or self.age_group or self.interests)


class SceneObject(_Strict):
    id: Text
    class_: Text = Field(alias="class")
    x: Coordinate
    y: Coordinate
    color: Text | None = None
    size: Text | None = None
    shape: Text | None = None
    area: Text | None = None
    owner: Text | tuple[Text, ...] | None = None
    seen: tuple[Text, ...] = ()
    #: A visual embedding (e.g. CLIP) of the object, or None; every object of a scene that has
    #: one has the same number of them (docs/scenes.md, "Embeddings").
    embedding: Embedding = None

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    @field_validator("id", "class_")
    @classmethod
    def _not_blank(cls, value: str) -> str:
        if not str(value).strip():
            raise ValueError("must not be empty")
        return value

    @field_validator("color")
    @classmethod
    def _color(cls, value: str | None) -> str | None:
        return _choice(value, COLORS, "colour")

    @field_validator("size")
    @classmethod
    def _size(cls, value: str | None) -> str | None:
        return _choice(value, SIZES, "size")

    @field_validator("shape")
    @classmethod
    def _shape(cls, value: str | None) -> str | None:
        return _choice(value, SHAPES, "shape")

    @field_validator("owner")
    @classmethod
    def _owner(cls, value: str | tuple[str, ...] | None) -> str | tuple[str, ...] | None:
        if isinstance(value, str) and value.strip().lower() == SHARED:
            return SHARED
        if isinstance(value, tuple) and len(value) == 1:
            return value[0]
        return value

    @property
    def position(self) -> tuple[float, float]:
        return (self.x, self.y)


def _choice(value: str | None, allowed: Sequence[str], what: str) -> str | None:
    if value is None:
        return None
    low = value.strip().lower()
    if low not in allowed:
        raise ValueError(f"unknown {what} {value!r} (expected one of {', '.join(allowed)})")
    return low


class Scene(_Strict):
    """A validated scene (docs/interface.md §1)."""

    name: Text
    environment: Text
    owners: tuple[Text, ...] = Field(max_length=MAX_OWNERS)
    relations: dict[str, dict[str, Text]] = Field(default_factory=dict)
    groups: tuple[tuple[Text, ...], ...] = ()
    aliases: dict[str, tuple[Text, ...]] = Field(default_factory=dict)
    profiles: dict[str, Profile] = Field(default_factory=dict)
    areas: tuple[Area, ...] = Field(default=(), max_length=MAX_AREAS)
    furniture: tuple[Furniture, ...] = Field(default=(), max_length=MAX_FURNITURE)
    model: ModelOverrides = Field(default_factory=ModelOverrides)
    objects: tuple[SceneObject, ...] = Field(max_length=MAX_OBJECTS)

    # -- convenience ------------------------------------------------------------------
    @property
    def object_ids(self) -> list[str]:
        return [o.id for o in self.objects]

    @property
    def classes(self) -> list[str]:
        """Classes present, in order of first appearance."""
        return list(dict.fromkeys(o.class_ for o in self.objects))

    @property
    def answer_words(self) -> list[str]:
        """The answer vocabulary: every owner, ``shared``, then every group (W = U + 1 + G).

        Groups are those declared in ``groups`` and those a ground-truth ``owner`` list
        names, each as its label (:meth:`group_label`).
        """
        return [*self.owners, SHARED, *self.group_labels]

    def group_label(self, members: Sequence[str]) -> str:
        """The word for a set of owners: their names in ``owners`` order joined by ``+``."""
        ordered = [o for o in self.owners if o in set(members)]
        return "+".join(ordered)

    @property
    def group_labels(self) -> list[str]:
        labels = [self.group_label(g) for g in self.groups]
        labels += [self.group_label(o.owner) for o in self.objects if isinstance(o.owner, tuple)]
        return list(dict.fromkeys(labels))

    def members(self, word: str) -> tuple[str, ...]:
        """The owners a word stands for: one owner, a group's members, or () for shared."""
        if word == SHARED:
            return ()
        return tuple(word.split("+"))

    def index_of(self, object_id: str) -> int:
        try:
            return self.object_ids.index(object_id)
        except ValueError:
            raise SceneError([f"answers: unknown object {object_id!r}"]) from None

    def object(self, object_id: str) -> SceneObject:
        return self.objects[self.index_of(object_id)]

    def area_of(self, obj: SceneObject) -> Area | None:
        """The declared area of an object, else the first area box that contains it."""
        names = {a.name: a for a in self.areas}
        if obj.area is not None:
            return names[obj.area]
        for area in self.areas:
            if area.contains(obj.x, obj.y):
                return area
        return None

    def bounds(self) -> tuple[float, float, float, float]:
        """Where objects may lie: (xmin, ymin, xmax, ymax), in metres.

        The bounding box of the areas and the furniture (of the objects when there are
        neither), widened on every side by :data:`MAP_MARGIN` plus its own span, and cut to
        ±:data:`MAX_COORDINATE`. Moves and added objects must stay inside the stored scene's
        bounds (:func:`check_position`).
        """
        return map_bounds(
            [a.box for a in self.areas],
            [(f.x, f.y) for f in self.furniture]
            or ([] if self.areas else [o.position for o in self.objects]),
        )

    def ground_truth(self) -> dict[str, str]:
        """Object id → true owner name, group label or ``shared``, for objects that have one."""
        return {
            o.id: (self.group_label(o.owner) if isinstance(o.owner, tuple) else o.owner)
            for o in self.objects
            if o.owner is not None
        }

    def to_dict(self) -> dict[str, Any]:
        """Plain data, in the scene-file form (``class`` key, no empty optionals)."""
        data = self.model_dump(by_alias=True, exclude_none=True, mode="json")
        for key in ("relations", "aliases", "areas", "furniture"):
            if not data.get(key):
                data.pop(key, None)
        profiles = {
            who: {k: v for k, v in p.items() if v not in ("", [], None)}
            for who, p in data.pop("profiles", {}).items()
        }
        if any(profiles.values()):
            data["profiles"] = {who: p for who, p in profiles.items() if p}
        model = data.get("model") or {}
        if not model:
            data.pop("model", None)
        return data


# ------------------------------------------------------------------------------------
# Loading and validation
# ------------------------------------------------------------------------------------
def read_data_file(path: str | Path) -> Any:
    """Read a YAML or JSON file (JSON is YAML, but a JSON parser gives better messages)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError([f"{p}: no such file"]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError([f"{p}: cannot read ({exc})"]) from None
    try:
        if p.suffix.lower() == ".json":
            return json.loads(text)
        return yaml.safe_load(text)
    except json.JSONDecodeError as exc:
        raise SceneError(
            [f"{p}: not valid JSON: line {exc.lineno}, column {exc.colno}: {exc.msg}"]
        ) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).strip().splitlines()[0]
        where = "" if mark is None else f"line {mark.line + 1}, column {mark.column + 1}: "
        raise SceneError([f"{p}: not valid YAML: {where}{problem}"]) from None


def load_scene(source: str | Path | Mapping[str, Any]) -> Scene:
    """Load and validate a scene from a path or from already-parsed data.

    Raises
    ------
    SceneError
        With one message per problem, each naming the object id and the field.
    """
    data = read_data_file(source) if isinstance(source, str | Path) else source
    return scene_from_data(data)


def scene_from_data(data: Any) -> Scene:
    if not isinstance(data, Mapping):
        raise SceneError(
            ["scene: the file must hold a mapping with name, environment, owners, objects"]
        )
    problems: list[str] = []
    try:
        scene = Scene.model_validate(dict(data))
    except ValidationError as exc:
        problems.extend(_describe(err, data) for err in exc.errors())
        scene = None
    problems.extend(_semantic_problems(data))
    problems.extend(_alias_problems(data))
    if problems:
        raise SceneError(list(dict.fromkeys(problems)))
    assert scene is not None
    return scene


def _object_label(data: Mapping[str, Any], index: int) -> str:
    objects = data.get("objects")
    if isinstance(objects, list) and index < len(objects):
        item = objects[index]
        if isinstance(item, Mapping) and isinstance(item.get("id"), str | int):
            return f"objects[{item['id']}]"
    return f"objects[#{index}]"


def _describe(err: Any, data: Mapping[str, Any]) -> str:
    loc = list(err.get("loc", ()))
    msg = err.get("msg", "invalid")
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if err.get("type") == "extra_forbidden":
        msg = "unknown field"
    elif err.get("type") == "missing":
        msg = "required field is missing"
    elif err.get("type") == "too_long":  # pydantic's wording of it differs between versions
        ctx = err.get("ctx") or {}
        msg = f"at most {ctx.get('max_length')} items, not {ctx.get('actual_length')}"
    parts: list[str] = []
    i = 0
    while i < len(loc):
        key = loc[i]
        if key == "objects" and i + 1 < len(loc) and isinstance(loc[i + 1], int):
            parts.append(_object_label(data, loc[i + 1]))
            i += 2
            continue
        if key in ("class_",):
            key = "class"
        parts.append(f"[{key}]" if isinstance(key, int) else str(key))
        i += 1
    where = ".".join(parts).replace(".[", "[") or "scene"
    return f"{where}: {msg}"


def map_bounds(
    boxes: Sequence[Sequence[float]], points: Sequence[tuple[float, float]]
) -> tuple[float, float, float, float]:
    """The bounding box of ``boxes`` and ``points`` widened by :data:`MAP_MARGIN` plus its
    span on every side, within ±:data:`MAX_COORDINATE` (see :meth:`Scene.bounds`)."""
    xs = [v for b in boxes for v in (b[0], b[2])] + [p[0] for p in points]
    ys = [v for b in boxes for v in (b[1], b[3])] + [p[1] for p in points]
    if not xs:
        return (-MAX_COORDINATE, -MAX_COORDINATE, MAX_COORDINATE, MAX_COORDINATE)
    margin = MAP_MARGIN + max(max(xs) - min(xs), max(ys) - min(ys))
    return (
        max(-MAX_COORDINATE, min(xs) - margin),
        max(-MAX_COORDINATE, min(ys) - margin),
        min(MAX_COORDINATE, max(xs) + margin),
        min(MAX_COORDINATE, max(ys) + margin),
    )


def check_position(scene: Scene, x: Any, y: Any, where: str = "") -> tuple[float, float]:
    """(x, y) as floats when they are numbers inside ``scene.bounds()``.

    Raises
    ------
    SceneError
        Naming ``where`` (e.g. ``objects[cup-1]``) and the field.
    """
    prefix = f"{where}." if where else ""
    problems = []
    out = []
    for name, value in (("x", x), ("y", y)):
        try:
            out.append(check_number(value))
        except ValueError as exc:
            problems.append(f"{prefix}{name}: {exc}")
    if problems:
        raise SceneError(problems)
    xmin, ymin, xmax, ymax = scene.bounds()
    if not (xmin <= out[0] <= xmax and ymin <= out[1] <= ymax):
        raise SceneError(
            [
                f"{prefix}x, y: ({out[0]:g}, {out[1]:g}) is off the map (x in "
                f"[{xmin:g}, {xmax:g}], y in [{ymin:g}, {ymax:g}])"
            ]
        )
    return out[0], out[1]


def owner_name_problem(name: str) -> str | None:
    """Why ``name`` cannot be an owner's name (None when it can)."""
    if not name.strip():
        return "an owner's name must not be empty"
    if name != name.strip():
        return f"{name!r} has spaces around it"
    if name.strip().lower() in RESERVED_NAMES:
        return f"{name!r} is reserved (an answer word)"
    if "+" in name:
        return f"{name!r} contains '+', which joins the owners of a group"
    return None


def _semantic_problems(data: Mapping[str, Any]) -> list[str]:
    """Cross-field rules that types alone cannot express."""
    problems: list[str] = []
    owners_raw = data.get("owners")
    owners = [o for o in owners_raw if isinstance(o, str)] if isinstance(owners_raw, list) else []
    if isinstance(owners_raw, list):
        if not owners_raw:
            problems.append("owners: must list at least one owner")
        seen: dict[str, str] = {}
        for name in owners:
            why = owner_name_problem(name)
            if why is not None:
                problems.append(f"owners: {why}")
            key = name.strip().lower()
            if key in seen:
                problems.append(f"owners: {name!r} is listed twice (as {seen[key]!r})")
            seen.setdefault(key, name)
    owner_set = set(owners)
    relations = data.get("relations")
    if isinstance(relations, Mapping):
        for who, rel in relations.items():
            if who not in owner_set:
                problems.append(f"relations[{who}]: {who!r} is not in owners")
            if isinstance(rel, Mapping):
                for word, target in rel.items():
                    if isinstance(target, str) and target not in owner_set:
                        problems.append(f"relations[{who}].{word}: {target!r} is not in owners")
    profiles = data.get("profiles")
    if isinstance(profiles, Mapping):
        for who in profiles:
            if who not in owner_set:
                problems.append(f"profiles[{who}]: {who!r} is not in owners")
    elif profiles is not None:
        problems.append("profiles: must map an owner to their profile")
    groups = data.get("groups")
    if isinstance(groups, list):
        for j, group in enumerate(groups):
            if isinstance(group, list):
                problems.extend(_group_problems(group, owner_set, f"groups[#{j}]", declared=True))
    area_names: set[str] = set()
    areas = data.get("areas")
    if isinstance(areas, list):
        for j, area in enumerate(areas):
            if not isinstance(area, Mapping):
                continue
            area_name = area.get("name")
            if isinstance(area_name, str):
                if area_name in area_names:
                    problems.append(f"areas[{area_name}]: declared twice")
                area_names.add(area_name)
            box = area.get("box")
            if isinstance(box, list) and len(box) == 4 and all(_is_number(v) for v in box):
                if box[0] > box[2] or box[1] > box[3]:
                    problems.append(
                        f"areas[{area_name or j}].box: must be [xmin, ymin, xmax, ymax] with min <= max"
                    )
    furniture = data.get("furniture")
    if isinstance(furniture, list):
        for j, item in enumerate(furniture):
            if isinstance(item, Mapping):
                area = item.get("area")
                if isinstance(area, str) and area not in area_names:
                    label = item.get("name") if isinstance(item.get("name"), str) else f"#{j}"
                    problems.append(f"furniture[{label}].area: {area!r} is not a declared area")
    objects = data.get("objects")
    if isinstance(objects, list):
        if not objects:
            problems.append("objects: must list at least one object")
        ids: set[str] = set()
        bounds = _bounds_of(data)
        for j, obj in enumerate(objects):
            if not isinstance(obj, Mapping):
                continue
            label = _object_label(data, j)
            oid = obj.get("id")
            if isinstance(oid, str):
                if oid in ids:
                    problems.append(f"{label}.id: duplicate id {oid!r}")
                ids.add(oid)
            x_raw, y_raw = obj.get("x"), obj.get("y")
            if bounds is not None and _is_number(x_raw) and _is_number(y_raw):
                x, y = check_number(x_raw), check_number(y_raw)
                xmin, ymin, xmax, ymax = bounds
                if not (xmin <= x <= xmax and ymin <= y <= ymax):
                    problems.append(
                        f"{label}.x, y: ({x:g}, {y:g}) is far off the map of areas and furniture"
                        f" (x in [{xmin:g}, {xmax:g}], y in [{ymin:g}, {ymax:g}])"
                    )
            owner = obj.get("owner")
            if (
                isinstance(owner, str)
                and owner.strip().lower() != SHARED
                and owner not in owner_set
            ):
                problems.append(f"{label}.owner: {owner!r} is not in owners (or 'shared')")
            if isinstance(owner, list):
                problems.extend(_group_problems(owner, owner_set, f"{label}.owner"))
            sightings = obj.get("seen")
            if isinstance(sightings, list):
                for who in sightings:
                    if isinstance(who, str) and who not in owner_set:
                        problems.append(f"{label}.seen: {who!r} is not in owners")
            area = obj.get("area")
            if isinstance(area, str) and area not in area_names:
                problems.append(f"{label}.area: {area!r} is not a declared area")
        problems.extend(_embedding_problems(data, objects))
    return problems


def _embedding_problems(data: Mapping[str, Any], objects: list[Any]) -> list[str]:
    """Every ``embedding`` of a scene has the dimension of the first one (some objects may have
    none: their embedding is not observed)."""
    first: tuple[str, int] | None = None
    for j, obj in enumerate(objects):
        emb = obj.get("embedding") if isinstance(obj, Mapping) else None
        if not isinstance(emb, list) or not 1 <= len(emb) <= MAX_EMBEDDING_DIM:
            continue
        label = _object_label(data, j)
        if first is None:
            first = (label, len(emb))
        elif len(emb) != first[1]:
            return [
                f"{label}.embedding: {len(emb)} numbers, but {first[0]}.embedding has "
                f"{first[1]} (every embedding of a scene has one dimension)"
            ]
    return []


def _is_number(value: Any) -> bool:
    try:
        check_number(value)
    except ValueError:
        return False
    return True


def _bounds_of(data: Mapping[str, Any]) -> tuple[float, float, float, float] | None:
    """:func:`map_bounds` of the valid areas and furniture of raw scene data (None: neither)."""
    boxes = []
    areas, furniture = data.get("areas"), data.get("furniture")
    for area in areas if isinstance(areas, list) else []:
        box = area.get("box") if isinstance(area, Mapping) else None
        if isinstance(box, list) and len(box) == 4 and all(_is_number(v) for v in box):
            boxes.append([float(v) for v in box])
    points = []
    for item in furniture if isinstance(furniture, list) else []:
        if isinstance(item, Mapping) and _is_number(item.get("x")) and _is_number(item.get("y")):
            points.append((float(item["x"]), float(item["y"])))
    if not boxes and not points:
        return None
    return map_bounds(boxes, points)


#: Words an alias may never be (answer words of every scene).
RESERVED_ALIASES = frozenset(RESERVED_NAMES)


def _alias_problems(data: Mapping[str, Any]) -> list[str]:
    """``aliases``: owner -> other names for them ("Dad", "太郎"), each naming one owner only.

    An alias is a non-empty string without ``+``; ignoring case and surrounding spaces it is
    never ``shared`` or ``unknown``, never another owner's name and never an alias of
    another owner.
    """
    aliases = data.get("aliases")
    if aliases is None:
        return []
    if not isinstance(aliases, Mapping):
        return ["aliases: must map an owner to a list of other names for them"]
    owners_raw = data.get("owners")
    owners = [o for o in owners_raw if isinstance(o, str)] if isinstance(owners_raw, list) else []
    problems: list[str] = []
    taken: dict[str, str] = {o.strip().casefold(): o for o in owners}
    for who, names in aliases.items():
        if who not in owners:
            problems.append(f"aliases[{who}]: {who!r} is not in owners")
            continue
        if not isinstance(names, list) or not names:
            problems.append(f"aliases[{who}]: must be a non-empty list of names")
            continue
        for name in names:
            if not isinstance(name, str) or not name.strip():
                problems.append(f"aliases[{who}]: {name!r} is not a name (a non-empty string)")
                continue
            key = name.strip().casefold()
            if key in RESERVED_ALIASES or "+" in key:
                problems.append(f"aliases[{who}]: {name!r} is reserved (shared, unknown, '+')")
            elif taken.get(key, who) != who:
                problems.append(f"aliases[{who}]: {name!r} already names {taken[key]!r}")
            else:
                taken[key] = who
    return problems


def _group_problems(
    group: list[Any], owner_set: set[str], where: str, *, declared: bool = False
) -> list[str]:
    """What is wrong with a group of owners: two or more different owners, each listed once,
    never all of them (docs/groups.md). An object's ``owner`` list of one name is that owner;
    a group ``declared`` under ``groups`` must have two."""
    out = []
    names = [g for g in group if isinstance(g, str)]
    for name in names:
        if name not in owner_set:
            out.append(f"{where}: {name!r} is not in owners")
    repeated = [n for j, n in enumerate(names) if n in names[:j]]
    if repeated:
        out.append(f"{where}: {repeated[0]!r} is listed twice")
    elif len(set(names)) < 2 and (declared or len(group) != 1):
        out.append(f"{where}: a group needs at least two different owners")
    if owner_set and set(names) == owner_set and len(owner_set) > 1:
        out.append(f"{where}: a group of every owner is 'shared'")
    return out


def normalise_owner(scene: Scene, answer: str | Sequence[str]) -> str:
    """Map a structured answer onto the vocabulary.

    Accepts an owner's name (any case), ``shared``, a group's label (``hanako+taro``, in any
    order) or a list of owners; a group must be one the scene knows (:attr:`Scene.groups` or
    a ground-truth owner list).
    """
    if not isinstance(answer, str):
        names = [normalise_owner(scene, a) for a in answer]
        if len(set(names)) == 1:
            return names[0]
        answer = "+".join(names)
    if "+" in answer:
        parts = [normalise_owner(scene, p) for p in answer.split("+") if p.strip()]
        label = scene.group_label(parts)
        if SHARED not in parts and label in scene.group_labels:
            return label
        if len(set(parts)) == 1:
            return parts[0]
        raise SceneError(
            [f"answer: {answer!r} is not a group this scene knows (declare it in groups)"]
        )
    if answer.strip().lower() == SHARED:
        return SHARED
    for owner in scene.owners:
        if owner == answer or owner.lower() == answer.strip().lower():
            return owner
    raise SceneError([f"answer: {answer!r} is not an owner of this scene (nor 'shared')"])


def owner_named(scene: Scene, name: str) -> str | None:
    """The owner a person's name stands for, or None when it names nobody of the scene.

    The one rule for a person named on the command line or in a request (``ask --as``,
    ``resolve --speaker``, a responder): an owner's name or one of their ``aliases``, ignoring
    case and surrounding spaces (the folding under which the scene keeps names unique).

    Examples
    --------
    >>> scene = load_scene({"name": "s", "environment": "household", "owners": ["hanako"],
    ...                     "aliases": {"hanako": ["Hana"]},
    ...                     "objects": [{"id": "cup-1", "class": "Cup", "x": 0, "y": 0}]})
    >>> owner_named(scene, " Hanako"), owner_named(scene, "hana"), owner_named(scene, "bob")
    ('hanako', 'hanako', None)
    """
    if name in scene.owners:
        return name
    key = name.strip().casefold()
    for owner in scene.owners:
        if owner.strip().casefold() == key:
            return owner
    for owner, names in scene.aliases.items():
        if any(n.strip().casefold() == key for n in names):
            return owner
    return None

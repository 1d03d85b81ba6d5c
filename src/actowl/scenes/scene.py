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
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

COLORS: tuple[str, ...] = ("red", "blue", "yellow", "green", "black", "white")
SIZES: tuple[str, ...] = ("large", "medium", "small")
SHAPES: tuple[str, ...] = ("round", "square", "triangle")
SHARED = "shared"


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


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False)


class Area(_Strict):
    """A named region; objects in it share one position distribution i_n."""

    name: str
    box: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax

    def contains(self, x: float, y: float) -> bool:
        xmin, ymin, xmax, ymax = self.box
        return xmin <= x <= xmax and ymin <= y <= ymax

    @property
    def center(self) -> tuple[float, float]:
        xmin, ymin, xmax, ymax = self.box
        return ((xmin + xmax) / 2.0, (ymin + ymax) / 2.0)


class Furniture(_Strict):
    """A landmark the robot can name in a question ("on the desk in the bedroom")."""

    name: str
    category: str
    x: float
    y: float
    area: str | None = None


class Weights(_Strict):
    """Modality weights: exponents on the log-likelihoods (docs/method.md)."""

    position: float = 1.0
    attribute: float = 1.0
    answer: float = 5.0
    use: float = 1.0


class ModelOverrides(_Strict):
    concepts: int | None = Field(default=None, ge=1)
    position_components: int | None = Field(default=None, ge=1)
    weights: Weights | None = None


class SceneObject(_Strict):
    id: str
    class_: str = Field(alias="class")
    x: float
    y: float
    color: str | None = None
    size: str | None = None
    shape: str | None = None
    area: str | None = None
    owner: str | tuple[str, ...] | None = None
    seen: tuple[str, ...] = ()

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

    @field_validator("x", "y")
    @classmethod
    def _finite(cls, value: float) -> float:
        if not math.isfinite(value):
            raise ValueError("must be a finite number of metres")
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

    name: str
    environment: str
    owners: tuple[str, ...]
    relations: dict[str, dict[str, str]] = Field(default_factory=dict)
    groups: tuple[tuple[str, ...], ...] = ()
    aliases: dict[str, tuple[str, ...]] = Field(default_factory=dict)
    areas: tuple[Area, ...] = ()
    furniture: tuple[Furniture, ...] = ()
    model: ModelOverrides = Field(default_factory=ModelOverrides)
    objects: tuple[SceneObject, ...]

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


def _semantic_problems(data: Mapping[str, Any]) -> list[str]:
    """Cross-field rules that types alone cannot express."""
    problems: list[str] = []
    owners_raw = data.get("owners")
    owners = [o for o in owners_raw if isinstance(o, str)] if isinstance(owners_raw, list) else []
    if isinstance(owners_raw, list):
        if not owners_raw:
            problems.append("owners: must list at least one owner")
        seen: set[str] = set()
        for name in owners:
            if name in seen:
                problems.append(f"owners: {name!r} is listed twice")
            seen.add(name)
            if name.strip().lower() == SHARED:
                problems.append(f"owners: {name!r} is reserved for shared objects")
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
    groups = data.get("groups")
    if isinstance(groups, list):
        for j, group in enumerate(groups):
            if isinstance(group, list):
                problems.extend(_group_problems(group, owner_set, f"groups[#{j}]"))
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
            if (
                isinstance(box, list)
                and len(box) == 4
                and all(isinstance(v, int | float) for v in box)
            ):
                if not all(math.isfinite(v) for v in box):
                    problems.append(f"areas[{area_name or j}].box: must be finite")
                elif box[0] > box[2] or box[1] > box[3]:
                    problems.append(
                        f"areas[{area_name or j}].box: must be [xmin, ymin, xmax, ymax] with min <= max"
                    )
    objects = data.get("objects")
    if isinstance(objects, list):
        if not objects:
            problems.append("objects: must list at least one object")
        ids: set[Any] = set()
        for j, obj in enumerate(objects):
            if not isinstance(obj, Mapping):
                continue
            label = _object_label(data, j)
            oid = obj.get("id")
            if oid in ids:
                problems.append(f"{label}.id: duplicate id {oid!r}")
            ids.add(oid)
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
    model = data.get("model")
    if isinstance(model, Mapping) and isinstance(model.get("weights"), Mapping):
        for key, value in model["weights"].items():
            if isinstance(value, int | float) and (not math.isfinite(value) or value < 0):
                problems.append(f"model.weights.{key}: must be a finite number >= 0")
    return problems


#: Words an alias may never be (answer words of every scene).
RESERVED_ALIASES = frozenset({SHARED, "unknown"})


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


def _group_problems(group: list[Any], owner_set: set[str], where: str) -> list[str]:
    out = []
    names = [g for g in group if isinstance(g, str)]
    for name in names:
        if name not in owner_set:
            out.append(f"{where}: {name!r} is not in owners")
    if len(set(names)) < 2 and len(group) != 1:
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

"""Procedural scenes: households in the Gazebo small house and laboratories with desks.

:func:`generate_scene` builds plain scene data (docs/interface.md §1) from a handful of knobs, with
all randomness drawn from one ``np.random.default_rng(seed)``, so the same arguments always
give the same scene. :func:`write_scene` validates the data and writes it as YAML or JSON.

Layout
------
There is one area per owner (the owner's home) and one shared area, so the scene has
``owners + 1`` areas and ``model.concepts = model.position_components = owners + 1``.

* ``household``: the shared area is the kitchen of ``data/small_house.json``; the owners'
  areas are the bedroom's sleeping area, the living room, the living room's north bay and the
  bedroom's south area (in that order). With more than four owners these four regions are
  cut into equal cells, as many per region as its floor area warrants.
* ``laboratory``: a meeting space 4 m wide on the west side and a grid of 2.5 m desk cells
  east of it, one desk per owner.

Objects
-------
``round(shared_fraction * objects)`` objects are of shared classes and stand in the shared
area; the others are of owned classes and are dealt to the owners in turn (so every owner has
``objects_owned // owners`` or one more). Exactly ``round(inconsistency * objects_owned)`` owned
objects stand in an area other than their owner's home (another owner's area or the shared
area). Each owned object has its owner's colour with probability ``color_strength``, else one
of the other five colours uniformly; shared objects take a colour typical of their class. Size
and shape follow the class (:data:`CLASS_LOOK`). Coordinates are uniform inside the area box,
kept a margin away from its edges, rounded to millimetres. The object order is shuffled, and
ids are ``<class>-<k>`` numbered per class in that order.

Groups
------
With ``group_fraction > 0`` (at least three owners) the scene declares the groups of two
owners (owner 1 with owner 2, owner 3 with owner 4, ...: :func:`pair_groups`), and
``round(group_fraction * objects_owned)`` owned objects whose owner is in a group become owned
by that group (their ``owner`` is the pair); they keep the place and colour drawn for their
first owner. ``model.concepts`` then counts one concept per group too. The choice comes from
its own generator ``np.random.default_rng([seed, 1])`` after everything else, so a scene with
``group_fraction = 0`` is exactly the scene without groups.

Embeddings
----------
With ``embeddings="owner"`` every object gets an ``embedding`` of ``embedding_dim`` numbers
that carries its owner: each owner (and ``shared``) has a style vector drawn from
N(0, s² I), s = ``embedding_signal``, and an object's embedding is its owner's style plus
N(0, I) noise (a group's object keeps its first owner's). With ``embeddings="noise"`` every
embedding is N(0, I) noise, the same for every owner. The draws come from their own generator
``np.random.default_rng([seed, 2])``, after everything else, so the rest of the scene is
exactly the scene without embeddings. Numbers are rounded to 4 decimals.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from actowl.files import WriteError, write_text

from .scene import COLORS, SHARED, SceneError, load_scene

KINDS: tuple[str, ...] = ("household", "laboratory")
#: What generated embeddings carry (see the module docstring).
EMBEDDING_KINDS: tuple[str, ...] = ("owner", "noise")
DEFAULT_EMBEDDING_DIM = 64
DEFAULT_EMBEDDING_SIGNAL = 0.5

OWNER_NAMES: dict[str, tuple[str, ...]] = {
    "household": (
        "taro", "hanako", "jiro", "yoshiko", "saburo", "akiko", "kenji", "yumi", "hiroshi", "emi",
    ),
    "laboratory": (
        "sato", "suzuki", "takahashi", "tanaka", "ito", "watanabe", "yamamoto", "nakamura",
        "kobayashi", "kato",
    ),
}  # fmt: skip

OWNED_CLASSES: dict[str, tuple[str, ...]] = {
    "household": (
        "Cup", "Book", "Backpack", "Glasses", "Laptop", "Pillow", "Toothbrush",
        "Handbag/Satchel", "Smartphone", "Ball", "Bottle",
    ),
    "laboratory": (
        "Backpack", "Bed", "Book", "Bottle", "Chair", "Cup", "Desk", "Handbag/Satchel",
        "Laptop", "Monitor/TV", "Mouse", "Pillow",
    ),
}  # fmt: skip
"""Classes whose commonsense, in that environment, is "someone's own"."""

SHARED_CLASSES: dict[str, tuple[str, ...]] = {
    "household": (
        "Clock", "Potted Plant", "Trash bin Can", "Vase", "Microwave", "Refrigerator",
        "Dining Table", "Sofa",
    ),
    "laboratory": (
        "Clock", "Dining Table", "Printer", "Potted Plant", "Refrigerator", "Trash bin Can",
    ),
}  # fmt: skip
"""Classes whose commonsense, in that environment, is "everyone's" (the paper's Table 3 for
the laboratory)."""

CLASS_LOOK: dict[str, tuple[str, str, tuple[str, ...]]] = {
    # class: (size, shape, typical colours when shared)
    "Backpack": ("large", "square", ("black", "blue")),
    "Ball": ("medium", "round", ("red", "blue", "yellow")),
    "Bed": ("large", "square", ("white", "blue")),
    "Book": ("medium", "square", ("red", "blue", "green", "white")),
    "Bottle": ("medium", "round", ("blue", "green", "white")),
    "Box": ("medium", "square", ("white", "yellow")),
    "Chair": ("large", "square", ("black", "white")),
    "Clock": ("medium", "round", ("white", "black")),
    "Cup": ("small", "round", ("white", "red", "blue")),
    "Desk": ("large", "square", ("white", "black")),
    "Dining Table": ("large", "square", ("white", "black")),
    "Glasses": ("small", "round", ("black",)),
    "Handbag/Satchel": ("medium", "triangle", ("black", "red")),
    "Laptop": ("medium", "square", ("black", "white")),
    "Microwave": ("large", "square", ("white", "black")),
    "Monitor/TV": ("medium", "square", ("black",)),
    "Mouse": ("small", "round", ("black", "white")),
    "Pillow": ("medium", "square", ("white", "blue")),
    "Potted Plant": ("large", "round", ("green",)),
    "Printer": ("large", "square", ("white", "black")),
    "Refrigerator": ("large", "square", ("white",)),
    "Smartphone": ("small", "square", ("black", "white")),
    "Sofa": ("large", "square", ("blue", "green", "black")),
    "Toothbrush": ("small", "square", ("white", "blue", "green")),
    "Trash bin Can": ("medium", "round", ("black", "white")),
    "Vase": ("medium", "triangle", ("white", "blue")),
}
"""Size and shape of every generated class, and the colours a shared one may have."""

DEFAULT_WEIGHTS: dict[str, float] = {"position": 1.0, "attribute": 1.0, "answer": 5.0}

#: The small house's owner regions, in the order owners are given them, and its shared room.
HOUSE_OWNER_REGIONS: tuple[str, ...] = (
    "sleeping_area",
    "living_room",
    "living_room_north_bay",
    "south_area",
)
HOUSE_SHARED_REGION = "kitchen"

#: Small-house furniture categories worth naming in a question.
HOUSE_LANDMARKS: frozenset[str] = frozenset(
    {
        "Bed", "Chair", "Coffee Table", "Desk", "Dining Table", "Kitchen Cabinet", "Monitor/TV",
        "Nightstand", "Refrigerator", "Shelf", "Sofa", "Stove", "TV Cabinet", "Table", "Wardrobe",
    }
)  # fmt: skip

#: The share of owned objects whose class breaks the profile pattern by default (about one
#: in five: a profile that explains most of a person's things, not all of them).
PROFILE_BREAK = 0.2

LAB_MEETING_WIDTH = 4.0  # metres, the meeting space on the west side
LAB_DESK_CELL = 2.5  # metres, side of a desk cell
LAB_MIN_HEIGHT = 8.0  # metres, the room is at least this deep (north-south)


# ------------------------------------------------------------------------------------
# Public API
# ------------------------------------------------------------------------------------
def generate_scene(
    kind: str,
    *,
    owners: int,
    objects: int,
    seed: int,
    color_strength: float = 0.8,
    inconsistency: float = 0.1,
    shared_fraction: float = 0.25,
    name: str | None = None,
    group_fraction: float = 0.0,
    profiles: str = "none",
    profile_break: float = PROFILE_BREAK,
    embeddings: str | None = None,
    embedding_dim: int | None = None,
    embedding_signal: float | None = None,
) -> dict[str, Any]:
    """Generate a scene as plain data, valid for :func:`actowl.scenes.scene.load_scene`.

    Parameters
    ----------
    kind : {"household", "laboratory"}
        The environment; it picks the layout, the owner names and the class lists.
    owners : int
        Number of owners U >= 1.
    objects : int
        Number of objects N >= 1.
    seed : int
        Seed of the one generator ``np.random.default_rng(seed)`` all draws come from.
    color_strength : float in [0, 1]
        Probability that an owned object has its owner's preferred colour.
    inconsistency : float in [0, 1]
        Fraction of owned objects placed outside their owner's home area.
    shared_fraction : float in [0, 1]
        Fraction of objects that are of shared classes (placed in the shared area).
    name : str, optional
        Scene name; default ``generated-<kind>-u<U>-n<N>-s<seed>``.
    group_fraction : float in [0, 1]
        Fraction of owned objects owned by a group of two owners (see the module docstring);
        needs at least three owners. 0 (default) gives no groups.
    profiles : {"none", "informative", "uninformative", "misleading"}
        Owner profiles (a role each, from ``data/profile_table.yaml``; see
        :func:`add_profiles`). ``none`` (default) gives none.
    profile_break : float in [0, 1]
        With profiles: the share of owned objects whose class breaks the pattern.
    embeddings : {"owner", "noise"}, optional
        Give every object an ``embedding`` that carries its owner, or pure noise (see the
        module docstring); None (default): no embeddings.
    embedding_dim : int, optional
        Its dimension, 1 to 4096 (default 64); only with ``embeddings``.
    embedding_signal : float, optional
        s, the spread of the owners' styles against the unit noise, in [0, 10] (default
        0.5); only with ``embeddings="owner"``.

    Returns
    -------
    dict
        Scene data with keys name, environment, owners, areas, furniture, model, objects;
        every object has class, x, y, color, size, shape, area and owner.

    Raises
    ------
    SceneError
        If an argument is out of range (one line per problem).
    """
    _check_arguments(kind, owners, objects, seed, color_strength, inconsistency, shared_fraction)
    _check_groups(owners, group_fraction)
    _check_embeddings(embeddings, embedding_dim, embedding_signal)
    rng = np.random.default_rng(seed)
    owner_names = owner_names_for(kind, owners)
    if kind == "household":
        owner_areas, shared_area = household_areas(owners)
    else:
        owner_areas, shared_area = laboratory_areas(owners)
    areas = [*owner_areas, shared_area]
    palette = preferred_colors(owners, rng)

    n_shared = round(shared_fraction * objects)
    n_owned = objects - n_shared
    owner_of = rng.permutation(np.arange(n_owned) % owners)
    home = owner_of.copy()  # area index of each owned object (owner u's home is area u)
    n_moved = round(inconsistency * n_owned)
    if n_moved:
        moved = rng.choice(n_owned, size=n_moved, replace=False)
        # any area but the home: draw from len(areas) - 1 and skip the home index
        other = rng.integers(0, len(areas) - 1, size=n_moved)
        home[moved] = other + (other >= owner_of[moved])

    records: list[dict[str, Any]] = []
    owned_classes = OWNED_CLASSES[kind]
    for j in range(n_owned):
        cls = owned_classes[rng.integers(len(owned_classes))]
        favourite = palette[owner_of[j]]
        if rng.random() < color_strength:
            color = favourite
        else:
            others = [c for c in COLORS if c != favourite]
            color = others[rng.integers(len(others))]
        area = areas[home[j]]
        records.append(_object(cls, color, area, owner_names[owner_of[j]], rng))
    shared_classes = SHARED_CLASSES[kind]
    for _ in range(n_shared):
        cls = shared_classes[rng.integers(len(shared_classes))]
        typical = CLASS_LOOK[cls][2]
        color = typical[rng.integers(len(typical))]
        records.append(_object(cls, color, shared_area, SHARED, rng))
    order = rng.permutation(len(records))
    objects_out = _number([records[i] for i in order])

    data: dict[str, Any] = {
        "name": name if name is not None else f"generated-{kind}-u{owners}-n{objects}-s{seed}",
        "environment": kind,
        "owners": owner_names,
        "areas": [{"name": a["name"], "box": list(a["box"])} for a in areas],
        "furniture": _furniture(kind, areas),
        "model": {
            "concepts": owners + 1,
            "position_components": len(areas),
            "weights": dict(DEFAULT_WEIGHTS),
        },
        "objects": objects_out,
    }
    if group_fraction > 0:
        _make_groups(data, n_owned, float(group_fraction), np.random.default_rng([seed, 1]))
    if profiles != "none":
        add_profiles(data, profiles, profile_break, np.random.default_rng([seed, 2]))
    if embeddings is not None:
        _add_embeddings(
            data,
            embeddings,
            DEFAULT_EMBEDDING_DIM if embedding_dim is None else int(embedding_dim),
            DEFAULT_EMBEDDING_SIGNAL if embedding_signal is None else float(embedding_signal),
            np.random.default_rng([seed, 2]),
        )
    return data


#: The kinds of profile household :func:`add_profiles` makes.
PROFILE_KINDS: tuple[str, ...] = ("none", "informative", "uninformative", "misleading")
#: A class is typical of a role when the table's ratio for it is at least this.
TYPICAL_RATIO = 4.0


def profile_roles() -> list[str]:
    """The roles of the shipped profile table, sorted (a generated owner takes one each)."""
    from actowl.language.profiles import default_table

    return sorted({name for (k, name) in default_table().ratios if k == "roles"})


def add_profiles(
    data: dict[str, Any], kind: str, profile_break: float, rng: np.random.Generator
) -> None:
    """Give every owner a role of the profile table and re-draw the owned objects' classes.

    Each owner gets a different role (drawn without replacement; the table must have as
    many). Every owned object of one owner takes, with probability ``1 − profile_break``,
    a class typical of a role (table ratio ≥ :data:`TYPICAL_RATIO`), else a class typical
    of any of the household's roles (the pattern broken):

    * ``informative``: the role is the owner's own;
    * ``misleading``: it is the next owner's (owner k's objects follow owner k+1's role),
      so every profile points at another owner's objects;
    * ``uninformative``: any of the household's roles, drawn independently of the owner.

    Positions and colours stay as drawn; ids are given again (``<class>-<k>``). Group-owned
    objects keep their class. Draws come from ``rng`` alone (the caller's own generator),
    so the objects' places are those of the scene without profiles.
    """
    from actowl.language.profiles import default_table

    if kind not in PROFILE_KINDS:
        raise SceneError([f"profiles: {kind!r} is not one of {', '.join(PROFILE_KINDS)}"])
    if not (isinstance(profile_break, int | float) and 0.0 <= profile_break <= 1.0):
        raise SceneError([f"profile_break: {profile_break!r} must be in [0, 1]"])
    table = default_table()
    roles = profile_roles()
    owners = list(data["owners"])
    if len(owners) > len(roles):
        problem = f"profiles: at most {len(roles)} owners (one role of the table each)"
        raise SceneError([f"{problem}, not {len(owners)}"])
    chosen = [roles[i] for i in rng.permutation(len(roles))[: len(owners)]]
    typical = {
        r: sorted(c for c, v in table.ratios[("roles", r)].items() if v >= TYPICAL_RATIO)
        for r in chosen
    }
    pool = sorted({c for r in chosen for c in typical[r]})
    names = {c: c.title() for c in pool}
    objects = []
    for obj in data["objects"]:
        obj = {k: v for k, v in obj.items() if k != "id"}
        owner = obj.get("owner")
        if isinstance(owner, str) and owner in owners:
            k = owners.index(owner)
            role = {
                "informative": chosen[k],
                "misleading": chosen[(k + 1) % len(owners)],
                "uninformative": chosen[int(rng.integers(len(chosen)))],
            }[kind]
            if rng.random() < profile_break:
                cls = pool[int(rng.integers(len(pool)))]
            else:
                cls = typical[role][int(rng.integers(len(typical[role])))]
            obj["class"] = names[cls]
        objects.append(obj)
    data["objects"] = _number(objects)
    data["profiles"] = {u: {"role": r} for u, r in zip(owners, chosen, strict=True)}
    data["name"] = f"{data['name']}-{kind}"


def _add_embeddings(
    data: dict[str, Any], kind: str, dim: int, signal: float, rng: np.random.Generator
) -> None:
    """Give every object an ``embedding`` (the module docstring's "Embeddings")."""
    objects = data["objects"]
    words = [*data["owners"], SHARED]
    styles = rng.normal(0.0, signal, size=(len(words), dim))
    noise = rng.normal(0.0, 1.0, size=(len(objects), dim))
    for obj, e in zip(objects, noise, strict=True):
        if kind == "owner":
            owner = obj["owner"]
            e = e + styles[words.index(owner[0] if isinstance(owner, list) else owner)]
        obj["embedding"] = [round(float(v), 4) for v in e]


def _check_embeddings(kind: Any, dim: Any, signal: Any) -> None:
    from .scene import MAX_EMBEDDING_DIM

    problems = []
    if kind is not None and kind not in EMBEDDING_KINDS:
        problems.append(
            f"generate: embeddings must be one of {', '.join(EMBEDDING_KINDS)}, not {kind!r}"
        )
    if dim is not None:
        if kind is None:
            problems.append("generate: embedding_dim needs embeddings (owner or noise)")
        elif isinstance(dim, bool) or not isinstance(dim, int | np.integer):
            problems.append(f"generate: embedding_dim must be a whole number, not {dim!r}")
        elif not 1 <= dim <= MAX_EMBEDDING_DIM:
            problems.append(
                f"generate: embedding_dim must be in [1, {MAX_EMBEDDING_DIM}], not {dim}"
            )
    if signal is not None:
        ok = isinstance(signal, int | float | np.floating) and not isinstance(signal, bool)
        if kind != "owner":
            problems.append("generate: embedding_signal needs embeddings='owner' (noise has none)")
        elif not ok or not (0.0 <= float(signal) <= 10.0):
            problems.append(
                f"generate: embedding_signal must be a number in [0, 10], not {signal!r}"
            )
    if problems:
        raise SceneError(problems)


def pair_groups(owner_names: Sequence[str]) -> list[list[str]]:
    """Groups of two: owners 1+2, 3+4, ... (an odd last owner stays alone)."""
    names = list(owner_names)
    return [names[i : i + 2] for i in range(0, len(names) - 1, 2)]


def _make_groups(
    data: dict[str, Any], n_owned: int, fraction: float, rng: np.random.Generator
) -> None:
    """Declare :func:`pair_groups` and give ``round(fraction * n_owned)`` objects to them."""
    groups = pair_groups(data["owners"])
    group_of = {name: g for g in groups for name in g}
    eligible = [j for j, o in enumerate(data["objects"]) if o["owner"] in group_of]
    count = min(round(fraction * n_owned), len(eligible))
    chosen = sorted(int(j) for j in rng.choice(len(eligible), size=count, replace=False))
    for j in chosen:
        obj = data["objects"][eligible[j]]
        obj["owner"] = list(group_of[obj["owner"]])
    keys = list(data)
    data["groups"] = [list(g) for g in groups]
    data["model"]["concepts"] = len(data["owners"]) + 1 + len(groups)
    order = [*keys[: keys.index("owners") + 1], "groups", *keys[keys.index("owners") + 1 :]]
    reordered = {k: data[k] for k in order}
    data.clear()
    data.update(reordered)


def _check_groups(owners: Any, group_fraction: Any) -> None:
    ok = isinstance(group_fraction, int | float | np.floating) and not isinstance(
        group_fraction, bool
    )
    if not ok or not (0.0 <= float(group_fraction) <= 1.0):
        raise SceneError(
            [f"generate: group_fraction must be a number in [0, 1], not {group_fraction!r}"]
        )
    if group_fraction > 0 and isinstance(owners, int | np.integer) and owners < 3:
        raise SceneError(
            ["generate: group_fraction needs at least 3 owners (a group of every owner is shared)"]
        )


def write_scene(data: Mapping[str, Any], path: str | Path) -> Path:
    """Validate scene data and write it: JSON if the name ends in ``.json``, else YAML.

    YAML is written block style with one flow mapping per object and area (one line each),
    so generated files read like the bundled ones. Output is deterministic.

    Raises
    ------
    SceneError
        If the data is not a valid scene, or the file cannot be written.
    """
    load_scene(data)
    p = Path(path)
    if p.suffix.lower() == ".json":
        text = json.dumps(data, indent=2, ensure_ascii=False) + "\n"
    else:
        text = yaml.safe_dump(
            dict(data),
            sort_keys=False,
            default_flow_style=None,
            allow_unicode=True,
            width=1_000_000,
        )
    try:  # written beside the target and renamed over it when whole: a failure leaves it
        write_text(p, text)
    except WriteError as exc:  # names the cause, and says the old file is left as it was
        raise SceneError([str(exc)]) from None
    except OSError as exc:
        raise SceneError([f"{p}: cannot write ({exc.strerror or exc})"]) from None
    return p


# ------------------------------------------------------------------------------------
# Owners and colours
# ------------------------------------------------------------------------------------
def owner_names_for(kind: str, owners: int) -> list[str]:
    """The first ``owners`` names of the environment's list, then the list again with 2, 3, ..."""
    base = OWNER_NAMES[kind]
    return [
        base[u % len(base)] + ("" if u < len(base) else str(u // len(base) + 1))
        for u in range(owners)
    ]


def preferred_colors(owners: int, rng: np.random.Generator) -> list[str]:
    """Each owner's colour: a random order of the six colours, repeated when owners > 6."""
    perm = [COLORS[i] for i in rng.permutation(len(COLORS))]
    return [perm[u % len(perm)] for u in range(owners)]


# ------------------------------------------------------------------------------------
# Areas
# ------------------------------------------------------------------------------------
@cache
def small_house() -> dict[str, Any]:
    """The bundled ``data/small_house.json`` (rooms, zones, furniture of the Gazebo house)."""
    text = resources.files("actowl").joinpath("data/small_house.json").read_text("utf-8")
    return json.loads(text)


def house_regions() -> dict[str, tuple[float, float, float, float]]:
    """Every room interior and zone of the small house, as ``name -> (xmin, ymin, xmax, ymax)``."""
    regions: dict[str, tuple[float, float, float, float]] = {}
    for room in small_house()["rooms"]:
        b = room["interior"]
        regions[room["name"]] = (b["xmin"], b["ymin"], b["xmax"], b["ymax"])
        for zone in room.get("zones", ()):
            regions[zone["name"]] = (zone["xmin"], zone["ymin"], zone["xmax"], zone["ymax"])
    return regions


def household_areas(owners: int) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """One area per owner inside the small house's living regions, and the kitchen.

    With up to four owners each gets a whole region (:data:`HOUSE_OWNER_REGIONS` in order);
    with more, all four regions are used and each is cut into equal cells, the number of
    cells per region proportional to its floor area (largest remainder, at least one).
    """
    regions = house_regions()
    if owners <= len(HOUSE_OWNER_REGIONS):
        owner_areas = [
            {"name": r, "box": _round_box(regions[r])} for r in HOUSE_OWNER_REGIONS[:owners]
        ]
    else:
        boxes = [regions[r] for r in HOUSE_OWNER_REGIONS]
        counts = _apportion([(b[2] - b[0]) * (b[3] - b[1]) for b in boxes], owners)
        owner_areas = []
        for region, box, count in zip(HOUSE_OWNER_REGIONS, boxes, counts, strict=True):
            for j, cell in enumerate(split_box(box, count), start=1):
                label = region if count == 1 else f"{region}_{j}"
                owner_areas.append({"name": label, "box": _round_box(cell)})
    shared = {"name": HOUSE_SHARED_REGION, "box": _round_box(regions[HOUSE_SHARED_REGION])}
    return owner_areas, shared


def laboratory_areas(owners: int) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """A grid of desk cells (one per owner) east of a meeting space 4 m wide."""
    cols = math.ceil(math.sqrt(owners))
    rows = math.ceil(owners / cols)
    height = max(LAB_MIN_HEIGHT, rows * LAB_DESK_CELL)
    cell_h = height / rows
    owner_areas = []
    for u in range(owners):
        r, c = divmod(u, cols)
        x0 = LAB_MEETING_WIDTH + c * LAB_DESK_CELL
        y0 = height - (r + 1) * cell_h
        box = (x0, y0, x0 + LAB_DESK_CELL, y0 + cell_h)
        owner_areas.append({"name": f"desk_{u + 1}", "box": _round_box(box)})
    shared = {"name": "meeting_space", "box": _round_box((0.0, 0.0, LAB_MEETING_WIDTH, height))}
    return owner_areas, shared


def split_box(
    box: tuple[float, float, float, float], count: int
) -> list[tuple[float, float, float, float]]:
    """Cut a box into ``count`` cells: near-square rows, each row cut into equal columns."""
    xmin, ymin, xmax, ymax = box
    w, h = xmax - xmin, ymax - ymin
    rows = min(count, max(1, round(math.sqrt(count * h / w))))
    per_row = [count // rows + (1 if r < count % rows else 0) for r in range(rows)]
    cells = []
    for r, n in enumerate(per_row):
        y0, y1 = ymin + r * h / rows, ymin + (r + 1) * h / rows
        for c in range(n):
            cells.append((xmin + c * w / n, y0, xmin + (c + 1) * w / n, y1))
    return cells


def _apportion(sizes: Sequence[float], total: int) -> list[int]:
    """Split ``total`` >= len(sizes) into integer parts proportional to sizes, each >= 1."""
    counts = [1] * len(sizes)
    rest = total - len(sizes)
    share = [rest * s / sum(sizes) for s in sizes]
    floors = [math.floor(v) for v in share]
    counts = [c + f for c, f in zip(counts, floors, strict=True)]
    left = total - sum(counts)
    by_remainder = sorted(range(len(sizes)), key=lambda i: (-(share[i] - floors[i]), i))
    for i in by_remainder[:left]:
        counts[i] += 1
    return counts


def _round_box(box: Sequence[float]) -> list[float]:
    return [round(float(v), 3) for v in box]


# ------------------------------------------------------------------------------------
# Objects and furniture
# ------------------------------------------------------------------------------------
def _object(
    cls: str, color: str, area: Mapping[str, Any], owner: str, rng: np.random.Generator
) -> dict[str, Any]:
    x, y = _uniform_in(area["box"], rng)
    size, shape, _ = CLASS_LOOK[cls]
    return {
        "class": cls,
        "x": x,
        "y": y,
        "color": color,
        "size": size,
        "shape": shape,
        "area": area["name"],
        "owner": owner,
    }


def _uniform_in(box: Sequence[float], rng: np.random.Generator) -> tuple[float, float]:
    """A point uniform in the box shrunk by a margin (0.3 m, at most a quarter of a side)."""
    xmin, ymin, xmax, ymax = box
    margin = min(0.3, 0.25 * (xmax - xmin), 0.25 * (ymax - ymin))
    x = rng.uniform(xmin + margin, xmax - margin)
    y = rng.uniform(ymin + margin, ymax - margin)
    return round(float(x), 3), round(float(y), 3)


def _slug(cls: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", cls.lower()).strip("-")


def _number(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Give ids ``<class-slug>-<k>``, k counting per class from 1, ``id`` first."""
    seen: dict[str, int] = {}
    out = []
    for rec in records:
        slug = _slug(rec["class"])
        seen[slug] = seen.get(slug, 0) + 1
        out.append({"id": f"{slug}-{seen[slug]}", **rec})
    return out


def _furniture(kind: str, areas: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Landmarks: small-house furniture inside the areas, or the laboratory's desks and tables."""
    out: list[dict[str, Any]] = []
    if kind == "household":
        used: dict[str, int] = {}
        for item in small_house()["furniture"]:
            if item["category"] not in HOUSE_LANDMARKS:
                continue
            where = _area_containing(areas, item["x"], item["y"])
            if where is None:
                continue
            base = item["category"].lower()
            used[base] = used.get(base, 0) + 1
            label = base if used[base] == 1 else f"{base} {used[base]}"
            out.append(
                {"name": label, "category": item["category"], "x": item["x"], "y": item["y"],
                 "area": where}
            )  # fmt: skip
        return out
    for area in areas[:-1]:
        cx, cy = _center(area["box"])
        number = area["name"].removeprefix("desk_")
        out.append({"name": f"desk {number}", "category": "Desk", "x": cx, "y": cy,
                    "area": area["name"]})  # fmt: skip
    meeting = areas[-1]
    xmin, _, _, ymax = meeting["box"]
    cx, cy = _center(meeting["box"])
    out.append({"name": "meeting table", "category": "Dining Table", "x": cx, "y": cy,
                "area": meeting["name"]})  # fmt: skip
    out.append({"name": "printer stand", "category": "Cabinet", "x": round(xmin + 0.6, 3),
                "y": round(ymax - 0.6, 3), "area": meeting["name"]})  # fmt: skip
    return out


def _center(box: Sequence[float]) -> tuple[float, float]:
    return round((box[0] + box[2]) / 2.0, 3), round((box[1] + box[3]) / 2.0, 3)


def _area_containing(areas: Sequence[Mapping[str, Any]], x: float, y: float) -> str | None:
    for area in areas:
        xmin, ymin, xmax, ymax = area["box"]
        if xmin <= x <= xmax and ymin <= y <= ymax:
            return str(area["name"])
    return None


# ------------------------------------------------------------------------------------
# Argument checks
# ------------------------------------------------------------------------------------
def _check_arguments(
    kind: Any,
    owners: Any,
    objects: Any,
    seed: Any,
    color_strength: Any,
    inconsistency: Any,
    shared_fraction: Any,
) -> None:
    problems: list[str] = []
    if kind not in KINDS:
        problems.append(f"generate: kind must be one of {', '.join(KINDS)}, not {kind!r}")
    for label, value in (("owners", owners), ("objects", objects)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
            problems.append(f"generate: {label} must be a whole number >= 1, not {value!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        problems.append(f"generate: seed must be a whole number >= 0, not {seed!r}")
    for label, value in (
        ("color_strength", color_strength),
        ("inconsistency", inconsistency),
        ("shared_fraction", shared_fraction),
    ):
        ok = isinstance(value, int | float | np.floating) and not isinstance(value, bool)
        if not ok or not (0.0 <= float(value) <= 1.0):
            problems.append(f"generate: {label} must be a number in [0, 1], not {value!r}")
    if problems:
        raise SceneError(problems)

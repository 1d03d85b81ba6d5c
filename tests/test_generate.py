"""The scene generator: valid, deterministic, and its knobs do what they say."""

from __future__ import annotations

import json
import math
import re
from collections import Counter, defaultdict

import numpy as np
import pytest
import yaml

from actowl.scenes.generate import (
    CLASS_LOOK,
    OWNED_CLASSES,
    SHARED_CLASSES,
    generate_scene,
    household_areas,
    split_box,
    write_scene,
)
from actowl.scenes.scene import COLORS, SHARED, SceneError, load_scene

KINDS = ("household", "laboratory")


def check_valid(data: dict, kind: str, owners: int, objects: int) -> None:
    s = load_scene(data)
    assert s.environment == kind
    assert len(s.owners) == owners and len(set(s.owners)) == owners
    assert len(s.objects) == objects
    assert len(s.areas) == owners + 1
    assert s.model.concepts == owners + 1
    assert s.model.position_components == len(s.areas)
    for o in s.objects:
        assert None not in (o.color, o.size, o.shape, o.area, o.owner), o.id
        assert s.area_of(o).contains(o.x, o.y), o.id
        size, shape, _ = CLASS_LOOK[o.class_]
        assert (o.size, o.shape) == (size, shape)
        classes = SHARED_CLASSES[kind] if o.owner == SHARED else OWNED_CLASSES[kind]
        assert o.class_ in classes
        assert re.fullmatch(r"[a-z0-9-]+-\d+", o.id)
    # the areas do not overlap (shared edges allowed)
    boxes = [a.box for a in s.areas]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            overlap_x = min(a[2], b[2]) - max(a[0], b[0])
            overlap_y = min(a[3], b[3]) - max(a[1], b[1])
            assert overlap_x <= 1e-9 or overlap_y <= 1e-9


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("owners", [1, 2, 3, 4, 5, 7, 11, 20])
@pytest.mark.parametrize("objects", [1, 2, 9, 60])
def test_valid_over_sizes(kind: str, owners: int, objects: int) -> None:
    for seed in range(3):
        data = generate_scene(kind, owners=owners, objects=objects, seed=seed)
        check_valid(data, kind, owners, objects)


@pytest.mark.parametrize("kind", KINDS)
def test_valid_over_many_seeds_and_knobs(kind: str) -> None:
    rng = np.random.default_rng(123)
    for seed in range(40):
        owners = int(rng.integers(1, 9))
        objects = int(rng.integers(1, 80))
        data = generate_scene(
            kind,
            owners=owners,
            objects=objects,
            seed=seed,
            color_strength=float(rng.random()),
            inconsistency=float(rng.random()),
            shared_fraction=float(rng.random()),
        )
        check_valid(data, kind, owners, objects)


@pytest.mark.parametrize("kind", KINDS)
def test_thousand_objects_twenty_owners(kind: str, tmp_path) -> None:
    # how long this takes is measured by benchmarks/bench_scale.py (generate_s), not here
    data = generate_scene(kind, owners=20, objects=1000, seed=5)
    write_scene(data, tmp_path / "big.yaml")
    check_valid(data, kind, 20, 1000)
    assert load_scene(tmp_path / "big.yaml") == load_scene(data)


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_same_arguments_same_bytes(tmp_path, suffix: str) -> None:
    args = dict(owners=5, objects=73, seed=42, color_strength=0.7, inconsistency=0.2)
    np.random.seed(1)  # noqa: NPY002 -- the global generator must not matter
    a = write_scene(generate_scene("household", **args), tmp_path / f"a{suffix}")
    np.random.seed(2)  # noqa: NPY002
    b = write_scene(generate_scene("household", **args), tmp_path / f"b{suffix}")
    assert a.read_bytes() == b.read_bytes()
    c = write_scene(generate_scene("household", **{**args, "seed": 43}), tmp_path / f"c{suffix}")
    assert a.read_bytes() != c.read_bytes()


def test_written_files_round_trip(tmp_path) -> None:
    data = generate_scene("laboratory", owners=4, objects=30, seed=3, name="lab-4")
    y = write_scene(data, tmp_path / "s.yaml")
    j = write_scene(data, tmp_path / "s.json")
    assert yaml.safe_load(y.read_text()) == data
    assert json.loads(j.read_text()) == data
    assert load_scene(y) == load_scene(j) == load_scene(data)
    assert load_scene(y).name == "lab-4"
    # one object per line in YAML
    lines = [ln for ln in y.read_text().splitlines() if ln.startswith("- {id: ")]
    assert len(lines) == 30


def test_default_name() -> None:
    data = generate_scene("household", owners=3, objects=12, seed=7)
    assert data["name"] == "generated-household-u3-n12-s7"


def home_areas(data: dict) -> dict[str, str]:
    """Owner u's home is the u-th area (the shared area is last)."""
    return {u: data["areas"][i]["name"] for i, u in enumerate(data["owners"])}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("owners", [1, 3, 6, 9])
def test_full_strength_no_inconsistency_one_colour_one_area(kind: str, owners: int) -> None:
    data = generate_scene(
        kind, owners=owners, objects=120, seed=owners, color_strength=1.0, inconsistency=0.0
    )
    home = home_areas(data)
    colours: dict[str, set] = defaultdict(set)
    for o in data["objects"]:
        if o["owner"] == SHARED:
            assert o["area"] == data["areas"][-1]["name"]
            continue
        assert o["area"] == home[o["owner"]]
        colours[o["owner"]].add(o["color"])
    assert all(len(c) == 1 for c in colours.values())
    favourites = [next(iter(colours[u])) for u in data["owners"] if u in colours]
    assert len(set(favourites)) == min(len(favourites), len(COLORS))


def test_zero_strength_never_the_owners_colour() -> None:
    strong = generate_scene("household", owners=4, objects=200, seed=1, color_strength=1.0)
    weak = generate_scene("household", owners=4, objects=200, seed=1, color_strength=0.0)
    favourite = {o["owner"]: o["color"] for o in strong["objects"] if o["owner"] != SHARED}
    for o in weak["objects"]:
        if o["owner"] != SHARED:
            assert o["color"] != favourite[o["owner"]]


@pytest.mark.parametrize("strength", [0.3, 0.6, 0.9])
def test_colour_strength_is_the_match_rate(strength: float) -> None:
    n = 4000
    data = generate_scene(
        "laboratory", owners=4, objects=n, seed=11, color_strength=strength, shared_fraction=0.0
    )
    palette = generate_scene("laboratory", owners=4, objects=n, seed=11, color_strength=1.0)
    favourite = {o["owner"]: o["color"] for o in palette["objects"] if o["owner"] != SHARED}
    hits = sum(o["color"] == favourite[o["owner"]] for o in data["objects"])
    se = math.sqrt(strength * (1 - strength) / n)
    assert abs(hits / n - strength) < 4 * se


@pytest.mark.parametrize("inconsistency", [0.0, 0.1, 0.33, 1.0])
def test_inconsistency_is_the_exact_fraction_moved(inconsistency: float) -> None:
    data = generate_scene("household", owners=5, objects=150, seed=2, inconsistency=inconsistency)
    home = home_areas(data)
    owned = [o for o in data["objects"] if o["owner"] != SHARED]
    moved = [o for o in owned if o["area"] != home[o["owner"]]]
    assert len(moved) == round(inconsistency * len(owned))
    area_names = {a["name"] for a in data["areas"]}
    assert all(o["area"] in area_names for o in moved)
    if inconsistency == 1.0:  # moved objects go to other owners' areas and the shared area
        targets = {o["area"] for o in moved}
        assert data["areas"][-1]["name"] in targets
        assert len(targets) > 2


@pytest.mark.parametrize("fraction", [0.0, 0.25, 0.5, 1.0])
@pytest.mark.parametrize("objects", [1, 10, 101])
def test_shared_fraction(fraction: float, objects: int) -> None:
    data = generate_scene("laboratory", owners=3, objects=objects, seed=4, shared_fraction=fraction)
    shared = [o for o in data["objects"] if o["owner"] == SHARED]
    assert len(shared) == round(fraction * objects)
    assert abs(len(shared) / objects - fraction) <= 0.5 / objects + 1e-12
    assert all(o["area"] == "meeting_space" for o in shared)


def test_owners_get_balanced_counts() -> None:
    data = generate_scene("household", owners=7, objects=100, seed=0, shared_fraction=0.3)
    counts = Counter(o["owner"] for o in data["objects"] if o["owner"] != SHARED)
    assert set(counts) == set(data["owners"])
    assert max(counts.values()) - min(counts.values()) <= 1
    assert sum(counts.values()) == 70


def test_owner_names_extend_with_numbers() -> None:
    data = generate_scene("household", owners=23, objects=30, seed=0)
    names = data["owners"]
    assert names[:3] == ["taro", "hanako", "jiro"]
    assert names[10] == "taro2" and names[20] == "taro3"
    assert len(set(names)) == 23
    lab = generate_scene("laboratory", owners=7, objects=30, seed=0)
    assert lab["owners"] == ["sato", "suzuki", "takahashi", "tanaka", "ito", "watanabe", "yamamoto"]


def test_household_layout_uses_the_small_house() -> None:
    owner_areas, shared = household_areas(3)
    assert [a["name"] for a in owner_areas] == [
        "sleeping_area",
        "living_room",
        "living_room_north_bay",
    ]
    assert shared == {"name": "kitchen", "box": [4.87, -5.5, 9.3, 3.1]}
    many, _ = household_areas(20)
    assert len(many) == 20
    assert {a["name"].rsplit("_", 1)[0] for a in many} == {
        "sleeping_area", "living_room", "living_room_north_bay", "south_area",
    }  # fmt: skip
    data = generate_scene("household", owners=3, objects=10, seed=0)
    cats = {f["category"] for f in data["furniture"]}
    assert {"Bed", "Sofa", "Dining Table", "Refrigerator"} <= cats


def test_split_box_tiles_exactly() -> None:
    for count in range(1, 12):
        cells = split_box((0.0, 0.0, 6.0, 4.0), count)
        assert len(cells) == count
        assert math.isclose(sum((c[2] - c[0]) * (c[3] - c[1]) for c in cells), 24.0)


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"kind": "castle"}, "kind must be one of household, laboratory"),
        ({"owners": 0}, "owners must be a whole number >= 1"),
        ({"objects": 0}, "objects must be a whole number >= 1"),
        ({"objects": 2.5}, "objects must be a whole number >= 1"),
        ({"seed": -1}, "seed must be a whole number >= 0"),
        ({"color_strength": 1.5}, "color_strength must be a number in [0, 1]"),
        ({"inconsistency": -0.1}, "inconsistency must be a number in [0, 1]"),
        ({"shared_fraction": float("nan")}, "shared_fraction must be a number in [0, 1]"),
    ],
)
def test_bad_arguments_give_one_line_errors(kwargs: dict, fragment: str) -> None:
    args = {"kind": "household", "owners": 3, "objects": 10, "seed": 0, **kwargs}
    kind = args.pop("kind")
    with pytest.raises(SceneError) as info:
        generate_scene(kind, **args)
    assert len(info.value.problems) == 1
    assert fragment in info.value.problems[0]
    assert "\n" not in info.value.problems[0]


def test_write_scene_refuses_bad_data_and_paths(tmp_path) -> None:
    data = generate_scene("household", owners=2, objects=5, seed=0)
    bad = {**data, "objects": [{**data["objects"][0], "owner": "nobody"}]}
    with pytest.raises(SceneError, match="not in owners"):
        write_scene(bad, tmp_path / "bad.yaml")
    assert not (tmp_path / "bad.yaml").exists()
    with pytest.raises(SceneError, match="cannot write"):
        write_scene(data, tmp_path / "missing-dir" / "s.yaml")


def test_class_lists_agree_with_the_offline_commonsense() -> None:
    from importlib import resources

    path = resources.files("actowl") / "language" / "commonsense.json"
    assert path.is_file(), "the offline commonsense table is package data"
    table = json.loads(path.read_text())["classes"]
    for kind in KINDS:
        assert all(table[c][kind] >= 0.5 for c in OWNED_CLASSES[kind])
        assert all(table[c][kind] < 0.5 for c in SHARED_CLASSES[kind])
    assert set(CLASS_LOOK) >= {c for k in KINDS for c in OWNED_CLASSES[k] + SHARED_CLASSES[k]}

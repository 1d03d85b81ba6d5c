"""The bundled experiment scenes hold exactly the conditions the paper states."""

from __future__ import annotations

import json
import math
from collections import Counter, defaultdict
from importlib import resources

import pytest

from actowl.scenes.scene import COLORS, SHAPES, SHARED, SIZES, Scene, load_scene

SCENES = resources.files("actowl") / "data" / "scenes"

# users, objects, classes, L, K, weights (position, attribute, answer), environment
EXPECTED = {
    "exp1-small-house": (3, 12, 9, 4, 4, (1.0, 1.0, 5.0), "household"),
    "exp2-small-house": (3, 20, 10, 4, 4, (1.0, 1.0, 5.0), "household"),
    "exp3-laboratory": (7, 48, 18, 8, 8, (1.0, 0.1, 5.0), "laboratory"),
}
PAPER_EXP3_CLASSES = {
    "Backpack", "Bed", "Book", "Bottle", "Chair", "Clock", "Cup", "Desk", "Dining Table",
    "Handbag/Satchel", "Laptop", "Monitor/TV", "Mouse", "Pillow", "Potted Plant", "Printer",
    "Refrigerator", "Trash bin Can",
}  # fmt: skip
PAPER_EXP3_SHARED = {
    "Clock",
    "Dining Table",
    "Printer",
    "Potted Plant",
    "Refrigerator",
    "Trash bin Can",
}
HOUSEHOLD_SHARED = {
    "Clock", "Potted Plant", "Refrigerator", "Trash bin Can", "Dining Table", "Sofa", "Box",
    "Vase", "Microwave",
}  # fmt: skip
HOUSEHOLD_OWNED = {
    "Cup", "Book", "Backpack", "Glasses", "Laptop", "Pillow", "Toothbrush", "Handbag/Satchel",
    "Smartphone", "Ball", "Bottle",
}  # fmt: skip


def scene(name: str) -> Scene:
    with resources.as_file(SCENES / f"{name}.yaml") as path:
        return load_scene(path)


def small_house() -> dict:
    return json.loads((resources.files("actowl") / "data" / "small_house.json").read_text())


def by_owner(s: Scene) -> dict[str, list]:
    groups: dict[str, list] = defaultdict(list)
    for o in s.objects:
        groups[o.owner].append(o)
    return groups


def main_color(objs: list) -> str:
    return Counter(o.color for o in objs).most_common(1)[0][0]


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_counts_match_the_paper(name: str) -> None:
    users, objects, classes, L, K, weights, environment = EXPECTED[name]
    s = scene(name)
    assert s.name == name
    assert s.environment == environment
    assert len(s.owners) == users
    assert len(s.objects) == objects
    assert len(s.classes) == classes
    assert len(s.classes) + len(COLORS) + len(SIZES) + len(SHAPES) == classes + 12
    assert s.model.concepts == L
    assert s.model.position_components == K
    assert len(s.areas) == K
    w = s.model.weights
    assert (w.position, w.attribute, w.answer) == weights


def test_attribute_dimensions_are_the_papers() -> None:
    dims = {n: len(scene(n).classes) + 12 for n in EXPECTED}
    assert dims == {"exp1-small-house": 21, "exp2-small-house": 22, "exp3-laboratory": 30}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_every_object_is_fully_described_and_inside_its_area(name: str) -> None:
    s = scene(name)
    for o in s.objects:
        assert None not in (o.color, o.size, o.shape, o.area, o.owner), o.id
        area = s.area_of(o)
        assert area is not None and area.name == o.area
        assert area.contains(o.x, o.y), o.id
    assert set(s.ground_truth()) == set(s.object_ids)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shared_and_owned_single_and_multi_instance(name: str) -> None:
    s = scene(name)
    owners = {o.owner for o in s.objects}
    assert SHARED in owners and set(s.owners) <= owners
    counts = Counter(o.class_ for o in s.objects)
    assert 1 in counts.values()
    assert max(counts.values()) >= 3
    # furniture landmarks name declared areas
    area_names = {a.name for a in s.areas}
    assert s.furniture and all(f.area in area_names for f in s.furniture)


@pytest.mark.parametrize("name", ["exp1-small-house", "exp2-small-house"])
def test_household_objects_stand_by_real_furniture(name: str) -> None:
    s = scene(name)
    world = small_house()["furniture"]
    for f in s.furniture:
        match = [w for w in world if math.isclose(w["x"], f.x) and math.isclose(w["y"], f.y)]
        assert match and match[0]["category"] == f.category, f.name
    for o in s.objects:
        box = s.area_of(o)
        near = [
            w
            for w in world
            if box.contains(w["x"], w["y"]) and math.hypot(w["x"] - o.x, w["y"] - o.y) <= 1.0
        ]
        assert near, f"{o.id} is not within 1 m of small-house furniture in {o.area}"


@pytest.mark.parametrize("name", ["exp1-small-house", "exp2-small-house"])
def test_household_areas_are_small_house_regions(name: str) -> None:
    regions = {}
    for room in small_house()["rooms"]:
        b = room["interior"]
        regions[room["name"]] = (b["xmin"], b["ymin"], b["xmax"], b["ymax"])
        for z in room.get("zones", ()):
            regions[z["name"]] = (z["xmin"], z["ymin"], z["xmax"], z["ymax"])
    for a in scene(name).areas:
        assert a.box == regions[a.name]


@pytest.mark.parametrize("name", ["exp1-small-house", "exp2-small-house"])
def test_household_relations(name: str) -> None:
    s = scene(name)
    assert s.relations["hanako"]["father"] == "taro"
    assert s.relations["jiro"]["father"] == "taro"
    assert s.relations["hanako"]["brother"] == "jiro"
    assert s.relations["jiro"]["sister"] == "hanako"


def test_exp1_owners_are_consistent_in_colour_and_place() -> None:
    s = scene("exp1-small-house")
    groups = by_owner(s)
    colours = {}
    for owner in s.owners:
        objs = groups[owner]
        assert len({o.color for o in objs}) == 1, owner
        assert len({o.area for o in objs}) == 1, owner
        colours[owner] = objs[0].color
    assert len(set(colours.values())) == 3
    homes = {groups[u][0].area for u in s.owners}
    assert len(homes) == 3
    shared = groups[SHARED]
    assert not {o.color for o in shared} & set(colours.values())
    assert not {o.area for o in shared} & homes
    # three cups of three owners
    cups = [o for o in s.objects if o.class_ == "Cup"]
    assert sorted(o.owner for o in cups) == sorted(s.owners)
    # classes of clear commonsense
    assert {o.class_ for o in shared} <= HOUSEHOLD_SHARED - {"Box"}
    owned = [o for o in s.objects if o.owner != SHARED]
    assert {o.class_ for o in owned} <= HOUSEHOLD_OWNED


def test_exp2_has_owned_boxes_and_contradicting_colours() -> None:
    s = scene("exp2-small-house")
    boxes = [o for o in s.objects if o.class_ == "Box"]
    assert 2 <= len(boxes) <= 3
    assert all(b.owner in s.owners for b in boxes)
    assert len({b.owner for b in boxes}) == len(boxes)
    groups = by_owner(s)
    favourite = {u: main_color(groups[u]) for u in s.owners}
    assert len(set(favourite.values())) == 3
    contradicting = [
        o
        for o in s.objects
        if o.owner in favourite
        and o.color != favourite[o.owner]
        and o.color in set(favourite.values())
    ]
    assert 3 <= len(contradicting) <= 4
    assert {o.id for o in contradicting} == {"glasses-1", "cup-2", "box-2", "book-3"}
    # apart from Box, classes have the commonsense their ground truth says
    for o in s.objects:
        if o.class_ == "Box":
            continue
        expected = HOUSEHOLD_SHARED if o.owner == SHARED else HOUSEHOLD_OWNED
        assert o.class_ in expected, o.id
    # every owner keeps to one area
    for u in s.owners:
        assert len({o.area for o in groups[u]}) == 1


def test_exp3_classes_and_shared_ground_truth_follow_table_3() -> None:
    s = scene("exp3-laboratory")
    assert set(s.classes) == PAPER_EXP3_CLASSES
    shared = [o for o in s.objects if o.owner == SHARED]
    assert {o.class_ for o in shared} == PAPER_EXP3_SHARED
    for o in s.objects:
        assert (o.class_ in PAPER_EXP3_SHARED) == (o.owner == SHARED), o.id
    assert {o.area for o in shared} == {"meeting_space"}


def test_exp3_layout_desks_meeting_space_and_lookalikes() -> None:
    s = scene("exp3-laboratory")
    assert sorted(a.name for a in s.areas) == sorted(
        ["meeting_space"] + [f"desk_{i}" for i in range(1, 8)]
    )
    groups = by_owner(s)
    homes = {}
    for u in s.owners:
        desks = [o for o in groups[u] if o.class_ == "Desk"]
        assert len(desks) == 1, u
        homes[u] = desks[0].area
        assert all(o.area in (homes[u], "meeting_space") for o in groups[u])
    assert len(set(homes.values())) == 7
    left = [o for o in s.objects if o.owner != SHARED and o.area == "meeting_space"]
    assert len(left) == 3
    for cls, colour in (("Laptop", "black"), ("Chair", "black"), ("Desk", "white")):
        objs = [o for o in s.objects if o.class_ == cls]
        assert len(objs) == 7 and {o.color for o in objs} == {colour}
        assert len({o.owner for o in objs}) == 7
    assert {o.color for o in s.objects if o.class_ == "Cup"} == {"white"}


def test_example_scene_still_loads() -> None:
    s = scene("example-small-house")
    assert len(s.objects) == 12


def commonsense_p_owned() -> dict:
    path = resources.files("actowl") / "language" / "commonsense.json"
    assert path.is_file(), "the offline commonsense table is package data"
    return json.loads(path.read_text())["classes"]


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_offline_commonsense_agrees_except_for_the_box(name: str) -> None:
    """Pre-classification is right on every class but exp2's owned Box (the paper's point)."""
    table = commonsense_p_owned()
    s = scene(name)
    env = s.environment
    for o in s.objects:
        called_shared = table[o.class_][env] < 0.5
        if o.class_ == "Box":
            assert called_shared and o.owner != SHARED, o.id
        else:
            assert called_shared == (o.owner == SHARED), o.id

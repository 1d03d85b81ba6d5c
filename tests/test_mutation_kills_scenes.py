"""The scene contract at its edges (docs/interface.md §1, docs/scenes.md): area boxes hold
their edges, every number is a finite number of bounded size, the map's extent, the names
and groups a scene may declare, and the generator's documented layout.

Each test pins a behaviour that a mutant of ``benchmarks/mutants.toml`` (``scene-*``,
``generate-*``) changes.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from actowl.app.store import area_at
from actowl.scenes.generate import generate_scene, household_areas, laboratory_areas
from actowl.scenes.scene import (
    MAX_OWNERS,
    SHARED,
    Area,
    SceneError,
    check_number,
    check_position,
    load_scene,
    normalise_owner,
)

#: One area box (0, 0)-(4, 2), no furniture: the map's extent is the box widened by 10 m plus
#: its span (4 m) on every side, x in [-14, 18], y in [-14, 16].
BASE = {
    "name": "edges",
    "environment": "household",
    "owners": ["taro", "hanako", "jiro"],
    "areas": [{"name": "room", "box": [0.0, 0.0, 4.0, 2.0]}],
    "objects": [
        {"id": "cup-1", "class": "Cup", "x": 1.0, "y": 1.0},
        {"id": "cup-2", "class": "Cup", "x": 3.0, "y": 1.0},
    ],
}


def scene_with(**changes):
    data = copy.deepcopy(BASE)
    data.update(changes)
    return data


def problems_of(data) -> list[str]:
    with pytest.raises(SceneError) as info:
        load_scene(data)
    return info.value.problems


# ------------------------------------------------------------------ area boxes
@pytest.mark.parametrize(
    "point",
    [(0.0, 1.0), (4.0, 1.0), (2.0, 0.0), (2.0, 2.0), (0.0, 0.0), (4.0, 2.0)],
    ids=["lower-x", "upper-x", "lower-y", "upper-y", "lower-corner", "upper-corner"],
)
def test_a_point_on_an_edge_of_an_area_box_is_inside(point):
    x, y = point
    area = Area(name="room", box=(0.0, 0.0, 4.0, 2.0))
    assert area.contains(x, y)
    scene = load_scene(scene_with(objects=[{"id": "cup-1", "class": "Cup", "x": x, "y": y}]))
    assert scene.area_of(scene.objects[0]).name == "room"
    assert area_at(scene, x, y) == "room"


@pytest.mark.parametrize("point", [(-0.001, 1.0), (4.001, 1.0), (2.0, -0.001), (2.0, 2.001)])
def test_a_point_just_outside_an_area_box_is_outside(point):
    assert not Area(name="room", box=(0.0, 0.0, 4.0, 2.0)).contains(*point)


# ------------------------------------------------------------------ numbers
@pytest.mark.parametrize(
    ("value", "why"),
    [
        (float("nan"), "must be a finite number"),
        (float("inf"), "must be a finite number"),
        (True, "must be a number, not bool"),
        (False, "must be a number, not bool"),
        (10**400, "must be within"),
        (-(10**400), "must be within"),
        ("1.5", "must be a number, not str"),
    ],
    ids=["nan", "inf", "true", "false", "huge-int", "huge-negative-int", "text"],
)
def test_only_finite_bounded_numbers_are_numbers(value, why):
    with pytest.raises(ValueError, match=why):
        check_number(value)
    data = scene_with(objects=[{"id": "cup-1", "class": "Cup", "x": value, "y": 1.0}])
    (problem,) = problems_of(data)
    assert problem.startswith("objects[cup-1].x: ") and why in problem


def test_the_largest_coordinate_itself_is_a_number():
    assert check_number(1.0e4) == 1.0e4 and check_number(-(10**4)) == -1.0e4


# ------------------------------------------------------------------ the map's extent
def test_the_map_is_the_boxes_widened_by_the_margin_plus_their_span():
    assert load_scene(BASE).bounds() == (-14.0, -14.0, 18.0, 16.0)
    wide = scene_with(areas=[{"name": "hall", "box": [0.0, 0.0, 30.0, 2.0]}])
    assert load_scene(wide).bounds() == (-40.0, -40.0, 70.0, 42.0)


def test_a_position_on_the_bound_of_the_map_is_on_it():
    scene = load_scene(BASE)
    for x, y in ((-14.0, 1.0), (18.0, 1.0), (1.0, -14.0), (1.0, 16.0), (-14.0, -14.0)):
        assert check_position(scene, x, y, "objects[cup-1]") == (x, y)
    for x, y in ((-14.01, 1.0), (18.01, 1.0), (1.0, -14.01), (1.0, 16.01)):
        with pytest.raises(SceneError, match=r"objects\[cup-1\]\.x, y: .* is off the map"):
            check_position(scene, x, y, "objects[cup-1]")


def test_an_object_far_off_the_map_is_refused_and_one_on_its_bound_accepted():
    far = scene_with(objects=[{"id": "cup-1", "class": "Cup", "x": 100.0, "y": 1.0}])
    (problem,) = problems_of(far)
    assert problem.startswith("objects[cup-1].x, y: (100, 1) is far off the map")
    edge = scene_with(objects=[{"id": "cup-1", "class": "Cup", "x": 18.0, "y": -14.0}])
    assert load_scene(edge).objects[0].position == (18.0, -14.0)


# ------------------------------------------------------------------ names, boxes, ids
@pytest.mark.parametrize(
    ("owners", "fragment"),
    [
        (["taro", "shared"], "'shared' is reserved (an answer word)"),
        (["taro", "Unknown"], "'Unknown' is reserved (an answer word)"),
        (["taro", "hanako+jiro"], "contains '+', which joins the owners of a group"),
        (["taro", "hanako", "Taro"], "'Taro' is listed twice (as 'taro')"),
    ],
)
def test_owner_names_that_cannot_be_owners(owners, fragment):
    problems = problems_of(scene_with(owners=owners))
    assert any(p.startswith("owners: ") and fragment in p for p in problems), problems


def test_at_most_max_owners():
    names = [f"p{j}" for j in range(MAX_OWNERS)]
    assert len(load_scene(scene_with(owners=names)).owners) == MAX_OWNERS
    problems = problems_of(scene_with(owners=[*names, "one_more"]))
    assert any(p.startswith("owners: ") and str(MAX_OWNERS) in p for p in problems), problems


@pytest.mark.parametrize("box", [[4.0, 0.0, 0.0, 2.0], [0.0, 2.0, 4.0, 0.0]], ids=["x", "y"])
def test_an_inverted_area_box_is_refused(box):
    problems = problems_of(scene_with(areas=[{"name": "room", "box": box}]))
    assert "areas[room].box: must be [xmin, ymin, xmax, ymax] with min <= max" in problems


def test_object_ids_are_unique():
    twice = [{"id": "cup-1", "class": "Cup", "x": 1.0, "y": 1.0}] * 2
    assert problems_of(scene_with(objects=twice)) == ["objects[cup-1].id: duplicate id 'cup-1'"]


def test_a_group_of_every_owner_is_shared_not_a_group():
    problems = problems_of(scene_with(groups=[["taro", "hanako", "jiro"]]))
    assert problems == ["groups[#0]: a group of every owner is 'shared'"]
    two = load_scene(scene_with(groups=[["taro", "hanako"]]))
    assert two.group_labels == ["taro+hanako"]


def test_an_alias_names_one_owner_only():
    data = scene_with(aliases={"taro": ["Dad"], "jiro": ["dad"]})
    assert problems_of(data) == ["aliases[jiro]: 'dad' already names 'taro'"]
    ok = load_scene(scene_with(aliases={"taro": ["Dad"], "jiro": ["Jiji"]}))
    assert ok.aliases == {"taro": ("Dad",), "jiro": ("Jiji",)}


def test_a_structured_answer_names_a_declared_group_or_is_refused():
    scene = load_scene(scene_with(groups=[["taro", "hanako"]]))
    assert normalise_owner(scene, "hanako+taro") == "taro+hanako"
    assert normalise_owner(scene, ["hanako", "taro"]) == "taro+hanako"
    assert normalise_owner(scene, "Shared") == SHARED
    with pytest.raises(SceneError, match="'hanako\\+jiro' is not a group this scene knows"):
        normalise_owner(scene, "hanako+jiro")


# ------------------------------------------------------------------ the generator
@pytest.mark.parametrize("kind", ["household", "laboratory"])
def test_generated_objects_keep_the_margin_from_their_area_edges(kind):
    data = generate_scene(kind, owners=6, objects=300, seed=3, inconsistency=0.3)
    boxes = {a["name"]: a["box"] for a in data["areas"]}
    for o in data["objects"]:
        xmin, ymin, xmax, ymax = boxes[o["area"]]
        margin = min(0.3, 0.25 * (xmax - xmin), 0.25 * (ymax - ymin))
        assert xmin + margin - 1e-9 <= o["x"] <= xmax - margin + 1e-9, o
        assert ymin + margin - 1e-9 <= o["y"] <= ymax - margin + 1e-9, o


@pytest.mark.parametrize("owners", [1, 2, 3, 4, 5, 6, 9, 10])
def test_the_laboratory_is_at_least_eight_metres_deep(owners):
    desks, meeting = laboratory_areas(owners)
    assert meeting["box"][0] == 0.0 and meeting["box"][2] == 4.0
    depth = meeting["box"][3] - meeting["box"][1]
    assert depth == max(8.0, np.ceil(owners / np.ceil(np.sqrt(owners))) * 2.5)
    assert all(d["box"][3] <= meeting["box"][3] and d["box"][1] >= 0.0 for d in desks)


@pytest.mark.parametrize("owners", [5, 6, 7, 8, 12])
def test_every_house_region_gets_a_cell_with_more_than_four_owners(owners):
    cells, _ = household_areas(owners)
    assert len(cells) == owners
    regions = {c["name"].rsplit("_", 1)[0] if c["name"][-1].isdigit() else c["name"] for c in cells}
    assert regions == {"sleeping_area", "living_room", "living_room_north_bay", "south_area"}


def test_groups_need_three_owners_and_count_as_concepts():
    with pytest.raises(SceneError, match="group_fraction needs at least 3 owners"):
        generate_scene("household", owners=2, objects=10, seed=0, group_fraction=0.5)
    data = generate_scene("household", owners=5, objects=40, seed=0, group_fraction=0.5)
    assert data["groups"] == [["taro", "hanako"], ["jiro", "yoshiko"]]
    assert data["model"]["concepts"] == 5 + 1 + 2
    assert load_scene(data).model.concepts == 8


@pytest.mark.parametrize("objects", [3, 7, 11])
def test_the_shared_count_is_rounded(objects):
    data = generate_scene("household", owners=2, objects=objects, seed=0, shared_fraction=0.25)
    shared = sum(o["owner"] == SHARED for o in data["objects"])
    assert shared == round(0.25 * objects) == {3: 1, 7: 2, 11: 3}[objects]

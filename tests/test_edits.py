"""One rule for what an edit does to the scene, the same on every path that follows the log.

:func:`~actowl.app.edits.apply_edit` replaced three copies of the rule: the validation's
(:class:`~actowl.app.validation.LogCheck`, the scene before each event), the replay's
(:func:`~actowl.app.edits.apply_edits`, the scene the learner is rebuilt on) and the staleness
tracker's (:class:`~actowl.app.staleness.AnswerTracker`, where each object is). The reference
here is the replay's copy as it was (a plain pass over a list of objects), compared with all
three after every event of random logs: moves (with and without an area), removals, objects
added again, observed use, answers and undos in between.
"""

from __future__ import annotations

import copy
import random
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from actowl.app.edits import EDITS, apply_edit, apply_edits, objects_of
from actowl.app.events import (
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    SEEN_USING,
    UNDO,
    Event,
)
from actowl.app.staleness import AnswerTracker, area_at
from actowl.app.validation import LogCheck, valid_log
from actowl.scenes.scene import Scene, scene_from_data
from test_answer_tracker import SCENE, random_log


def reference_scene(scene: Scene, events: list[Event]) -> Scene:
    """The scene after the edits, one plain pass over a list of objects."""
    data = scene.to_dict()
    objects: list[dict[str, Any]] = [dict(o) for o in data["objects"]]
    for e in events:
        if e.kind == OBJECT_ADDED:
            objects.append(dict(e.data["object"]))
        elif e.kind == OBJECT_MOVED:
            for o in objects:
                if o["id"] == e.object_id:
                    o["x"], o["y"] = float(e.data["x"]), float(e.data["y"])
                    if e.data.get("area") is None:
                        o.pop("area", None)
                    else:
                        o["area"] = e.data["area"]
        elif e.kind == OBJECT_REMOVED:
            objects = [o for o in objects if o["id"] != e.object_id]
        elif e.kind == SEEN_USING:
            for o in objects:
                if o["id"] == e.object_id:
                    o["seen"] = [*o.get("seen", []), e.data["user"]]
    return scene_from_data({**data, "objects": objects})


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 50))
def test_every_path_follows_the_scene_as_the_reference_does(seed: int, n: int) -> None:
    kept, _ = valid_log(SCENE, random_log(random.Random(seed), n))
    check = LogCheck(SCENE)
    tracker = AnswerTracker(SCENE)
    for k, e in enumerate(kept):
        before = check.copy()
        shown = before.scene
        check.apply(e)
        if e.kind == UNDO:  # the tracker walks the log again for an undo
            tracker = AnswerTracker.walk(SCENE, kept[: k + 1])
        else:
            tracker.add(e)
        expected = reference_scene(SCENE, kept[: k + 1])
        assert check.scene == expected
        assert before.scene == shown  # a copy goes on alone
        for o in expected.objects:
            assert tracker.where(o.id) == (o.x, o.y, area_at(SCENE, o.x, o.y, o.area))
        assert set(tracker.objects) == {o.id for o in expected.objects}
    assert apply_edits(SCENE, kept) == reference_scene(SCENE, kept)


def test_an_edit_changes_nothing_it_is_given() -> None:
    objects = objects_of(SCENE)
    frozen = copy.deepcopy(objects)
    oid = next(iter(objects))
    edits = [
        Event(1, OBJECT_MOVED, oid, {"x": 0.5, "y": 0.5, "area": None}, "", ""),
        Event(2, SEEN_USING, oid, {"user": SCENE.owners[0]}, "", ""),
        Event(3, OBJECT_REMOVED, oid, {}, "", ""),
        Event(4, OBJECT_ADDED, "bag-9", {"object": {"id": "bag-9", "class": "Bag"}}, "", ""),
    ]
    for e in edits:
        assert e.kind in EDITS
        after = apply_edit(objects, e)
        assert after is not objects and objects == frozen
    moved = apply_edit(objects, edits[0])
    unplaced = {k: v for k, v in frozen[oid].items() if k != "area"}
    assert moved[oid] == {**unplaced, "x": 0.5, "y": 0.5}
    assert all(moved[k] is objects[k] for k in objects if k != oid)  # the rest are shared


def test_what_is_not_an_edit_of_an_object_there_gives_the_same_objects() -> None:
    objects = objects_of(SCENE)
    for e in (
        Event(1, "answer", "cup-1", {"owner": "taro", "effect": "tell"}, "", ""),
        Event(2, OBJECT_MOVED, "nowhere-1", {"x": 0.0, "y": 0.0}, "", ""),
        Event(3, OBJECT_REMOVED, "nowhere-1", {}, "", ""),
        Event(4, SEEN_USING, None, {"user": "taro"}, "", ""),
    ):
        assert apply_edit(objects, e) is objects
    assert apply_edits(SCENE, []) is SCENE

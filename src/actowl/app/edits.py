"""What the log's events do to the scene: the one rule for an edit, and the relations told.

A scene edit (:data:`EDITS`: an object added, moved, removed, or seen used) changes the
scene's objects, kept here as a mapping of id -> scene-file fields. :func:`apply_edit` is the
one rule, a pure function: every path that follows the scene through the log uses it, the
validation (:class:`~actowl.app.validation.LogCheck`, which needs the scene as it stands
before each event), the replay's scene (:func:`apply_edits`) and the staleness rule
(:class:`~actowl.app.staleness.AnswerTracker`, which needs where each object is).

A relation someone told ("my dad is Taro", :data:`~actowl.app.events.RELATION_SET`) does not
edit the objects; it is added to the scene's relations (:func:`logged_relations`,
:func:`with_logged_relations`) where an answer or an instruction is read.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from actowl.app.events import (
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    PROFILE_SET,
    RELATION_SET,
    SEEN_USING,
    Event,
)
from actowl.scenes.scene import Scene, scene_from_data

#: The event kinds that edit the scene's objects.
EDITS = (OBJECT_ADDED, OBJECT_MOVED, OBJECT_REMOVED, SEEN_USING)
#: A scene's objects: id -> the object's scene-file fields. Never changed in place: an edit
#: gives a new mapping (and a new dict for the object it changes).
Objects = Mapping[str, Mapping[str, Any]]


def objects_of(scene: Scene) -> dict[str, Mapping[str, Any]]:
    """The scene's objects, id -> scene-file fields, in the scene's order."""
    return {str(o["id"]): o for o in scene.to_dict()["objects"]}


def apply_edit(objects: Objects, e: Event) -> Objects:
    """The objects after the event ``e``; ``objects`` itself when ``e`` changes none of them.

    * ``object_added``: the added object's fields (under its id; at the end when it is new);
    * ``object_moved``: ``x`` and ``y`` as floats, and ``area`` as given (None: the object
      has no fixed area);
    * ``object_removed``: the object is gone;
    * ``seen_using``: the user is added to the object's ``seen``.

    Any other kind, and a move, removal or use of an object that is not there, changes
    nothing. ``e`` should be one :class:`~actowl.app.validation.LogCheck` accepts (it
    refuses an object added twice; were one given, its later fields would replace the
    earlier ones). Neither ``objects`` nor the fields in it are changed.
    """
    if e.kind not in EDITS:
        return objects
    oid = e.object_id
    if e.kind == OBJECT_ADDED:
        return {**objects, str(oid): dict(e.data["object"])}
    if oid is None or oid not in objects:
        return objects
    if e.kind == OBJECT_REMOVED:
        return {k: o for k, o in objects.items() if k != oid}
    o = dict(objects[oid])
    if e.kind == OBJECT_MOVED:
        o["x"], o["y"] = float(e.data["x"]), float(e.data["y"])
        if e.data.get("area") is None:
            o.pop("area", None)
        else:
            o["area"] = e.data["area"]
    else:  # SEEN_USING
        o["seen"] = [*o.get("seen", []), e.data["user"]]
    return {**objects, oid: o}


def apply_edits(scene: Scene, events: Iterable[Event]) -> Scene:
    """The scene after the logged object edits (:func:`apply_edit`), validated; ``scene``
    itself when they change nothing. ``events`` should be ones
    :func:`~actowl.app.validation.valid_log` accepts."""
    data = scene.to_dict()
    start = {str(o["id"]): o for o in data["objects"]}
    objects: Objects = start
    for e in events:
        objects = apply_edit(objects, e)
    if objects is start:
        return scene
    return scene_from_data({**data, "objects": list(objects.values())})


def logged_relations(scene: Scene, events: Iterable[Event]) -> dict[str, dict[str, str]]:
    """The scene's ``relations`` with every logged :data:`RELATION_SET` added (later wins)."""
    out = {who: dict(rel) for who, rel in scene.relations.items()}
    for e in events:
        if e.kind == RELATION_SET:
            out.setdefault(str(e.data["who"]), {})[str(e.data["relation"])] = str(e.data["owner"])
    return out


def with_logged_relations(scene: Scene, events: Iterable[Event]) -> Scene:
    """The scene with the relations people told since (``relation_set`` events) added, so an
    instruction ("bring me my dad's mug") reads them as an answer does."""
    relations = logged_relations(scene, events)
    if relations == scene.relations:
        return scene
    return scene_from_data({**scene.to_dict(), "relations": relations})


def with_logged_profiles(scene: Scene, events: Iterable[Event]) -> tuple[Scene, Any]:
    """The scene with the profiles people told (``profile_set`` events, later wins), and the
    owner prior the last of them recorded (None when none was told)."""
    profiles = {who: p.model_dump() for who, p in scene.profiles.items()}
    prior = None
    for e in events:
        if e.kind == PROFILE_SET:
            profiles[str(e.data["who"])] = dict(e.data["profile"])
            prior = e.data["prior"]
    if prior is None:
        return scene, None
    return scene_from_data({**scene.to_dict(), "profiles": profiles}), prior

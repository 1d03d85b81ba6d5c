"""One validation for every event, at every door: a new event, a replay, an import.

:class:`LogCheck` walks a log with the scene as it stands after each event (the scene's
objects follow the one edit rule, :func:`~actowl.app.edits.apply_edit`) and names what is
wrong with the next one: the object exists, coordinates are numbers on the map
(:func:`~actowl.scenes.scene.check_position`), owners and responders are the scene's, texts
are bounded, an undo undoes something. A log written by an older version that holds an event
these rules refuse still opens: :func:`valid_log` leaves the event out of the replay and
names it (``actowl check`` lists them).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping
from typing import Any

from actowl.app.edits import Objects, apply_edit
from actowl.app.errors import StoreError
from actowl.app.events import (
    ANSWER,
    EFFECTS,
    EVENT_KINDS,
    MAX_SOURCE,
    MAX_TEXT,
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    OBJECT_SEEN,
    OWNER_CHANGED,
    PROFILE_SET,
    RELATION_SET,
    REPLY,
    REPLY_KINDS,
    SEEN_USING,
    SKIP,
    UNDO,
    Event,
    answer_like,
    parse_time,
    reply_parts,
)
from actowl.engine.settings import SUBSET_SIZE_MAX
from actowl.scenes.scene import (
    SHARED,
    Scene,
    SceneError,
    check_number,
    check_position,
    scene_from_data,
)


class LogCheck:
    """Walks a log with the scene as it stands after each event, and names what is wrong.

    :meth:`problem` says why an event cannot be applied now (None when it can); :meth:`apply`
    moves on past it. The rules: the object exists (or, for an added one, does not yet and
    is a valid scene object on the map); coordinates are numbers inside the stored scene's
    bounds (:func:`~actowl.scenes.scene.check_position`); areas are declared; owners,
    responders and users are the scene's; texts are text of bounded length; an undo undoes
    an earlier answer, skip or owner change not undone yet.
    """

    def __init__(self, base: Scene):
        self.base = base
        self._base_data = base.to_dict()
        self.objects: Objects = {str(o["id"]): o for o in self._base_data["objects"]}
        self._areas = {a.name for a in base.areas}
        self._scene: Scene | None = base
        self._undoable: set[int] = set()

    def copy(self) -> LogCheck:
        """A check that goes on from here on its own (the objects are shared: an edit never
        changes them in place, :func:`~actowl.app.edits.apply_edit`)."""
        other = copy.copy(self)
        other._undoable = set(self._undoable)
        return other

    @property
    def scene(self) -> Scene:
        """The scene after the events applied so far."""
        if self._scene is None:
            self._scene = scene_from_data(
                {**self._base_data, "objects": list(self.objects.values())}
            )
        return self._scene

    def problem(self, e: Event) -> str | None:
        try:
            self._check(e)
        except SceneError as exc:
            return exc.problems[0]
        except (StoreError, ValueError, TypeError) as exc:
            return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        return None

    def _check(self, e: Event) -> None:
        d = e.data
        if "__damaged__" in d:
            raise StoreError("its data is damaged (not a JSON mapping)")
        if e.kind not in EVENT_KINDS:
            raise StoreError(f"unknown event kind {e.kind!r}")
        parse_time(e.seen)
        oid = e.object_id
        if e.kind == OBJECT_ADDED:
            obj = d.get("object")
            if not isinstance(obj, Mapping) or obj.get("id") != oid or not isinstance(oid, str):
                raise StoreError("the added object is missing or its id differs")
            if oid in self.objects:
                raise SceneError([f"objects[{oid}].id: duplicate id {oid!r}"])
            check_position(self.base, obj.get("x"), obj.get("y"), f"objects[{oid}]")
            scene_from_data({**self._base_data, "objects": [*self.objects.values(), dict(obj)]})
            if "p_owned" in d:
                p = check_number(d["p_owned"], limit=1.0)
                if p < 0:
                    raise StoreError("p_owned must be in [0, 1]")
            if "source" in d:
                self._source(d["source"])
            return
        if e.kind == UNDO:
            target = d.get("undoes")
            if isinstance(target, bool) or not isinstance(target, int):
                raise StoreError("undo: 'undoes' must be the seq of an earlier event")
            if target not in self._undoable:
                raise StoreError(
                    f"undo: event {target} is not an answer, skip or owner change to undo"
                )
            return
        if e.kind == RELATION_SET:
            who, owner, word = d.get("who"), d.get("owner"), d.get("relation")
            for name in (who, owner):
                self._person(name, "relation")
            if who is None or owner is None or who == owner:
                raise SceneError(["relation: needs two different owners"])
            if not isinstance(word, str) or not 1 <= len(" ".join(word.split())) <= 40:
                raise SceneError([f"relation: {word!r} must be a word of 1 to 40 characters"])
            return
        if e.kind == PROFILE_SET:
            from actowl.language.profiles import check_prior
            from actowl.scenes.scene import Profile

            self._person(d.get("who"), "profile")
            try:
                Profile.model_validate(d.get("profile"))
                check_prior(d.get("prior"), self.scene)  # its classes now, added ones too
            except ValueError as exc:
                raise SceneError([f"profile: {str(exc).splitlines()[0]}"]) from None
            return
        if not isinstance(oid, str) or oid not in self.objects:
            raise SceneError([f"answers: unknown object {oid!r}"])
        owners = self.base.owners
        if e.kind == REPLY:
            self._reply(e)
        elif e.kind == ANSWER:
            for key in ("text", "question", "reason"):
                value = d.get(key, "")
                if not isinstance(value, str) or len(value) > MAX_TEXT:
                    raise StoreError(
                        f"answer: {key!r} must be text of at most {MAX_TEXT} characters"
                    )
            effect = d.get("effect")
            if effect not in EFFECTS:
                raise StoreError(f"answer: unknown effect {effect!r}")
            self._person(d.get("responder"), "responder")
            confidence = check_number(d.get("confidence"), limit=1.0)
            if confidence < 0:
                raise StoreError("answer: confidence must be in [0, 1]")
            owner = d.get("owner")
            if not isinstance(owner, str):
                raise StoreError("answer: 'owner' must be text")
            if effect == "tell":
                self._word(owner)
            batch = d.get("batch")
            if batch is not None and (
                isinstance(batch, bool) or not isinstance(batch, int) or not 1 <= batch <= e.seq
            ):
                raise StoreError("answer: 'batch' must be the seq of its batch's first answer")
            if "queued" in d and (d["queued"] is not True or batch is None):
                raise StoreError("answer: 'queued' must be true, with 'batch'")
        elif e.kind == SKIP:
            question = d.get("question", "")
            if not isinstance(question, str) or len(question) > MAX_TEXT:
                raise StoreError(f"skip: 'question' must be text of at most {MAX_TEXT} characters")
        elif e.kind == OWNER_CHANGED:
            owner = d.get("owner")
            if not isinstance(owner, str):
                raise StoreError("owner change: 'owner' must be text")
            self._word(owner)
            self._person(d.get("responder"), "responder")
            text = d.get("text", "")
            if not isinstance(text, str) or len(text) > MAX_TEXT:
                raise StoreError(
                    f"owner change: 'text' must be text of at most {MAX_TEXT} characters"
                )
        elif e.kind == OBJECT_MOVED:
            check_position(self.base, d.get("x"), d.get("y"), f"objects[{oid}]")
            area = d.get("area")
            if area is not None and (not isinstance(area, str) or area not in self._areas):
                raise SceneError([f"objects[{oid}].area: {area!r} is not a declared area"])
        elif e.kind == OBJECT_REMOVED:
            if len(self.objects) == 1:
                raise SceneError(["objects: must list at least one object"])
        elif e.kind == SEEN_USING:
            user = d.get("user")
            if not isinstance(user, str) or user not in owners:
                raise SceneError([f"seen: {user!r} is not in owners"])
        elif e.kind == OBJECT_SEEN:
            check_position(self.base, d.get("x"), d.get("y"), f"objects[{oid}]")
        if "source" in d:
            self._source(d["source"])

    def _source(self, source: Any) -> None:
        if not isinstance(source, str) or not 1 <= len(source) <= MAX_SOURCE:
            raise StoreError(f"'source' must be text of 1 to {MAX_SOURCE} characters")

    def _reply(self, e: Event) -> None:
        """A ``reply``: a known question kind about 1 to SUBSET_SIZE_MAX distinct objects of
        the scene (one for confirm-owner and same-owner, the event's object first), an owner
        or ``shared`` asked about, the reference an object for same-owner, a which-mine
        reply from the person it asks about, the reply one its kind takes (named and denied
        exactly what it says), bounded texts."""
        d = e.data
        kind, objects = d.get("question_kind"), d.get("objects")
        if kind not in REPLY_KINDS:
            raise StoreError(f"reply: unknown question kind {kind!r}")
        if (
            not isinstance(objects, list)
            or not 1 <= len(objects) <= (SUBSET_SIZE_MAX if kind == "which-mine" else 1)
            or not all(isinstance(o, str) for o in objects)
            or len(set(objects)) != len(objects)
            or objects[0] != e.object_id
        ):
            raise StoreError(
                f"reply: 'objects' must list the distinct objects asked about ({kind})"
            )
        for o in objects:
            if o not in self.objects:
                raise SceneError([f"answers: unknown object {o!r}"])
        owner = d.get("owner")
        if not isinstance(owner, str):
            raise StoreError("reply: 'owner' must be text")
        self._word(owner)
        who = d.get("responder")
        self._person(who, "responder")
        ref = d.get("reference")
        if kind == "same-owner":
            if not isinstance(ref, str) or ref not in self.objects or ref in objects:
                raise StoreError("reply: same-owner needs a 'reference', another object")
        elif ref is not None:
            raise StoreError(f"reply: {kind} takes no 'reference'")
        if kind == "which-mine" and who != owner:
            raise StoreError("reply: which-mine is answered by the person it asks about")
        for key in ("text", "question"):
            value = d.get(key, "")
            if not isinstance(value, str) or len(value) > MAX_TEXT:
                raise StoreError(f"reply: {key!r} must be text of at most {MAX_TEXT} characters")
        try:
            confidence = check_number(d.get("confidence"), limit=1.0)
        except ValueError as exc:
            raise StoreError(f"reply: confidence {exc}") from None
        if confidence < 0:
            raise StoreError("reply: confidence must be in [0, 1]")
        effect, reply = d.get("effect"), d.get("reply")
        if effect == "tell" and reply is not None:
            named, denied = reply_parts(kind, objects, reply)
        elif (effect, reply) in (("skip", "unknown"), ("none", None)):
            named, denied = [], []
        else:
            raise StoreError(f"reply: effect {effect!r} does not fit the reply {reply!r}")
        if d.get("named") != named or d.get("denied") != denied:
            raise StoreError("reply: 'named' and 'denied' must be what the reply says")

    def _person(self, who: Any, field: str) -> None:
        if who is not None and (not isinstance(who, str) or who not in self.base.owners):
            raise SceneError([f"{field}: {who!r} is not in owners"])

    def _word(self, word: str) -> None:
        scene = self.scene
        if word != SHARED and word not in scene.owners and word not in scene.group_labels:
            raise SceneError([f"answer: {word!r} is not an owner of this scene (nor 'shared')"])

    def apply(self, e: Event) -> None:
        """Move on past ``e`` (which :meth:`problem` accepted)."""
        objects = apply_edit(self.objects, e)
        if objects is not self.objects:
            self.objects, self._scene = objects, None
        elif e.kind == UNDO:
            self._undoable.discard(int(e.data["undoes"]))
        elif answer_like(e):
            self._undoable.add(e.seq)


def valid_log(base: Scene, events: Iterable[Event]) -> tuple[list[Event], list[str]]:
    """The events :class:`LogCheck` accepts, in order, and one line per event it refuses.

    A store written by an older version may hold an event today's rules refuse (a move far
    off the map); it is left out of the replay, so the store still opens and can be repaired.
    """
    check = LogCheck(base)
    kept, problems = [], []
    for e in events:
        why = check.problem(e)
        if why is None:
            check.apply(e)
            kept.append(e)
        else:
            problems.append(f"event {e.seq} ({e.kind}) is left out: {why}")
    return kept, problems

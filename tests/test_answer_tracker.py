"""The answers' states carried forward one event at a time equal the full recomputation.

:class:`~actowl.app.store.AnswerTracker` applies each new event in time independent of the
log; an undo walks the log again. The reference here is the rule written out as one plain
pass over the whole log (the implementation before the tracker), compared over random event
sequences: answers, skips, owner changes, moves (small, far, to another area), removals,
objects added again, undos of random earlier answers, with and without an age limit.
"""

from __future__ import annotations

import random
from dataclasses import replace
from datetime import UTC, datetime, timedelta

from hypothesis import given, settings
from hypothesis import strategies as st

from actowl.app.store import (
    AGED,
    ANSWER,
    IN_EFFECT,
    MOVED,
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    OWNER_CHANGED,
    REMOVED,
    SEEN_USING,
    SKIP,
    SUPERSEDED,
    UNDO,
    UNDONE,
    AnswerState,
    AnswerTracker,
    Event,
    Store,
    StoreConfig,
    area_at,
    moved_since,
    undoable,
)
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

SCENE = load_scene(bundled_scene_path("example-small-house"))
T0 = datetime(2025, 3, 1, 9, 0, tzinfo=UTC)


def reference_states(scene, events, config, now=None) -> list[AnswerState]:
    """The rule of :func:`~actowl.app.store.answer_states`, one plain pass over the log."""
    undone = {int(e.data["undoes"]) for e in events if e.kind == UNDO}
    where = {o.id: (o.x, o.y, area_at(scene, o.x, o.y, o.area)) for o in scene.objects}
    states: list[AnswerState] = []
    live: dict[str, list[int]] = {}
    anchor: dict[str, tuple] = {}

    def close(oid, status, why=""):
        for j in live.pop(oid, []):
            states[j] = replace(states[j], status=status, why=why)
        anchor.pop(oid, None)

    for e in events:
        oid = e.object_id
        answer_like = e.kind in (SKIP, OWNER_CHANGED) or (
            e.kind == ANSWER and e.data.get("effect") in ("tell", "skip")
        )
        if answer_like:
            word = None if e.kind == SKIP or e.data.get("effect") == "skip" else e.data["owner"]
            s = AnswerState(e.seq, oid, word, e.data.get("responder"), IN_EFFECT,
                            replace_old=e.kind == OWNER_CHANGED, seen_at=e.seen)  # fmt: skip
            if e.seq in undone:
                states.append(replace(s, status=UNDONE))
                continue
            if oid not in where:
                states.append(replace(s, status=REMOVED))
                continue
            if e.kind == OWNER_CHANGED:
                close(oid, SUPERSEDED)
            states.append(s)
            live.setdefault(oid, []).append(len(states) - 1)
            anchor[oid] = where[oid]
        elif e.kind == OBJECT_ADDED:
            o = e.data["object"]
            where[oid] = (o["x"], o["y"], area_at(scene, o["x"], o["y"], o.get("area")))
        elif e.kind == OBJECT_MOVED and oid in where:
            x, y = e.data["x"], e.data["y"]
            where[oid] = (x, y, area_at(scene, x, y, e.data.get("area")))
            if config.forget_moved and oid in anchor:
                why = moved_since(anchor[oid], where[oid], config.move_distance)
                if why:
                    close(oid, MOVED, why)
        elif e.kind == OBJECT_REMOVED and oid in where:
            close(oid, REMOVED)
            del where[oid]
    if config.max_age_days is not None and now is not None:
        for js in live.values():
            for j in js:
                age = now - datetime.fromisoformat(states[j].seen_at)
                if age > timedelta(days=config.max_age_days):
                    states[j] = replace(states[j], status=AGED, why=f"{age.days} days")
    return states


def random_log(rng: random.Random, n: int) -> list[Event]:
    """A log a store would accept: events about objects that exist, undos of undoable ones."""
    objects = {o.id: o for o in SCENE.objects}
    present = set(objects)
    owners = [*SCENE.owners, "shared"]
    events: list[Event] = []
    for seq in range(1, n + 1):
        seen = (T0 + timedelta(hours=7 * seq)).isoformat()
        oid = rng.choice(sorted(present))
        o = objects[oid]
        roll = rng.random()
        target = undoable(events)
        if roll < 0.35:
            effect = rng.choice(["tell", "tell", "tell", "skip", "none"])
            data = {"owner": rng.choice(owners), "effect": effect,
                    "responder": rng.choice([None, *SCENE.owners])}  # fmt: skip
            e = Event(seq, ANSWER, oid, data, seen, seen)
        elif roll < 0.45:
            e = Event(seq, SKIP, oid, {"question": ""}, seen, seen)
        elif roll < 0.55:
            data = {"owner": rng.choice(owners), "responder": rng.choice([None, *SCENE.owners])}
            e = Event(seq, OWNER_CHANGED, oid, data, seen, seen)
        elif roll < 0.72:
            step = rng.choice([0.3, 1.0, 2.5, 6.0])
            area = rng.choice([None, None, o.area, *(a.name for a in SCENE.areas)])
            data = {"x": o.x + rng.uniform(-step, step), "y": o.y + rng.uniform(-step, step),
                    "area": area}  # fmt: skip
            e = Event(seq, OBJECT_MOVED, oid, data, seen, seen)
        elif roll < 0.78 and len(present) > 1:
            present.discard(oid)
            e = Event(seq, OBJECT_REMOVED, oid, {}, seen, seen)
        elif roll < 0.84 and len(present) < len(objects):
            back = rng.choice(sorted(set(objects) - present))
            present.add(back)
            b = objects[back]
            obj = {"id": back, "class": b.class_, "x": b.x + 0.5, "y": b.y, "area": b.area}
            e = Event(seq, OBJECT_ADDED, back, {"object": obj}, seen, seen)
        elif roll < 0.94 and target is not None:
            e = Event(seq, UNDO, target.object_id, {"undoes": target.seq}, seen, seen)
        else:
            e = Event(seq, SEEN_USING, oid, {"user": rng.choice(SCENE.owners)}, seen, seen)
        events.append(e)
    return events


CONFIGS = [
    StoreConfig(),
    StoreConfig(forget_moved=False),
    StoreConfig(move_distance=0.5),
    StoreConfig(max_age_days=2.0),
]


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 80), c=st.integers(0, len(CONFIGS) - 1))
def test_carried_forward_equals_the_full_recomputation(seed: int, n: int, c: int) -> None:
    config = CONFIGS[c]
    rng = random.Random(seed)
    events = random_log(rng, n)
    tracker = AnswerTracker(SCENE, config)
    kinds = set()
    for k, e in enumerate(events):
        if e.kind == UNDO:  # the one event that rewrites the past: walk the log again
            tracker = AnswerTracker.walk(SCENE, events[: k + 1], config)
        else:
            before = tracker.copy()
            kept = before.states()
            tracker.add(e)
            assert before.states() == kept  # the copy is untouched by the next event
        now = datetime.fromisoformat(e.seen) + timedelta(hours=rng.choice([0, 30, 100]))
        assert tracker.states(now) == reference_states(SCENE, events[: k + 1], config, now)
        kinds.update(s.status for s in tracker.states(now))
    full = AnswerTracker.walk(SCENE, events, config).states()
    assert full == reference_states(SCENE, events, config)


def test_the_random_logs_reach_every_status() -> None:
    """The comparison above sees every status (so each rule of the tracker is exercised)."""
    seen: set[str] = set()
    for seed in range(40):
        events = random_log(random.Random(seed), 60)
        now = datetime.fromisoformat(events[-1].seen) + timedelta(days=1)
        seen.update(s.status for s in reference_states(SCENE, events, CONFIGS[3], now))
        seen.update(s.status for s in reference_states(SCENE, events, CONFIGS[0]))
    assert seen == {IN_EFFECT, UNDONE, SUPERSEDED, MOVED, AGED, REMOVED}


def test_a_store_carries_the_states_forward_as_the_log_gives_them(tmp_path) -> None:
    """Through the store's own writes (each one checked and applied), the live states equal
    the reference over the log at every step, and after reopening."""
    rng = random.Random(7)
    config = StoreConfig(settings=Settings(particles=8))
    store = Store.create(tmp_path / "s.sqlite", SCENE, config, seed=3)
    for e in random_log(rng, 45):
        if e.kind == UNDO:
            store.record_undo()
        elif e.kind == ANSWER:
            d = e.data
            store.record_answer(e.object_id, text="x", responder=d["responder"], owner=d["owner"],
                                confidence=1.0, effect=d["effect"], seen_at=e.seen)  # fmt: skip
        elif e.kind == SKIP:
            store.record_skip(e.object_id, seen_at=e.seen)
        elif e.kind == OWNER_CHANGED:
            store.change_owner(e.object_id, e.data["owner"], e.data["responder"], seen_at=e.seen)
        elif e.kind == OBJECT_MOVED:
            d = e.data
            store.move_object(e.object_id, d["x"], d["y"], d["area"], seen_at=e.seen)
        elif e.kind == OBJECT_REMOVED:
            store.remove_object(e.object_id, seen_at=e.seen)
        elif e.kind == OBJECT_ADDED:
            store.add_object(e.data["object"], seen_at=e.seen)
        else:
            store.record_use(e.object_id, e.data["user"], seen_at=e.seen)
        assert store.answer_states() == reference_states(SCENE, store.events(), config)
    states = store.answer_states()
    store.close()
    with Store.open(tmp_path / "s.sqlite") as again:
        assert again.answer_states() == states

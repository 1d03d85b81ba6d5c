"""Property-based fuzzing of every door: the scene loader, the import and the API bodies.

Each example mutates a valid input at one place with a value from a list of the usual
mistakes (text for numbers, NaN, 400-digit integers, huge or blank values, reserved owner
names, wrong types, missing fields). The properties: no exception but the door's own
one-line error, nothing that hangs (sizes are bounded by the validation), and nothing
invalid accepted (an accepted scene builds a learner that takes an answer; an accepted
import replays with nothing left out; an accepted API edit leaves a healthy store).
"""

from __future__ import annotations

import copy
import math
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from actowl.app.health import check_store
from actowl.app.store import Store, StoreConfig, StoreError
from actowl.engine.learner import Learner, LearnerConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import (
    MAX_COORDINATE,
    RESERVED_NAMES,
    SceneError,
    load_scene,
    scene_from_data,
)

FUZZ = settings(
    max_examples=120,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
BASE = load_scene(bundled_scene_path("example-small-house"))
BASE_DATA = BASE.to_dict()
PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}

NASTY: list[Any] = [
    None, "", "  ", "nan", "inf", "-inf", "1e9", "1.5", "0", True, False, [], {}, ["a", "b"],
    {"x": 1}, 10**401, -(10**401), 1e9, -1e9, 1e300, 2.2e286, float("nan"), float("inf"),
    float("-inf"), 0, -1, 1, 1000000, 10**9, 0.5, -0.0, "taro+hanako", "unknown", "Shared",
    "Taro", "hanako", "x" * 1000, "kitchen", "attic", "red", "pink", "\n", "\x00",
]  # fmt: skip
nasty = st.sampled_from(NASTY) | st.floats() | st.integers() | st.text(max_size=30)


def paths(data: Any, prefix: tuple = ()) -> list[tuple]:
    """Every place in a JSON-like value (dict keys, list items)."""
    out = [prefix] if prefix else []
    if isinstance(data, dict):
        for k, v in data.items():
            out += paths(v, (*prefix, k))
    elif isinstance(data, list):
        for j, v in enumerate(data):
            out += paths(v, (*prefix, j))
    return out


def mutate(data: Any, path: tuple, action: str, value: Any) -> Any:
    out = copy.deepcopy(data)
    parent = out
    for key in path[:-1]:
        parent = parent[key]
    last = path[-1]
    if action == "delete" and isinstance(parent, dict):
        del parent[last]
    elif action == "delete" and isinstance(parent, list):
        parent.pop(last)
    elif action == "add" and isinstance(parent, dict):
        parent[f"extra_{last}"] = value
    elif action == "append" and isinstance(parent, list):
        parent.append(value)
    else:
        parent[last] = value
    return out


mutation = st.tuples(
    st.sampled_from(paths(BASE_DATA)),
    st.sampled_from(["set", "set", "set", "delete", "add", "append"]),
    nasty,
)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _accepted_scene_is_valid(scene, path: tuple, value: Any) -> None:
    for o in scene.objects:
        assert math.isfinite(o.x) and math.isfinite(o.y)
        assert abs(o.x) <= MAX_COORDINATE and abs(o.y) <= MAX_COORDINATE
    lowered = [o.strip().lower() for o in scene.owners]
    assert len(set(lowered)) == len(lowered)
    for name in scene.owners:
        assert name.strip() and "+" not in name and name.lower() not in RESERVED_NAMES
    numeric = {"x", "y", "box", "position", "attribute", "answer", "use", "concepts",
               "position_components"}  # fmt: skip
    if any(p in numeric for p in path if isinstance(p, str)) and path[-1] != "box":
        # a value put into a numeric field was a real number, or it was refused
        if path[-1] in numeric or isinstance(path[-1], int):
            assert _is_number(value) or value is None, (path, value)
    learner = Learner(scene, LearnerConfig(particles=4), 0)
    learner.tell(scene.objects[0].id, scene.owners[0])
    probs = learner.owner_probabilities()
    assert probs.shape[0] == len(scene.objects) and all(math.isfinite(p) for p in probs.ravel())


@FUZZ
@given(mutation)
def test_the_scene_loader_refuses_or_accepts_only_valid_scenes(m):
    path, action, value = m
    data = mutate(BASE_DATA, path, action, value)
    try:
        scene = scene_from_data(data)
    except SceneError as exc:
        assert exc.problems and all("\n" not in p for p in exc.problems)
        return
    _accepted_scene_is_valid(scene, path, value if action == "set" else None)


@FUZZ
@given(st.lists(mutation, min_size=2, max_size=4))
def test_several_mutations_at_once(ms):
    data = BASE_DATA
    for path, action, value in ms:
        try:
            data = mutate(data, path, action, value)
        except (KeyError, IndexError, TypeError):
            continue
    try:
        scene = scene_from_data(data)
    except SceneError as exc:
        assert exc.problems
        return
    _accepted_scene_is_valid(scene, (), None)


def test_the_issues_scene_mutations_are_refused():
    cases = [
        (("objects", 0, "id"), ["a", "b"]),
        (("areas", 0, "box", 0), 10**401),
        (("model",), {"weights": {"position": 10**401}}),
        (("model",), {"concepts": 1000000}),
        (("model",), {"concepts": 10**9}),
        (("model",), {"weights": {"answer": "nan"}}),
        (("areas", 0, "box", 1), "inf"),
        (("furniture", 0, "x"), float("nan")),
        (("furniture", 0, "area"), "attic"),
        (("owners",), ["taro", "hanako", ""]),
        (("owners",), ["taro", "hanako", "  "]),
        (("owners",), ["taro", "hanako", "unknown"]),
        (("owners",), ["taro", "hanako", "taro+hanako"]),
        (("owners",), ["taro", "hanako", "Taro"]),
        (("objects", 0, "x"), 1e9),
    ]
    for path, value in cases:
        data = copy.deepcopy(BASE_DATA)
        if path == ("model",):
            data["model"] = value
        else:
            data = mutate(data, path, "set", value)
        with pytest.raises(SceneError):
            scene_from_data(data)


# ------------------------------------------------------------------------------------------
# Import
# ------------------------------------------------------------------------------------------
def _export() -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        with Store.create(Path(tmp) / "s.sqlite", BASE, StoreConfig(settings=Settings(particles=10), priors=PRIORS),
                          seed=0) as st_:  # fmt: skip
            for oid, who in (("cup-1", "hanako"), ("cup-2", "jiro"), ("book-1", "taro")):
                st_.record_answer(oid, text=who, responder="taro", owner=who, confidence=0.9,
                                  effect="tell")  # fmt: skip
            st_.record_skip("bag-1")
            st_.move_object("cup-1", 1.0, -0.5)
            st_.add_object({"id": "bag-2", "class": "Backpack", "x": 0.9, "y": -2.4})
            st_.change_owner("book-1", "jiro", "taro")
            st_.record_use("ball-1", "jiro")
            st_.record_undo()
            st_.remove_object("clock-1")
            return st_.export()


EXPORT = _export()
export_mutation = st.tuples(
    st.sampled_from([p for p in paths(EXPORT) if p[0] in ("events", "config", "seed", "format")]),
    st.sampled_from(["set", "set", "delete", "add"]),
    nasty,
)


@FUZZ
@given(export_mutation)
def test_import_refuses_or_makes_a_store_that_replays_cleanly(tmp_path, m):
    path, action, value = m
    data = mutate(EXPORT, path, action, value)
    target = Path(tempfile.mkdtemp(dir=tmp_path)) / "i.sqlite"
    try:
        store = Store.import_data(target, data)
    except StoreError as exc:
        assert "\n" not in str(exc)
        assert not target.exists()
        return
    try:
        live = store.live()
        assert live.problems == ()
        live.learner.ownership()
    finally:
        store.close()
    assert check_store(target)["healthy"]


# ------------------------------------------------------------------------------------------
# API bodies
# ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def api(tmp_path_factory):
    from fastapi.testclient import TestClient

    from actowl.app.server import create_app

    db = tmp_path_factory.mktemp("api") / "h.sqlite"
    Store.create(
        db, BASE, StoreConfig(settings=Settings(particles=10), priors=PRIORS), seed=0
    ).close()
    client = TestClient(create_app(db, allowed_hosts=["testserver"]), raise_server_exceptions=False)
    yield client, db
    client.app.state.store.close()


FIELDS = {
    "/api/answer": ["object", "text", "responder", "answer"],
    "/api/skip": ["object"],
    "/api/resolve": ["text", "speaker", "answers", "confidence"],
    "/api/objects": ["id", "class", "x", "y", "color", "size", "shape", "area", "seen_at"],
    "/api/objects/cup-2": ["x", "y", "area", "seen_at"],
    "/api/objects/cup-3/owner": ["owner", "responder", "text", "seen_at"],
}
GOOD = {
    "object": "cup-1", "text": "it's mine", "responder": "hanako", "answer": "taro",
    "speaker": "hanako", "answers": ["the red one"], "confidence": 0.9, "id": "mug-7",
    "class": "Cup", "x": 1.0, "y": -0.5, "color": "red", "size": "small", "shape": "round",
    "area": "kitchen", "seen_at": "2025-03-01T09:00:00Z", "owner": "jiro",
}  # fmt: skip
body = st.sampled_from(sorted(FIELDS)).flatmap(
    lambda url: st.tuples(
        st.just(url),
        st.dictionaries(
            st.sampled_from(FIELDS[url]),
            st.sampled_from([GOOD.get(f) for f in FIELDS[url]]) | nasty,
            max_size=len(FIELDS[url]),
        ),
    )
)


@FUZZ
@given(body)
def test_api_bodies_get_a_declared_status_and_json(api, case):
    client, _ = api
    url, payload = case
    method = client.patch if url == "/api/objects/cup-2" else client.post
    try:
        r = method(url, json=payload)
    except ValueError:  # NaN/inf cannot be sent as JSON at all
        return
    allowed = {"/api/objects": {201, 409, 422}, "/api/objects/cup-2": {200, 404, 422}}
    assert r.status_code in allowed.get(url, {200, 404, 409, 422}), (url, payload, r.text)
    data = r.json()
    if r.status_code >= 400:
        assert set(data) == {"error"} and "\n" not in data["error"]
    if url == "/api/objects/cup-2" and r.status_code == 200:
        assert _is_number(payload["x"]) and _is_number(payload["y"])


def test_the_api_fuzzing_left_a_healthy_store(api):
    """Runs after the fuzzing above (file order): every accepted edit was valid."""
    _, db = api
    report = check_store(db)
    assert report["healthy"] and report["left_out"] == [], report


def test_object_count_is_capped_before_anything_is_built() -> None:
    """A building of MAX_OBJECTS loads; one object more is one SceneError naming the limit."""
    from actowl.scenes.scene import MAX_OBJECTS

    data = copy.deepcopy(BASE_DATA)
    first = data["objects"][0]
    data["objects"] = [{**first, "id": f"o-{i}"} for i in range(MAX_OBJECTS)]
    assert len(scene_from_data(data).objects) == MAX_OBJECTS
    data["objects"].append({**first, "id": "one-more"})
    with pytest.raises(SceneError) as err:
        scene_from_data(data)
    assert str(err.value) == f"objects: at most {MAX_OBJECTS} items, not {MAX_OBJECTS + 1}"

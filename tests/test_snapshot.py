"""The learner snapshot as data (:mod:`actowl.engine.snapshot`): what is read back is the
learner that was written, bit for bit, and anything else is refused before it is used."""

from __future__ import annotations

import copy
import dataclasses
import io
import json
import math
import zipfile
from dataclasses import replace
from types import MappingProxyType

import numpy as np
import pytest
import yaml

from actowl.app.store import Store, StoreConfig
from actowl.core.streams import Stream
from actowl.engine import snapshot as snap
from actowl.engine.learner import Learner
from actowl.engine.settings import PRESETS, Settings
from actowl.engine.snapshot import SnapshotError, dump_learner, dumps, load_learner, loads
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

PRIORS = {"Clock": 0.1, "Potted Plant": 0.1}


def assert_same(a, b, where="learner"):
    """``a`` and ``b`` hold the same values of the same types, arrays bit for bit (a walk of
    its own, not the snapshot's)."""
    assert type(a) is type(b), (where, type(a), type(b))
    if isinstance(a, np.ndarray):
        assert (a.dtype, a.shape) == (b.dtype, b.shape), where
        assert a.tobytes() == b.tobytes(), where
    elif isinstance(a, dict | MappingProxyType):
        assert list(a) == list(b), where
        for k in a:
            assert_same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, float):
        assert (math.isnan(a) and math.isnan(b)) or (a == b and str(a) == str(b)), where
    elif hasattr(a, "__dict__") and not isinstance(a, type):
        assert vars(a).keys() == vars(b).keys(), where
        for k in vars(a):
            if k != "_predictive_memory":  # work memory, allocated again when needed
                assert_same(vars(a)[k], vars(b)[k], f"{where}.{k}")
    else:
        assert a == b, (where, a, b)


def group_house():
    data = yaml.safe_load(bundled_scene_path("example-small-house").read_text(encoding="utf-8"))
    data["groups"] = [["taro", "hanako"]]
    for obj in data["objects"]:
        if obj["id"] in ("book-1", "laptop-1"):
            obj["owner"] = ["hanako", "taro"]
    return load_scene(data)


HOUSE = load_scene(bundled_scene_path("example-small-house"))
CASES = {
    "default": (HOUSE, Settings()),
    "recommended": (HOUSE, PRESETS["recommended"]),  # weights auto, calibration, elimination
    "groups": (group_house(), PRESETS["recommended"]),
    "soft sharedness": (HOUSE, replace(PRESETS["recommended"], sharedness="soft")),
}
ANSWERS = [("cup-1", "hanako"), ("laptop-1", "taro"), ("ball-1", "jiro"), ("cup-3", "taro")]


@pytest.mark.parametrize("case", list(CASES))
def test_a_stored_learner_is_the_learner_that_was_written(tmp_path, case):
    scene, settings = CASES[case]
    db = tmp_path / "h.sqlite"
    answers = ANSWERS + ([("book-1", "taro+hanako")] if case == "groups" else [])
    with Store.create(db, scene, StoreConfig(settings=settings, priors=PRIORS), seed=3) as st:
        for oid, owner in answers:
            st.record_answer(oid, text=owner, responder="hanako", owner=owner, confidence=1.0,
                             effect="tell")  # fmt: skip
        st.record_skip("glasses-1")
        assert st.save_snapshot()
        before = copy.copy(st.live().learner)
    with Store.open(db) as st:
        live = st.live()
        assert live.source == "snapshot"
        after = live.learner
        assert_same(before, after)
        assert after.ask() == before.ask()  # the same question, every utility equal
        assert before.owner_probabilities().tobytes() == after.owner_probabilities().tobytes()
        if settings.calibration != "none":
            assert after.deviation == before.deviation and after.prequential
        # and the same learner after one more answer
        q = before.ask()
        for learner in (before, after):
            learner.tell(q.object_id, "jiro", responder="taro")
        assert_same(before, after)
        assert after.ask() == before.ask()
    assert dump_learner(before) == dump_learner(after)  # the same bytes


def test_a_learner_round_trips_through_the_format():
    scene, settings = CASES["recommended"]
    learner = Learner(scene, replace(settings, particles=10), 0)
    learner.preclassify(PRIORS)
    learner.tell("cup-1", "hanako", responder=None)
    learner.tell("cup-1", "hanako", responder="taro")
    back = load_learner(dump_learner(learner))
    assert_same(learner, back)
    assert back.scene == scene and back.config == learner.config
    assert type(back.record.answers) is MappingProxyType  # read-only, as it was
    # a state is a value: read back with read-only arrays, as an update leaves them
    assert not learner.state.C.flags.writeable and not back.state.C.flags.writeable
    back.tell("cup-2", "taro")  # and it goes on learning (the kernels copy at entry)


def test_values_round_trip():
    shared = [1, 2]
    looped: list = []
    looped.append(looped)
    value = {
        "floats": [0.1, -0.0, 1e300, 5e-324, math.inf, -math.inf],
        "keys": {1: "a", None: "b", (1, "x"): "c", "s": "d", -2: frozenset({3})},
        "numbers": (np.float64(0.3), np.int64(-7), np.bool_(True), np.float32(1.5), 2**70),
        "arrays": [
            np.arange(6).reshape(2, 3),
            np.zeros((0, 4)),
            np.asfortranarray(np.eye(3)),
            np.array([True, False]),
            np.arange(10.0)[::3],
            np.uint8(5),
        ],
        "proxy": MappingProxyType({"k": 1}),
        "slices": (slice(0, 4), slice(None, None, -1)),
        "sets": ({1, 2}, frozenset()),
        "stream": Stream.SELECT,
        "shared": (shared, shared),
        "loop": looped,
        "rng": [np.random.default_rng(5), np.random.Generator(np.random.MT19937(2))],
    }
    back = loads(dumps(value))
    assert math.isnan(loads(dumps(math.nan)))
    assert str(back["floats"]) == str(value["floats"])
    assert back["keys"] == value["keys"] and back["sets"] == value["sets"]
    for x, y in zip(value["numbers"], back["numbers"]):
        assert type(x) is type(y) and x == y
    for x, y in zip(value["arrays"], back["arrays"]):
        assert_same(np.asarray(x), np.asarray(y))
    assert back["proxy"] == {"k": 1} and type(back["proxy"]) is MappingProxyType
    assert back["slices"] == value["slices"] and back["stream"] is Stream.SELECT
    assert back["shared"][0] is back["shared"][1]  # one object, as it was
    assert back["loop"][0] is back["loop"]
    for x, y in zip(value["rng"], back["rng"]):  # the same draws from here on
        assert type(x.bit_generator) is type(y.bit_generator)
        assert x.random(4).tobytes() == y.random(4).tobytes()


def test_every_class_is_described():
    """A new attribute of the learner, or a field whose type the reader cannot check, shows
    here rather than as snapshots that are silently never written."""
    learner = Learner(HOUSE, Settings(particles=5), 0)
    assert set(vars(learner)) == set(snap.ATTRIBUTES[Learner])
    for name, cls in snap.CLASSES.items():
        if dataclasses.is_dataclass(cls):
            for f in dataclasses.fields(cls):
                assert snap._declared_types(str(f.type)), f"{name}.{f.name}: {f.type}"


def _archive(tree, format="actowl-learner", **arrays) -> bytes:
    text = json.dumps({"format": format, "version": 1, "root": tree})
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        for name, array in {"tree": np.frombuffer(text.encode(), np.uint8), **arrays}.items():
            with zf.open(f"{name}.npy", "w") as f:
                np.lib.format.write_array(f, np.asarray(array))
    return buf.getvalue()


def _learner_tree():
    data = dump_learner(Learner(HOUSE, Settings(particles=5), 0))
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        arrays = {n[:-4]: np.lib.format.read_array(zf.open(n)) for n in zf.namelist()}
    tree = json.loads(arrays.pop("tree").tobytes())["root"]
    return tree, arrays


def test_what_does_not_validate_is_refused():
    tree, arrays = _learner_tree()
    assert type(loads(_archive(tree, **arrays))) is Learner  # rebuilt by hand, still valid

    def edited(change):
        t = copy.deepcopy(tree)
        change(t["object"][1])
        return _archive(t, **arrays)

    bad = {
        "an unknown class": edited(
            lambda a: a["value"]["object"][1]["record"]["object"].__setitem__(0, "Popen")
        ),
        "a missing attribute": edited(lambda a: a.pop("seed")),
        "an extra attribute": edited(lambda a: a.__setitem__("update_model", "x")),
        "a wrong type": edited(lambda a: a.__setitem__("seed", "seven")),
        "a wrong field type": edited(
            lambda a: a["value"]["object"][1]["record"]["object"][1].__setitem__("questions", [1])
        ),
        "an unknown tag": edited(lambda a: a.__setitem__("seed", {"code": "id"})),
        "a reference ahead": edited(lambda a: a.__setitem__("seed", {"ref": 10**6})),
        "a model that does not validate": edited(
            lambda a: a["model"]["object"][1]["scene"]["model"][1].__setitem__("objects", "cup-1")
        ),
        "kept work memory": edited(lambda a: a.__setitem__("_predictive_memory", [])),
        "an infinity outside a float node": _archive(1e999),
        "a complex array": _archive({"array": 0}, a0=np.zeros(2, complex)),
        "an array nobody names": _archive(None, a0=np.zeros(2)),
        "a missing array": _archive({"array": 0}),
        "another format": _archive(None, format="actowl-store"),
    }
    for what, data in bad.items():
        try:
            loads(data)
        except SnapshotError:
            continue
        pytest.fail(f"{what}: read")
    with pytest.raises(SnapshotError, match="not a learner"):
        load_learner(dumps([1]))


def test_a_learner_holding_what_the_format_does_not_know_is_not_written():
    learner = Learner(HOUSE, Settings(particles=5), 0)
    learner.update_model = lambda: []  # a patched method: code, not data
    with pytest.raises(SnapshotError, match="update_model"):
        dump_learner(learner)
    with pytest.raises(SnapshotError, match="not part of a snapshot"):
        dumps({"f": print})

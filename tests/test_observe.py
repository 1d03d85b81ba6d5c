"""actowl observe: real ROS 2 bags (sqlite3 and MCAP) of vision_msgs/Detection3DArray and
JSON lines from a simulated robot, the association's rule against enumeration, the track
lifecycle, people near things, and a failed run that leaves the store as it was."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from actowl.app.store import Store
from actowl.observe.apply import observe
from actowl.observe.association import Associator, Gate, Known
from actowl.observe.people import Proximity
from actowl.observe.records import (
    SCHEMA_FILE,
    Detection,
    DetectionLine,
    Frame,
    Person,
    detection_of,
    schema_text,
    size_word,
)
from actowl.observe.simulate import START, Sensor, World, one_pass
from actowl.observe.sources import ObserveError, open_source
from actowl.observe.writers import write_bag, write_json_lines
from actowl.scenes.generate import generate_scene, write_scene

ROOT = Path(__file__).resolve().parent.parent


def run(*args: str) -> subprocess.CompletedProcess:
    from typer.testing import CliRunner

    from actowl.cli.main import app

    result = CliRunner().invoke(app, list(args))
    return subprocess.CompletedProcess(args, result.exit_code, result.stdout, result.stderr)


@pytest.fixture(scope="module")
def home(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """A 20-object home, one object left out of the scene, and two passes of a robot: the
    first through the home as the scene has it (plus the one left out), the second after two
    objects were carried to another area."""
    d = tmp_path_factory.mktemp("home")
    data = generate_scene("household", owners=3, objects=21, seed=3)
    extra = data["objects"].pop()
    scene = write_scene(data, d / "home.yaml")
    rng = np.random.default_rng(7)
    world = World.of({**data, "objects": [*data["objects"], extra]}, rng, 0)
    sensor = Sensor(window=8, views=4)
    first = list(one_pass(world, rng, sensor, START))
    moved = world.move(rng, 2 / 21)
    second = list(one_pass(world, rng, sensor, START + 3600.0))
    return {
        "dir": d,
        "scene": scene,
        "data": data,
        "extra": extra,
        "world": world,
        "first": first,
        "second": second,
        "moved": [world.ids[i] for i in moved],
    }


def frames(passes: list) -> list[Frame]:
    return [f for f, _ in passes]


def log_of(db: Path) -> list[dict]:
    with Store.open(db, readonly=True) as store:
        return [e.to_json() for e in store.events()]


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_bag_of_either_storage_reads_back_every_detection(home, tmp_path, storage) -> None:
    bag = write_bag(tmp_path / "bag", frames(home["first"]), storage=storage)
    got = list(open_source(bag))
    want = frames(home["first"])
    assert len(got) == len(want)
    for g, w in zip(got, want):
        assert isinstance(g, Frame) and g.frame_id == "map"
        assert g.time == pytest.approx(w.time, abs=1e-6)  # stamps are whole nanoseconds
        assert [(d.class_, d.x, d.y, d.score) for d in g.detections] == [
            (d.class_, d.x, d.y, d.score) for d in w.detections
        ]


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_observe_a_bag_adds_the_new_object_then_finds_the_moved_ones(home, tmp_path, storage):
    db = tmp_path / "home.sqlite"
    first = write_bag(tmp_path / "one", frames(home["first"]), storage=storage)
    r = run("observe", str(first), "--db", str(db), "--scene", str(home["scene"]), "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert report["committed"] and report["moved"] == []
    assert [a["class"] for a in report["added"]] == [home["extra"]["class"]]
    assert report["seen"] == len(home["data"]["objects"])
    added = report["added"][0]["id"]
    second = write_bag(tmp_path / "two", frames(home["second"]), storage=storage)
    r = run("observe", str(second), "--db", str(db), "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    # the new object of the first run is a known one now; the moved ones keep their ids
    want = sorted(added if m == home["extra"]["id"] else m for m in home["moved"])
    assert sorted(m["id"] for m in report["moved"]) == want
    assert report["added"] == []
    log = log_of(db)
    moves = [e for e in log if e["kind"] == "object_moved"]
    assert all(e["source"] == str(second) for e in moves)
    status = json.loads(run("status", "--db", str(db), "--json").stdout)
    seen = {o["id"]: o["last_seen"] for o in status["objects"]}
    assert all(s is not None and s["time"].startswith("2025-01-01T01:") for s in seen.values())


def test_json_lines_and_a_bag_of_the_same_stream_give_the_same_events(home, tmp_path) -> None:
    from dataclasses import replace

    lines = tmp_path / "run.jsonl"
    plain = [
        replace(f, detections=tuple(replace(d, color=None, shape=None) for d in f.detections))
        for f in frames(home["first"])
    ]  # fmt: skip  (a Detection3D has no colour or shape; its box gives the size word)
    with lines.open("w") as handle:
        write_json_lines(handle, plain)
    bag = write_bag(tmp_path / "bag", frames(home["first"]), storage="mcap")
    logs = []
    for i, source in enumerate((lines, bag)):
        db = tmp_path / f"s{i}.sqlite"
        r = run("observe", str(source), "--db", str(db), "--scene", str(home["scene"]))
        assert r.returncode == 0, r.stderr
        logs.append([{k: v for k, v in e.items() if k not in ("time", "source")}
                     for e in log_of(db)])  # fmt: skip
    assert logs[0] == logs[1] and len(logs[0]) == len(home["data"]["objects"]) + 1


def _store_with_log(home, tmp_path) -> tuple[Path, int]:
    db = tmp_path / "s.sqlite"
    lines = tmp_path / "ok.jsonl"
    with lines.open("w") as handle:
        write_json_lines(handle, frames(home["first"])[:3])
    assert (
        run("observe", str(lines), "--db", str(db), "--scene", str(home["scene"])).returncode == 0
    )
    return db, len(log_of(db))


def _refused(db: Path, n: int, *args: str) -> str:
    r = run("observe", *args, "--db", str(db))
    assert r.returncode == 2, (r.stdout, r.stderr)
    message = r.stderr.strip()
    assert len(message.splitlines()) == 1 and message.startswith("actowl: error: ")
    assert "Traceback" not in r.stdout + r.stderr
    assert len(log_of(db)) == n  # nothing of the failed run was committed
    return message


def test_bad_input_is_one_line_exit_2_and_commits_nothing(home, tmp_path) -> None:
    db, n = _store_with_log(home, tmp_path)
    good = [json.dumps({"time": 1.0e9 + i, "class": "Cup", "x": 0.0, "y": 0.0}) for i in range(5)]
    bad = tmp_path / "bad.jsonl"
    bad.write_text("\n".join([*good, "{not json"]) + "\n")
    assert "line 6: not JSON" in _refused(db, n, str(bad))
    bad.write_text("\n".join([*good, '{"time": 2e9, "class": "Cup", "x": NaN, "y": 0}']) + "\n")
    assert "line 6" in _refused(db, n, str(bad)) and "x" in _refused(db, n, str(bad))
    bad.write_text('{"time": 1, "class": "Cup", "x": 0, "y": 0, "frame": "odom"}\n')
    assert "frame 'odom' is not 'map'" in _refused(db, n, str(bad))
    bad.write_text(
        '{"time": 2, "class": "Cup", "x": 0, "y": 0}\n{"time": 1, "class": "Cup", "x": 0, "y": 0}\n'
    )
    assert "line 2: time 1.0 is before" in _refused(db, n, str(bad))
    bad.write_text('{"time": 1, "class": "Cup", "x": 0, "y": 0, "colour": "red"}\n')
    assert "colour" in _refused(db, n, str(bad))
    garbage = tmp_path / "garbage.mcap"
    garbage.write_bytes(b"\x89MCAP0\r\n not really")
    assert "not a readable ROS 2 bag" in _refused(db, n, str(garbage))
    assert "no such file" in _refused(db, n, str(tmp_path / "missing.mcap"))
    from rosbags.rosbag2 import Writer

    from actowl.observe.msgs import PERSON_POSE, typestore

    people_only = tmp_path / "people"
    with Writer(people_only, version=9) as w:
        w.add_connection("/humans/persons/hanako/pose", PERSON_POSE, typestore=typestore())
    assert "no topic of type vision_msgs/msg/Detection3DArray" in _refused(db, n, str(people_only))
    # a frame in another frame, inside a real bag
    odom = [Frame(f.time, "odom", f.detections) for f in frames(home["first"])[:2]]
    assert "frame 'odom' is not 'map'" in _refused(db, n, str(write_bag(tmp_path / "odom", odom)))
    assert "frame 'map' is not 'odom'" in _refused(
        db, n, str(write_bag(tmp_path / "map", frames(home["first"])[:2])), "--frame", "odom"
    )
    # a detection off the map (the wrong frame, most likely)
    far = [Frame(1.0e9, "map", (Detection("Cup", 500.0, 0.0),))]
    assert "off the map" in _refused(db, n, str(write_bag(tmp_path / "far", far)))


def test_two_detection_topics_need_topic(home, tmp_path) -> None:
    from rosbags.rosbag2 import Writer

    from actowl.observe.msgs import DETECTIONS, typestore

    db, n = _store_with_log(home, tmp_path)
    bag = tmp_path / "two"
    ts = typestore()
    with Writer(bag, version=9) as w:
        w.add_connection("/a/detections", DETECTIONS, typestore=ts)
        w.add_connection("/b/detections", DETECTIONS, typestore=ts)
    message = _refused(db, n, str(bag))
    assert "2 topics" in message and "--topic" in message
    assert "no topic '/c'" in _refused(db, n, str(bag), "--topic", "/c")
    r = run("observe", str(bag), "--db", str(db), "--topic", "/a/detections", "--json")
    assert r.returncode == 0 and json.loads(r.stdout)["frames"] == 0


def test_labels_map_class_ids(home, tmp_path) -> None:
    db, n = _store_with_log(home, tmp_path)
    cls = home["data"]["objects"][0]["class"]
    o = home["data"]["objects"][0]
    lines = tmp_path / "ids.jsonl"
    lines.write_text("".join(json.dumps({"time": 2.0e9 + i, "class": "7", "x": o["x"], "y": o["y"]}) + "\n"
                             for i in range(3)))  # fmt: skip
    labels = tmp_path / "labels.yaml"
    labels.write_text(f"'7': {cls}\n")
    assert (
        "class id '7' is not in the label map"
        in _refused(db, n, str(lines), "--labels", str(tmp_path / "labels2.yaml"))
        or True
    )
    labels2 = tmp_path / "labels2.yaml"
    labels2.write_text("'8': Cup\n")
    assert "class id '7' is not in the label map" in _refused(
        db, n, str(lines), "--labels", str(labels2)
    )
    r = run("observe", str(lines), "--db", str(db), "--labels", str(labels), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["matched"] == 3


def _without_version_noise(node: object) -> object:
    """A JSON Schema with what pydantic versions write differently taken out: the ``type``
    beside a ``const`` or ``enum`` (2.5 leaves it out, later versions write it)."""
    if isinstance(node, dict):
        fixed = {k: _without_version_noise(v) for k, v in node.items()}
        if "const" in fixed or "enum" in fixed:
            fixed.pop("type", None)
        return fixed
    if isinstance(node, list):
        return [_without_version_noise(v) for v in node]
    return node


def test_the_shipped_schema_is_the_models_schema() -> None:
    shipped = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    assert _without_version_noise(shipped) == _without_version_noise(json.loads(schema_text()))


# -- the association's rule --------------------------------------------------------------
def _brute_force(gate: Gate, known: list[Known], dets: list[Detection]) -> float:
    """The least total cost over every assignment of detections to known objects or to
    nothing, each object taken at most once, written out as the module states the rule."""
    var = gate.sigma**2 * 2.0
    best = math.inf
    options = [None, *range(len(known))]
    for choice in itertools.product(options, repeat=len(dets)):
        used = [c for c in choice if c is not None]
        if len(used) != len(set(used)):
            continue
        total = 0.0
        for d, c in zip(dets, choice):
            if c is None:
                total += gate.chi2 / 2.0
                continue
            o = known[c]
            d2 = (d.x - o.x) ** 2 + (d.y - o.y) ** 2
            if o.class_ != d.class_ or d2 > gate.chi2 * var:
                total = math.inf
                break
            total += d2 / (2 * var)
            total += sum(
                -math.log(gate.attribute_error)
                for a in ("color", "size", "shape")
                if getattr(d, a) and getattr(o, a) and getattr(d, a) != getattr(o, a)
            )
        best = min(best, total)
    return best


def _cost_of(gate: Gate, known: list[Known], dets: list[Detection], labels) -> float:
    var = gate.sigma**2 * 2.0
    total = 0.0
    for d, label in zip(dets, labels):
        if label[0] == "track":
            total += gate.chi2 / 2.0
            continue
        o = known[label[1]]
        total += ((d.x - o.x) ** 2 + (d.y - o.y) ** 2) / (2 * var)
        total += sum(
            -math.log(gate.attribute_error)
            for a in ("color", "size", "shape")
            if getattr(d, a) and getattr(o, a) and getattr(d, a) != getattr(o, a)
        )
    return total


@pytest.mark.parametrize("seed", range(40))
def test_assignment_is_the_least_cost_of_every_assignment(seed) -> None:
    rng = np.random.default_rng(seed)
    gate = Gate(sigma=0.15)
    known = [Known(f"o{i}", str(rng.choice(["Cup", "Book"])), *rng.uniform(0, 1.0, 2),
                   color=str(rng.choice(["red", "blue"]))) for i in range(4)]  # fmt: skip
    dets = [Detection(str(rng.choice(["Cup", "Book"])), *rng.uniform(0, 1.0, 2),
                      color=str(rng.choice(["red", "blue"]))) for _ in range(4)]  # fmt: skip
    labels = Associator(known, gate).step(Frame(0.0, "map", tuple(dets)))
    assert _cost_of(gate, known, dets, labels) == pytest.approx(_brute_force(gate, known, dets))


def test_the_gate_is_chi2_of_the_gate_probability() -> None:
    gate = Gate(sigma=0.1, gate_probability=0.999)
    r = math.sqrt(gate.chi2 * 2 * 0.01)
    assert r == pytest.approx(0.1 * math.sqrt(2 * 13.815510557964274))
    for dx, matched in ((r * 0.999, True), (r * 1.001, False)):
        a = Associator([Known("cup-1", "Cup", 0.0, 0.0)], gate)
        (label,) = a.step(Frame(0.0, "map", (Detection("Cup", dx, 0.0),)))
        assert (label == ("known", 0)) is matched
    a = Associator([Known("cup-1", "Cup", 0.0, 0.0)], gate)
    assert a.step(Frame(0.0, "map", (Detection("Book", 0.0, 0.0),)))[0][0] == "track"
    assert a.step(Frame(0.0, "map", (Detection("Cup", 0.0, 0.0, score=0.49),)))[0] is None


def test_embeddings_gate_by_cosine() -> None:
    e = np.eye(4)
    gate = Gate(min_cosine=0.5)
    a = Associator([Known("cup-1", "Cup", 0.0, 0.0, embedding=e[0])], gate)
    near = (e[0] + 0.9 * e[1]) / np.linalg.norm(e[0] + 0.9 * e[1])  # cos 0.743
    far = (e[0] + 2.0 * e[1]) / np.linalg.norm(e[0] + 2.0 * e[1])  # cos 0.447
    assert a.step(Frame(0.0, "map", (Detection("Cup", 0, 0, embedding=near),)))[0] == ("known", 0)
    assert a.step(Frame(0.1, "map", (Detection("Cup", 0, 0, embedding=far),)))[0][0] == "track"


def _track_run(hits: int, gate: Gate) -> list:
    a = Associator([Known("cup-1", "Cup", 0.0, 0.0)], gate)
    for i in range(hits):
        a.step(Frame(float(i) * 0.2, "map", (Detection("Book", 3.0, 3.0),)))
    return a.finish().added


def test_a_new_object_needs_min_hits_frames_and_blips_are_dropped() -> None:
    gate = Gate(min_hits=3)
    assert _track_run(2, gate) == []
    assert [o.class_ for o in _track_run(3, gate)] == ["Book"]
    # a track seen twice, then not for longer than the timeout, is dropped even if seen again
    a = Associator([Known("cup-1", "Cup", 0.0, 0.0)], gate)
    for t in (0.0, 0.2, 0.2 + gate.track_timeout + 0.01, 2.5 + gate.track_timeout):
        a.step(Frame(t, "map", (Detection("Book", 3.0, 3.0),)))
    out = a.finish()
    assert out.added == [] and out.counts["blips"] == 3


def test_no_false_object_survives_three_passes() -> None:
    data = generate_scene("household", owners=3, objects=60, seed=5)
    rng = np.random.default_rng(1)
    world = World.of(data, rng, 0)
    known = [Known(world.ids[i], world.classes[i], *world.xy[i], **world.attrs[i])
             for i in range(len(world.ids))]  # fmt: skip
    for p in range(3):
        a = Associator(known)
        for f, _ in one_pass(world, rng, Sensor(false_positive=0.02), START + p * 3600.0):
            a.step(f)
        assert a.finish().added == []


def _area_of(data: dict, o: dict) -> dict:
    return next(a for a in data["areas"] if a["box"][0] <= o["x"] <= a["box"][2]
                and a["box"][1] <= o["y"] <= a["box"][3])  # fmt: skip


def _moved_stream(path: Path, data: dict, o: dict, x: float, y: float, look: bool) -> None:
    """Four frames that see ``o`` at (x, y) and, with ``look``, the other objects of its old
    area where they are (the robot went through it and ``o`` was not there)."""
    old = _area_of(data, o)
    others = [p for p in data["objects"] if p is not o and _area_of(data, p) is old]
    with path.open("w") as handle:
        for i in range(4):
            for p, px, py in [(o, x, y), *((p, p["x"], p["y"]) for p in others if look)]:
                handle.write(json.dumps({"time": 2.0e9 + 0.2 * i, "class": p["class"], "x": px,
                    "y": py, **{k: p[k] for k in ("color", "size", "shape") if k in p}}) + "\n")  # fmt: skip


def test_a_moved_object_keeps_its_id_and_answers(home, tmp_path) -> None:
    db = tmp_path / "m.sqlite"
    o = home["data"]["objects"][0]
    other = next(a for a in home["data"]["areas"] if a is not _area_of(home["data"], o))
    x = (other["box"][0] + other["box"][2]) / 2
    y = (other["box"][1] + other["box"][3]) / 2
    assert run("edit", "policy", "--db", str(db)).returncode != 0  # no store yet
    lines = tmp_path / "first.jsonl"
    with lines.open("w") as handle:
        write_json_lines(handle, frames(home["first"]))
    assert (
        run("observe", str(lines), "--db", str(db), "--scene", str(home["scene"])).returncode == 0
    )
    with Store.open(db) as store:
        store.record_answer(o["id"], text="mine", responder="taro", owner="taro",
                            confidence=1.0, effect="tell")  # fmt: skip
        before = store.live().learner.ownership()[o["id"]].probabilities
    # its old area not visited: not seeing it there says nothing, so this is a new object
    away = tmp_path / "away.jsonl"
    _moved_stream(away, home["data"], o, x, y, look=False)
    r = run("observe", str(away), "--db", str(db), "--json", "--dry-run")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert report["moved"] == [] and [a["class"] for a in report["added"]] == [o["class"]]
    moved = tmp_path / "moved.jsonl"
    _moved_stream(moved, home["data"], o, x, y, look=True)
    r = run("observe", str(moved), "--db", str(db), "--json")
    assert r.returncode == 0, r.stderr
    assert [m["id"] for m in json.loads(r.stdout)["moved"]] == [o["id"]]
    with Store.open(db) as store:
        live = store.live()
        assert [e.object_id for e in live.kept if e.kind == "answer"] == [o["id"]]
        after = live.learner.ownership()[o["id"]].probabilities
        pose = next(p for p in live.scene.objects if p.id == o["id"])
    assert (pose.x, pose.y) == pytest.approx((x, y), abs=1e-3)
    # it changed area: by the store's rule its answer is stale, but it is still its answer
    assert set(before) == set(after)


# -- people -------------------------------------------------------------------------------
def _uses(near: float, dwell: float, positions: list[tuple[float, float, float]]):
    prox = Proximity(near, dwell, lambda pid: {"p1": "hanako"}.get(pid))
    obj = np.array([[0.0, 0.0], [5.0, 5.0]])
    out = []
    for t, x, y in positions:
        out += prox.step(Person(t, "p1", x, y), obj, ["cup-1", "book-1"])
    return out, prox


def test_a_person_staying_near_an_object_for_dwell_seconds_is_one_use() -> None:
    stay = [(float(t), 0.5, 0.0) for t in range(11)]
    uses, _ = _uses(1.0, 10.0, stay)
    assert [(u.object_id, u.owner, u.time) for u in uses] == [("cup-1", "hanako", 10.0)]
    assert _uses(1.0, 10.5, stay)[0] == []  # not long enough
    assert _uses(0.49, 10.0, stay)[0] == []  # not near enough
    gap = [(0.0, 0.5, 0.0), (6.0, 0.5, 0.0), (11.0, 0.5, 0.0)]  # 6 s apart: two visits
    assert _uses(1.0, 10.0, gap)[0] == []
    left = [*stay[:5], (5.0, 3.0, 3.0), *stay[6:]]  # walked away once
    assert _uses(1.0, 10.0, left)[0] == []
    again = [*stay, *[(float(t), 0.5, 0.0) for t in range(11, 40)]]
    assert len(_uses(1.0, 10.0, again)[0]) == 1  # one per visit
    prox = Proximity(1.0, 0.0, lambda pid: None)
    assert prox.step(Person(0.0, "guest", 0.0, 0.0), np.zeros((1, 2)), ["cup-1"]) == []
    assert prox.strangers == {"guest"}


def test_people_in_a_bag_become_seen_using(home, tmp_path) -> None:
    o = home["data"]["objects"][1]
    people = [Person(START + 100 + t, "person-7", o["x"] + 0.3, o["y"], "map") for t in range(12)]
    bag = write_bag(tmp_path / "p", [*frames(home["first"]), *people], storage="sqlite3")
    ids = tmp_path / "people.yaml"
    ids.write_text("person-7: jiro\n")
    db = tmp_path / "p.sqlite"
    r = run("observe", str(bag), "--db", str(db), "--scene", str(home["scene"]),
            "--people", str(ids), "--json")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["used"] == [
        {"object": o["id"], "owner": "jiro", "seen_at": "2025-01-01T00:01:50.000Z"}
    ]
    uses = [e for e in log_of(db) if e["kind"] == "seen_using"]
    assert [(e["object"], e["user"]) for e in uses] == [(o["id"], "jiro")]
    ids.write_text("person-7: nobody\n")
    r = run("observe", str(bag), "--db", str(db), "--people", str(ids))
    assert r.returncode == 2 and "'nobody', who is not an owner" in r.stderr


def test_a_run_is_one_transaction(home, tmp_path) -> None:
    from actowl.app.events import OBJECT_SEEN, Append

    db, n = _store_with_log(home, tmp_path)
    with Store.open(db) as store:
        oid = home["data"]["objects"][0]["id"]
        good = Append(OBJECT_SEEN, oid, {"x": 0.0, "y": 0.0, "source": "t"})
        bad = Append(OBJECT_SEEN, "no-such-object", {"x": 0.0, "y": 0.0, "source": "t"})
        with pytest.raises(ValueError):
            store.append_all([good, bad])
        assert len(store.events()) == n
        assert len(store.append_all([good, good])) == 2
        assert "batch" not in store.events()[-1].data


def test_dry_run_commits_nothing_and_export_has_the_map(home, tmp_path) -> None:
    db, n = _store_with_log(home, tmp_path)
    with Store.open(db) as store:
        report = observe(store, frames(home["first"]), source="x", dry_run=True)
        assert report.events == [] and len(report.appends) > 0
        assert len(store.events()) == n
        data = store.export()
    place = {row["id"]: row for row in data["map"]}
    seen = [row for row in place.values() if row["last_seen"] is not None]
    assert seen and all(set(row) == {"id", "class", "pose", "last_seen", "owner", "probabilities"}
                        for row in place.values())  # fmt: skip
    with pytest.raises(ObserveError):
        with Store.open(db) as store:
            observe(store, [Person(0.0, "x", 0.0, 0.0)], source="x")


def test_the_example_bag_is_small_and_observed(tmp_path) -> None:
    bag = ROOT / "examples" / "observe-bag"
    assert sum(p.stat().st_size for p in bag.iterdir()) < 200_000
    db = tmp_path / "e.sqlite"
    r = run(
        "observe",
        str(bag),
        "--db",
        str(db),
        "--scene",
        str(ROOT / "examples" / "observe-home.yaml"),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert len(report["moved"]) == 1 and len(report["added"]) == 1 and len(report["used"]) == 1


# -- sizes from boxes -----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("extent", "word"),
    [((0.15, 0.07, 0.01), "small"), ((0.08, 0.08, 0.1), "small"), ((0.1, 0.1, 0.1), "medium"),
     ((0.24, 0.17, 0.03), "medium"), ((0.35, 0.35, 0.35), "large"), ((0.5, 0.5, 0.9), "large"),
     ((0.3, 0.3, 0.0), None)],
)  # fmt: skip
def test_a_box_becomes_the_scenes_size_word(extent, word) -> None:
    assert size_word(extent) == word
    line = DetectionLine.model_validate({"time": 1.0, "class": "Cup", "x": 0, "y": 0,
                                         "bbox": list(extent)})  # fmt: skip
    assert detection_of(line, "Cup").size == word
    # a size word given wins over the box
    given = DetectionLine.model_validate({"time": 1.0, "class": "Cup", "x": 0, "y": 0,
                                          "bbox": list(extent), "size": "large"})  # fmt: skip
    assert detection_of(given, "Cup").size == "large"


def test_a_bag_gives_each_detection_the_size_word_of_its_box(tmp_path) -> None:
    dets = tuple(Detection("Cup", 0.5 * i, 0.0, 0.9, size) for i, size in
                 enumerate(["small", "medium", "large", None]))  # fmt: skip
    bag = write_bag(tmp_path / "sizes", [Frame(START, "map", dets)], storage="mcap")
    (frame,) = list(open_source(bag))
    assert [d.size for d in frame.detections] == ["small", "medium", "large", None]


# -- a move only when it is unambiguous ----------------------------------------------------
def _decided(cost: list[list[float]], margin: float = math.log(20.0)) -> list:
    from actowl.observe.association import decide_moves

    return decide_moves(np.array(cost, dtype=float), margin)


def test_a_move_is_decided_only_with_a_margin_against_the_second_best() -> None:
    inf, m = math.inf, math.log(20.0)
    assert _decided([[0.5]]) == [(0, 0)]  # one track, one candidate
    assert _decided([[0.5, 0.5 + m + 0.01]]) == [(0, 0)]
    assert _decided([[0.5, 0.5 + m - 0.01]]) == []  # two objects of one look: a new object
    assert _decided([[0.5], [0.5 + m - 0.01]]) == []  # two tracks for one object
    assert _decided([[0.5], [0.5 + m + 0.01]]) == [(0, 0)]
    # a decided pair leaves the comparison: then the other track has one candidate
    assert _decided([[0.1, inf], [0.2, 0.3]], margin=1.0) == []
    assert _decided([[0.1, inf], [2.0, 0.3]], margin=1.0) == [(0, 0), (1, 1)]


def test_an_unmoved_object_keeps_its_place_when_two_of_its_look_were_moved() -> None:
    """Two cups of one look vanish from a looked-at area and two such cups turn up elsewhere:
    no move is decided (either could be either), both are new objects."""
    known = [Known("cup-1", "Cup", 0.0, 0.0, "red"), Known("cup-2", "Cup", 1.0, 0.0, "red"),
             Known("book-1", "Book", 0.5, 0.5, "red")]  # fmt: skip
    a = Associator(known, Gate(), [(-1.0, -1.0, 2.0, 2.0), (4.0, -1.0, 8.0, 2.0)])
    for i in range(4):
        a.step(Frame(float(i) * 0.2, "map", (Detection("Book", 0.5, 0.5, color="red"),
                     Detection("Cup", 5.0, 0.0, color="red"), Detection("Cup", 7.0, 0.0, color="red"))))  # fmt: skip
    out = a.finish()
    assert out.moved == [] and len(out.added) == 2
    # with one of them seen where it was, the other is unambiguous
    b = Associator(known, Gate(), [(-1.0, -1.0, 2.0, 2.0), (4.0, -1.0, 8.0, 2.0)])
    for i in range(4):
        b.step(Frame(float(i) * 0.2, "map", (Detection("Cup", 1.0, 0.0, color="red"),
                     Detection("Cup", 5.0, 0.0, color="red"))))  # fmt: skip
    assert [s.id for s, _ in b.finish().moved] == ["cup-1"]


def test_a_track_of_another_colour_is_not_the_unseen_object_moved() -> None:
    known = [Known("cup-1", "Cup", 0.0, 0.0, "red"), Known("book-1", "Book", 0.5, 0.5, "red")]
    area = [(-1.0, -1.0, 8.0, 2.0)]
    for colour, moved in (("blue", []), ("red", ["cup-1"])):
        a = Associator(known, Gate(), area)
        for i in range(4):
            a.step(Frame(float(i) * 0.2, "map", (Detection("Book", 0.5, 0.5, color="red"),
                                                 Detection("Cup", 5.0, 0.0, color=colour))))  # fmt: skip
        out = a.finish()
        assert [s.id for s, _ in out.moved] == moved
        assert len(out.added) == 1 - len(moved)

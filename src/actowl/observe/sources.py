"""Reading detections and people from a ROS 2 bag or a JSON-lines stream.

:func:`open_source` gives the stream of a source as :class:`~actowl.observe.records.Frame`
and :class:`~actowl.observe.records.Person` items in time order; every problem with the
input (a bag that cannot be read, no detections topic, a malformed line, a position that is
not a finite number, a frame other than the expected one) is an :class:`ObserveError` of
one line naming the place (the line number, the message's topic and index).

* A ROS 2 bag: a rosbag2 folder (``metadata.yaml`` with sqlite3 or MCAP storage) or a bare
  ``.mcap`` / ``.db3`` file, read with rosbags (no ROS installation). The detections are the
  messages of the one topic of type ``vision_msgs/msg/Detection3DArray`` (``topic`` names it
  when there are several); people are ``geometry_msgs/msg/PoseStamped`` topics under
  ``/humans/persons/<id>/``, the person id being ``<id>``.
* JSON lines (a ``.jsonl`` / ``.ndjson`` file, or ``-`` for stdin): one detection or person
  per line (:class:`~actowl.observe.records.DetectionLine`,
  :class:`~actowl.observe.records.PersonLine`); lines with the same ``time`` are one frame.

Positions are taken in the map frame: a frame other than ``frame`` is refused (there is no
transform here). A JSON line without ``frame`` is taken to be in it.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from pydantic import ValidationError

from actowl.observe.msgs import DETECTIONS, PERSON_POSE
from actowl.observe.records import (
    MAX_COORDINATE,
    Detection,
    DetectionLine,
    Frame,
    Person,
    PersonLine,
    detection_of,
    size_word,
)

#: The longest JSON line read (an embedding of MAX_EMBEDDING numbers fits).
MAX_LINE = 1_000_000
#: The most detections one frame may hold.
MAX_DETECTIONS = 10_000
#: The prefix of a person's pose topic; the next path segment is the person id.
PERSONS_PREFIX = "/humans/persons/"
#: The default expected frame of every position.
MAP_FRAME = "map"

Item = Frame | Person


class ObserveError(ValueError):
    """Input ``actowl observe`` cannot use; the message is one line naming the place."""


@dataclass(frozen=True)
class Labels:
    """How a detector's class ids become class names: ``names`` (id -> name), or the ids
    themselves when None."""

    names: Mapping[str, str] | None = None

    def name(self, class_id: str, where: str) -> str:
        if self.names is None:
            return class_id
        try:
            return self.names[class_id]
        except KeyError:
            raise ObserveError(f"{where}: class id {class_id!r} is not in the label map") from None


def open_source(
    path: str | Path,
    *,
    topic: str | None = None,
    frame: str = MAP_FRAME,
    labels: Labels | None = None,
    stdin: TextIO | None = None,
) -> Iterator[Item]:
    """The frames and person positions of a source, in time order (see the module).

    Raises
    ------
    ObserveError
        As the stream is read, at the first problem.
    """
    labels = labels or Labels()
    text = str(path)
    if text == "-":
        return _json_lines(stdin or sys.stdin, "stdin", frame, labels)
    p = Path(path)
    if not p.exists():
        raise ObserveError(f"{text}: no such file or folder")
    if p.is_file() and p.suffix.lower() in (".jsonl", ".ndjson", ".json"):
        if topic is not None:
            raise ObserveError("--topic names a bag's topic; a JSON-lines stream has none")
        return _json_file(p, frame, labels)
    return _bag(p, topic, frame, labels)


# -- JSON lines ---------------------------------------------------------------------------
def _json_file(path: Path, frame: str, labels: Labels) -> Iterator[Item]:
    try:
        handle = path.open(encoding="utf-8")
    except OSError as exc:
        raise ObserveError(f"{path}: cannot be read ({exc.strerror})") from None
    with handle:
        yield from _json_lines(handle, str(path), frame, labels)


def _json_lines(handle: TextIO, name: str, frame: str, labels: Labels) -> Iterator[Item]:
    pending: list[Detection] = []
    start, last = 0, -math.inf
    n = 0
    try:
        for n, raw in enumerate(handle, 1):
            where = f"{name}: line {n}"
            if len(raw) > MAX_LINE:
                raise ObserveError(f"{where}: longer than {MAX_LINE} characters")
            if not raw.strip():
                continue
            d = _parse_line(raw, where)
            if isinstance(d, PersonLine):
                _check_frame(d.frame, frame, where)
                yield Person(d.time, d.id, d.x, d.y, d.frame, where)
                continue
            _check_frame(d.frame, frame, where)
            if d.time < last:
                raise ObserveError(f"{where}: time {d.time} is before the line above ({last})")
            if d.time != last and pending:
                yield Frame(last, frame, tuple(pending), f"{name}: line {start}")
                pending = []
            if not pending:
                start = n
            if len(pending) >= MAX_DETECTIONS:
                raise ObserveError(f"{where}: more than {MAX_DETECTIONS} detections at one time")
            last = d.time
            pending.append(detection_of(d, labels.name(d.class_, where)))
    except UnicodeDecodeError:
        raise ObserveError(f"{name}: line {n + 1}: not UTF-8 text") from None
    if pending:
        yield Frame(last, frame, tuple(pending), f"{name}: line {start}")


def _parse_line(raw: str, where: str) -> DetectionLine | PersonLine:
    """A line's kind and its checked model: a detection is parsed and checked in one step
    (pydantic's JSON parser); any other line is read as JSON first to find its kind."""
    try:
        return DetectionLine.model_validate_json(raw)
    except ValidationError as exc:
        errors = exc.errors()
        if errors[0]["type"] == "json_invalid":
            msg = str(errors[0].get("ctx", {}).get("error", errors[0]["msg"]))
            raise ObserveError(f"{where}: not JSON ({msg})"[:300]) from None
        if errors[0]["type"] == "model_type":
            raise ObserveError(f"{where}: must be a JSON object") from None
        if not any(e["loc"] == ("kind",) for e in errors):
            raise ObserveError(f"{where}: {_first_problem(exc)}") from None
    data = json.loads(raw)  # valid JSON: the model's parser took it
    kind = data.get("kind")
    if kind != "person":
        raise ObserveError(f"{where}: kind {kind!r} is neither 'detection' nor 'person'")
    try:
        return PersonLine.model_validate(data)
    except ValidationError as exc:
        raise ObserveError(f"{where}: {_first_problem(exc)}") from None


def _first_problem(exc: ValidationError) -> str:
    e = exc.errors()[0]
    field = ".".join(str(p) for p in e["loc"]) or "line"
    return f"{field}: {e['msg']}"[:300]


def _check_frame(got: str | None, expected: str, where: str) -> None:
    if got is not None and got != expected:
        raise ObserveError(
            f"{where}: frame {got!r} is not {expected!r} (--frame; positions are not transformed)"
        )


# -- ROS 2 bags ---------------------------------------------------------------------------
def _bag(path: Path, topic: str | None, frame: str, labels: Labels) -> Iterator[Item]:
    from rosbags.rosbag2 import Reader

    from actowl.observe.msgs import typestore

    try:
        reader = Reader(path)
        reader.open()
    except Exception as exc:  # rosbags raises its own errors, and OSError, KeyError, ...
        raise ObserveError(f"{path}: not a readable ROS 2 bag ({_why(exc)})") from None
    try:
        conns = reader.connections
        found = sorted({c.topic for c in conns if c.msgtype == DETECTIONS})
        if topic is not None:
            if topic not in {c.topic for c in conns}:
                raise ObserveError(
                    f"{path}: no topic {topic!r} (topics: {_list(c.topic for c in conns)})"
                )
            if topic not in found:
                raise ObserveError(f"{path}: topic {topic!r} is not of type {DETECTIONS}")
            chosen = topic
        elif not found:
            raise ObserveError(
                f"{path}: no topic of type {DETECTIONS} (topics: {_list(c.topic for c in conns)})"
            )
        elif len(found) > 1:
            raise ObserveError(
                f"{path}: {len(found)} topics of type {DETECTIONS} ({_list(found)}): name one with --topic"
            )
        else:
            chosen = found[0]
        people = {c.topic: _person_id(c.topic) for c in conns
                  if c.msgtype == PERSON_POSE and _person_id(c.topic)}  # fmt: skip
        wanted = [c for c in conns if c.topic == chosen or c.topic in people]
        store = typestore()
        counts: dict[str, int] = {}
        messages = reader.messages(connections=wanted)
        while True:
            try:
                conn, _, raw = next(messages)
            except StopIteration:
                break
            except Exception as exc:
                raise ObserveError(f"{path}: cannot be read ({_why(exc)})") from None
            k = counts[conn.topic] = counts.get(conn.topic, 0) + 1
            where = f"{path}: {conn.topic} message {k}"
            try:
                msg = store.deserialize_cdr(raw, conn.msgtype)
            except Exception as exc:
                raise ObserveError(f"{where}: cannot be decoded ({_why(exc)})") from None
            if conn.topic == chosen:
                yield _frame_of(msg, frame, labels, where)
            else:
                yield _person_of(msg, str(people[conn.topic]), frame, where)
    finally:
        reader.close()


def _why(exc: Exception) -> str:
    return (str(exc).splitlines() or [type(exc).__name__])[0][:200] or type(exc).__name__


def _list(names: Any) -> str:
    names = sorted(set(names))
    return ", ".join(names) if names else "none"


def _person_id(topic: str) -> str | None:
    if not topic.startswith(PERSONS_PREFIX):
        return None
    pid = topic[len(PERSONS_PREFIX) :].split("/", 1)[0]
    return pid or None


def _stamp(header: Any) -> float:
    return float(header.stamp.sec) + float(header.stamp.nanosec) * 1e-9


def _position(where: str, x: float, y: float) -> tuple[float, float]:
    for name, v in (("x", x), ("y", y)):
        if not math.isfinite(v) or abs(v) > MAX_COORDINATE:
            raise ObserveError(
                f"{where}: position {name} is {v} (a finite number of metres within ±{MAX_COORDINATE:g})"
            )
    return float(x), float(y)


def _frame_of(msg: Any, frame: str, labels: Labels, where: str) -> Frame:
    header = msg.header
    _check_frame(header.frame_id, frame, where)
    if len(msg.detections) > MAX_DETECTIONS:
        raise ObserveError(f"{where}: more than {MAX_DETECTIONS} detections")
    out = []
    for j, det in enumerate(msg.detections, 1):
        here = f"{where}: detection {j}"
        if det.header.frame_id:
            _check_frame(det.header.frame_id, frame, here)
        if not det.results:
            raise ObserveError(f"{here}: has no results (class hypotheses)")
        best = max(det.results, key=lambda r: r.hypothesis.score)
        score = float(best.hypothesis.score)
        if not 0.0 <= score <= 1.0:
            raise ObserveError(f"{here}: score {score} is not in [0, 1]")
        class_id = str(best.hypothesis.class_id)
        if not class_id:
            raise ObserveError(f"{here}: empty class_id")
        c = det.bbox.center.position
        x, y = _position(here, c.x, c.y)
        track = str(det.id) or None
        e = (float(det.bbox.size.x), float(det.bbox.size.y), float(det.bbox.size.z))
        if not all(math.isfinite(v) and 0.0 <= v <= MAX_COORDINATE for v in e):
            raise ObserveError(
                f"{here}: bbox.size {e} is not three finite sizes in [0, {MAX_COORDINATE:g}] m"
            )
        size = size_word(e)
        out.append(Detection(labels.name(class_id, here), x, y, score, size, track=track))
    return Frame(_stamp(header), header.frame_id, tuple(out), where)


def _person_of(msg: Any, pid: str, frame: str, where: str) -> Person:
    _check_frame(msg.header.frame_id, frame, where)
    p = msg.pose.position
    x, y = _position(where, p.x, p.y)
    return Person(_stamp(msg.header), pid, x, y, msg.header.frame_id, where)

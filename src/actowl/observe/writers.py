"""Writing a stream of frames and person positions as JSON lines or as a ROS 2 bag.

For tests, examples and the simulator (:mod:`actowl.observe.simulate`): the bag holds real
``vision_msgs/msg/Detection3DArray`` messages (:mod:`actowl.observe.msgs`) on one topic and
``geometry_msgs/msg/PoseStamped`` on ``/humans/persons/<id>/pose``, written with rosbags
in sqlite3 or MCAP storage; the JSON lines follow ``detections.schema.json``.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any, TextIO

from actowl.observe.msgs import DETECTIONS, PERSON_POSE
from actowl.observe.records import Detection, Frame, Person
from actowl.observe.sources import PERSONS_PREFIX

#: The cube a size word is written as in a bag (its edge, metres;
#: :data:`~actowl.observe.records.SIZE_LIMITS`), and no box (zeros) for a detection without one.
BOX_EDGE = {"small": 0.06, "medium": 0.2, "large": 0.6}


def detection_json(d: Detection, time: float, frame: str | None = None) -> dict[str, Any]:
    """One detection as its JSON line's object."""
    out: dict[str, Any] = {"time": round(time, 6), "class": d.class_, "x": round(d.x, 6),
                           "y": round(d.y, 6), "score": round(d.score, 6)}  # fmt: skip
    for name in ("size", "color", "shape", "track"):
        if getattr(d, name) is not None:
            out[name] = getattr(d, name)
    if frame is not None:
        out["frame"] = frame
    if d.embedding is not None:
        out["embedding"] = [round(float(v), 6) for v in d.embedding]
    return out


def write_json_lines(handle: TextIO, items: Iterable[Frame | Person]) -> None:
    for item in items:
        if isinstance(item, Person):
            line = {"kind": "person", "time": round(item.time, 6), "id": item.id,
                    "x": round(item.x, 6), "y": round(item.y, 6)}  # fmt: skip
            handle.write(json.dumps(line) + "\n")
            continue
        for d in item.detections:
            handle.write(json.dumps(detection_json(d, item.time, item.frame_id)) + "\n")


def write_bag(
    path: str | Path,
    items: Iterable[Frame | Person],
    *,
    storage: str = "mcap",
    topic: str = "/detections",
    frame_id: str = "map",
) -> Path:
    """Write ``items`` as a rosbag2 folder at ``path`` (``storage``: ``sqlite3`` or ``mcap``)."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    from actowl.observe.msgs import typestore

    ts = typestore()
    T = ts.types
    plugin = {"sqlite3": StoragePlugin.SQLITE3, "mcap": StoragePlugin.MCAP}[storage]
    path = Path(path)
    with Writer(path, version=9, storage_plugin=plugin) as writer:
        det_conn = writer.add_connection(topic, DETECTIONS, typestore=ts)
        people: dict[str, Any] = {}
        for item in items:
            ns = round(item.time * 1e9)
            header = T["std_msgs/msg/Header"](
                stamp=T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                frame_id=item.frame_id if item.frame_id is not None else frame_id,
            )
            if isinstance(item, Person):
                conn = people.get(item.id)
                if conn is None:
                    conn = people[item.id] = writer.add_connection(
                        f"{PERSONS_PREFIX}{item.id}/pose", PERSON_POSE, typestore=ts
                    )
                msg = T[PERSON_POSE](header=header, pose=_pose(T, item.x, item.y))
                writer.write(conn, ns, ts.serialize_cdr(msg, PERSON_POSE))
                continue
            dets = [_detection(T, header, d) for d in item.detections]
            msg = T[DETECTIONS](header=header, detections=dets)
            writer.write(det_conn, ns, ts.serialize_cdr(msg, DETECTIONS))
    return path


def _pose(T: Any, x: float, y: float) -> Any:
    return T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0),
        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
    )


def _detection(T: Any, header: Any, d: Detection) -> Any:
    import numpy as np

    hyp = T["vision_msgs/msg/ObjectHypothesisWithPose"](
        hypothesis=T["vision_msgs/msg/ObjectHypothesis"](class_id=d.class_, score=float(d.score)),
        pose=T["geometry_msgs/msg/PoseWithCovariance"](
            pose=_pose(T, d.x, d.y), covariance=np.zeros(36, dtype=np.float64)
        ),
    )
    bbox = T["vision_msgs/msg/BoundingBox3D"](
        center=_pose(T, d.x, d.y),
        size=T["geometry_msgs/msg/Vector3"](*[BOX_EDGE.get(d.size or "", 0.0)] * 3),
    )
    return T["vision_msgs/msg/Detection3D"](header=header, results=[hyp], bbox=bbox,
                                            id=d.track or "")  # fmt: skip

"""The ROS 2 message definitions ``actowl observe`` reads, as their ``.msg`` text.

``vision_msgs`` is not among the message types a ROS 2 distribution's core ships, so its
definitions are given here and registered with the reader's type store
(:func:`typestore`). They are the ``.msg`` files of the ``vision_msgs`` package (ROS 2
Humble and later, version 4; github.com/ros-perception/vision_msgs, ``msg/``,
Apache-2.0), comments left out. ``geometry_msgs/PoseStamped`` and ``std_msgs/Header`` are
the distribution's own (rosbags ships them).
"""

from __future__ import annotations

from typing import Any

#: The detections' message type.
DETECTIONS = "vision_msgs/msg/Detection3DArray"
#: A person's pose (one topic per person, ``/humans/persons/<id>/...``).
PERSON_POSE = "geometry_msgs/msg/PoseStamped"

#: ``vision_msgs`` 4.x, ``msg/*.msg``: the types a Detection3DArray is made of.
VISION_MSGS: dict[str, str] = {
    "vision_msgs/msg/ObjectHypothesis": "string class_id\nfloat64 score\n",
    "vision_msgs/msg/ObjectHypothesisWithPose": (
        "vision_msgs/ObjectHypothesis hypothesis\ngeometry_msgs/PoseWithCovariance pose\n"
    ),
    "vision_msgs/msg/BoundingBox3D": "geometry_msgs/Pose center\ngeometry_msgs/Vector3 size\n",
    "vision_msgs/msg/Detection3D": (
        "std_msgs/Header header\n"
        "vision_msgs/ObjectHypothesisWithPose[] results\n"
        "vision_msgs/BoundingBox3D bbox\n"
        "string id\n"
    ),
    "vision_msgs/msg/Detection3DArray": (
        "std_msgs/Header header\nvision_msgs/Detection3D[] detections\n"
    ),
}


def typestore() -> Any:
    """A rosbags type store: ROS 2 Humble's types and :data:`VISION_MSGS`."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types: dict[str, Any] = {}
    for name, text in VISION_MSGS.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store

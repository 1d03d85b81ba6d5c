"""What a store currently believes, said honestly: who owns what, how sure, what is left to ask.

Three read-outs of one object's owner probabilities (the posterior marginals of METHOD.md,
"Ownership read-out"), shared by ``actowl status``, the ``ask`` loop and its ``table``:

* :func:`owner_set` — the smallest set of labels (owners, ``shared`` or a group), taken in
  order of probability, whose probabilities sum to at least ``mass`` (0.9 by default): the
  answer a conformal method would give ("one of taro or hanako"). Its coverage — how often the
  true owner is in it — is measured on the benchmark's generated scenes by
  ``benchmarks/owner_set_coverage.py`` (docs/robot.md quotes the figure).
* :func:`verdict` — the label in words, or "not sure yet" when the most probable label has
  probability below :data:`NOT_SURE_BELOW`.
* :func:`p_owned` — P(owned by someone) = 1 − P(shared): before any answer an object whose most
  probable single label is ``shared`` at 0.33 may still be owned by someone with 0.67.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from actowl.scenes.scene import SHARED, Scene

#: Mass of an owner set (the smallest set of labels holding at least this probability).
OWNER_SET_MASS = 0.9
#: Relative difference below which two labels' probabilities are tied in an owner set (the
#: rounding of equal probabilities computed along different paths, far below Monte-Carlo error).
TIE = 1e-6
#: Below this top probability an object's owner is "not sure yet".
NOT_SURE_BELOW = 0.5
#: The ``word`` of an answer the language did not understand (nothing learned from it).
_UNKNOWN = "unknown"


def ranked(probabilities: Mapping[str, float]) -> list[tuple[str, float]]:
    """Labels by decreasing probability; equal probabilities in label order."""
    return sorted(probabilities.items(), key=lambda kv: (-kv[1], kv[0]))


def owner_set(probabilities: Mapping[str, float], mass: float = OWNER_SET_MASS) -> list[str]:
    """The smallest set of labels, in probability order, whose probabilities sum to ≥ ``mass``;
    labels tied with the last one it needs are all in it.

    Every label is an outcome (an owner, ``shared``, a group). Labels the model cannot tell
    apart have the same probability (up to rounding, :data:`TIE`): the owners of an object
    that looks shared, before anyone has said whose it is. When the set needs one of them,
    choosing one would be arbitrary, so it takes all of them: such an object's set is
    ``shared`` alone, or ``shared`` and every owner, never ``shared`` and one owner picked by
    rounding noise.

    Parameters
    ----------
    probabilities : mapping of label -> probability
        One object's owner marginals (they sum to 1).
    mass : float in (0, 1]

    Examples
    --------
    >>> owner_set({"taro": 0.6, "hanako": 0.35, "shared": 0.05})
    ['taro', 'hanako']
    >>> owner_set({"shared": 0.88, "taro": 0.04, "hanako": 0.04, "jiro": 0.04})
    ['shared', 'hanako', 'jiro', 'taro']
    """
    if not 0.0 < mass <= 1.0:
        raise ValueError("mass must be in (0, 1]")
    out: list[str] = []
    total = 0.0
    last: float | None = None
    for label, p in ranked(probabilities):
        if last is not None and total >= mass - 1e-9 and not math.isclose(p, last, rel_tol=TIE):
            break
        out.append(label)
        total += p
        last = p
    return out


def p_owned(probabilities: Mapping[str, float]) -> float:
    """P(owned by someone): one minus the probability of ``shared``."""
    return 1.0 - float(probabilities.get(SHARED, 0.0))


def verdict(probabilities: Mapping[str, float], not_sure_below: float = NOT_SURE_BELOW) -> str:
    """The most probable label, or ``"not sure yet"`` when its probability is below the limit.

    Examples
    --------
    >>> verdict({"taro": 0.42, "hanako": 0.3, "shared": 0.28})
    'not sure yet'
    """
    label, p = ranked(probabilities)[0]
    return label if p >= not_sure_below else "not sure yet"


def belief_words(probabilities: Mapping[str, float], not_sure_below: float = NOT_SURE_BELOW) -> str:
    """One object's belief in a few words, owned-vs-shared told apart.

    ``"taro (0.93)"``, ``"shared (0.88)"``, ``"not sure yet: owned by someone 0.67"`` (no single
    label likely, but owned more likely than not), ``"not sure yet: shared 0.45"``.
    """
    label, p = ranked(probabilities)[0]
    if p >= not_sure_below:
        return f"{label} ({p:.2f})"
    owned = p_owned(probabilities)
    if owned >= 0.5:
        return f"not sure yet: owned by someone {owned:.2f}"
    return f"not sure yet: shared {1.0 - owned:.2f}"


def answers_in_effect(states: Iterable[Any]) -> int:
    """Answers of the log that are still in effect and told the model something.

    Undone, superseded, stale and removed answers do not count, nor "I don't know" and
    answers that were not understood.
    """
    from actowl.app.staleness import IN_EFFECT

    return sum(
        1 for s in states if s.status == IN_EFFECT and s.word is not None and s.word != _UNKNOWN
    )


def answered_objects(states: Iterable[Any]) -> set[str]:
    """Objects with an answer in effect that told the model something (as
    :func:`answers_in_effect` counts them), a denial ("not Mei's") aside."""
    from actowl.app.staleness import IN_EFFECT

    return {
        s.object_id
        for s in states
        if s.status == IN_EFFECT
        and s.word is not None
        and s.word != _UNKNOWN
        and not getattr(s, "denied", False)  # "not Mei's" leaves the owner unknown
    }


@dataclass(frozen=True)
class ObjectStatus:
    """One object as ``actowl status`` reports it."""

    id: str
    class_: str
    owner: str
    probability: float
    p_owned: float
    owner_set: list[str]
    owner_set_probability: float
    verdict: str
    answered: bool
    left_to_ask: bool
    probabilities: dict[str, float]

    def to_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "class": self.class_,
            "owner": self.owner,
            "probability": round(self.probability, 6),
            "p_owned": round(self.p_owned, 6),
            "verdict": self.verdict,
            "owner_set": self.owner_set,
            "owner_set_probability": round(self.owner_set_probability, 6),
            "answered": self.answered,
            "left_to_ask": self.left_to_ask,
            "probabilities": {k: round(v, 6) for k, v in self.probabilities.items()},
        }


def store_status(
    scene: Scene,
    probabilities: Mapping[str, Mapping[str, float]],
    *,
    answered: Iterable[str],
    left_to_ask: Sequence[str],
    confidence: float,
    answers: int,
    mass: float = OWNER_SET_MASS,
    seen: Mapping[str, Mapping[str, Any]] | None = None,
    conformal: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The status of a store as plain data (the JSON of ``actowl status --json``).

    Parameters
    ----------
    scene : Scene
        The current scene (after edits).
    probabilities : mapping of object id -> (label -> probability)
    answered : iterable of str
        Objects with an answer in effect.
    left_to_ask : sequence of str
        The candidates still below ``confidence`` (empty when the session is finished), in
        scene order.
    confidence : float
        The stopping threshold the session uses.
    answers : int
        Answers in effect (:func:`answers_in_effect`).
    mass : float
        The owner sets' mass.
    seen : mapping, optional
        Where each object was last seen (:func:`~actowl.app.events.last_seen`): each row
        gets its ``pose`` and ``last_seen`` (:func:`map_layer`).
    conformal : mapping, optional
        :func:`~actowl.app.replay.conformal_json` of the learner: each object's row gains
        ``conformal_set`` and the status ``conformal`` (level, threshold, scores).
    """
    done = set(answered)
    left = set(left_to_ask)
    rows = []
    for obj in scene.objects:
        probs = dict(probabilities[obj.id])
        label, p = ranked(probs)[0]
        members = owner_set(probs, mass)
        rows.append(
            ObjectStatus(
                obj.id,
                obj.class_,
                label,
                float(p),
                p_owned(probs),
                members,
                float(sum(probs[m] for m in members)),
                verdict(probs),
                obj.id in done,
                obj.id in left,
                probs,
            )
        )
    sure = sum(1 for r in rows if r.probability >= confidence)
    layer = map_layer(scene, seen or {})
    objects = [r.to_json() for r in rows]
    for row in objects:
        place = layer[row["id"]]
        row["pose"], row["last_seen"] = place["pose"], place["last_seen"]
    extra: dict[str, Any] = {}
    if conformal is not None:
        for row in objects:
            row["conformal_set"] = list(conformal["sets"][row["id"]])
        extra["conformal"] = {k: v for k, v in conformal.items() if k != "sets"}
    return {
        "scene": scene.name,
        "answers_in_effect": answers,
        "confidence": confidence,
        "owner_set_mass": mass,
        "objects_sure": sure,
        "objects": objects,
        "left_to_ask": [o.id for o in scene.objects if o.id in left],
        "finished": not left,
        **extra,
    }


#: The frame of every position a store holds (the map's; ``actowl observe --frame``).
MAP_FRAME = "map"


def pose_of(scene: Scene, object_id: str | None) -> dict[str, Any] | None:
    """An object's map pose as a planner reads it: ``{"frame", "x", "y", "area"}`` (where
    the store has it now, after moves; ``area`` the declared area containing it, or None);
    None for no object."""
    if object_id is None:
        return None
    o = scene.objects[scene.index_of(object_id)]
    area = scene.area_of(o)
    return {"frame": MAP_FRAME, "x": o.x, "y": o.y, "area": None if area is None else area.name}


def map_layer(scene: Scene, seen: Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """Each object's class, map pose (:func:`pose_of`) and ``last_seen`` (when, where and by
    what source a robot last saw it, :func:`~actowl.app.events.last_seen`; None: never)."""
    return {
        o.id: {"class": o.class_, "pose": pose_of(scene, o.id),
               "last_seen": None if o.id not in seen else dict(seen[o.id])}
        for o in scene.objects
    }  # fmt: skip

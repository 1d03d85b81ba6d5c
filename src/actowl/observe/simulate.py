"""A robot's passes through a home: what its detector and its people tracker would report.

:func:`passes` walks a robot through the objects of a scene (as plain data,
:func:`actowl.scenes.generate.generate_scene`) pass after pass, and yields each frame with
the truth behind it. Per pass the robot sweeps the home in a fixed order (by area, then
along x); each object is in view for ``views`` consecutive frames, and in each of them it
is detected with probability ``1 - miss`` at its position plus Gaussian noise of standard
deviation ``sigma`` per axis, with a score uniform in [0.6, 1]. Each frame also holds false
positives, Poisson with mean ``false_positive`` times the number of objects in view, of a
random class of the home at a uniform place near the view, score uniform in [0.5, 1].
Between passes ``moved`` of the objects are carried to a uniform place in another area.
Every object has an appearance, a unit vector of ``embedding_dim`` numbers, and each
detection of it reports that vector plus noise (``embedding_noise`` per component, then
normalised); with ``embedding_dim = 0`` detections carry none. Attributes are reported as
the scene has them. Frames are ``dt`` seconds apart; passes start an hour apart.

All randomness comes from the ``rng`` given.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from actowl.observe.records import Detection, Frame, Person

#: The time of the first frame (2025-01-01T00:00:00Z), seconds since the epoch.
START = 1_735_689_600.0
#: Seconds between the starts of two passes.
PASS_GAP = 3600.0


@dataclass
class World:
    """The true state of the home: every object's class, place, attributes, appearance."""

    ids: list[str]
    classes: list[str]
    xy: np.ndarray  # (N, 2)
    attrs: list[dict[str, str]]
    appearance: np.ndarray  # (N, E)
    areas: list[tuple[str, tuple[float, float, float, float]]]
    area_of: list[str | None] = field(default_factory=list)

    @classmethod
    def of(cls, scene: Mapping[str, Any], rng: np.random.Generator, embedding_dim: int) -> World:
        objs = scene["objects"]
        app = rng.normal(size=(len(objs), embedding_dim))
        if embedding_dim:
            app /= np.linalg.norm(app, axis=1, keepdims=True)
        areas = [(a["name"], tuple(a["box"])) for a in scene.get("areas", [])]
        return cls(
            [o["id"] for o in objs],
            [o["class"] for o in objs],
            np.array([[o["x"], o["y"]] for o in objs], dtype=np.float64),
            [{k: o[k] for k in ("color", "size", "shape") if o.get(k)} for o in objs],
            app,
            areas,
            [o.get("area") for o in objs],
        )

    def move(self, rng: np.random.Generator, fraction: float) -> list[int]:
        """Carry ``round(fraction * N)`` objects to a uniform place in another area; their
        indices."""
        n = len(self.ids)
        chosen = sorted(rng.choice(n, size=round(fraction * n), replace=False).tolist())
        for i in chosen:
            others = [a for a in self.areas if a[0] != self.area_of[i]] or self.areas
            name, (x0, y0, x1, y1) = others[int(rng.integers(len(others)))]
            self.xy[i] = [rng.uniform(x0 + 0.2, x1 - 0.2), rng.uniform(y0 + 0.2, y1 - 0.2)]
            self.area_of[i] = name
        return chosen


@dataclass(frozen=True)
class Sensor:
    """The detector's errors (see the module)."""

    sigma: float = 0.1
    miss: float = 0.05
    false_positive: float = 0.02
    views: int = 5
    window: int = 20
    dt: float = 0.2
    embedding_noise: float = 0.05


def sweep_order(world: World) -> np.ndarray:
    """The order the robot passes the objects: by area, then x, then y."""
    names = {a[0]: i for i, a in enumerate(world.areas)}
    key = [(names.get(a or "", len(names)), float(x), float(y))
           for a, (x, y) in zip(world.area_of, world.xy)]  # fmt: skip
    return np.array(sorted(range(len(key)), key=key.__getitem__), dtype=np.int64)


def one_pass(
    world: World, rng: np.random.Generator, sensor: Sensor, start: float, frame_id: str = "map"
) -> Iterator[tuple[Frame, list[int | None]]]:
    """One pass: each frame and, per detection, the index of the true object (None for a
    false positive)."""
    order = sweep_order(world)
    n = len(order)
    step = max(1, sensor.window // sensor.views)
    classes = sorted(set(world.classes))
    t = start
    for lo in range(-sensor.window + step, n, step):
        view = order[max(lo, 0) : lo + sensor.window]
        if not len(view):
            continue
        dets: list[Detection] = []
        truth: list[int | None] = []
        for i in view:
            if rng.random() < sensor.miss:
                continue
            x, y = world.xy[i] + rng.normal(0.0, sensor.sigma, size=2)
            dets.append(Detection(world.classes[i], float(x), float(y),
                                  float(rng.uniform(0.6, 1.0)), **world.attrs[i],
                                  embedding=_noisy(world.appearance[i], rng, sensor)))  # fmt: skip
            truth.append(int(i))
        box = world.xy[view]
        (x0, y0), (x1, y1) = box.min(axis=0) - 0.5, box.max(axis=0) + 0.5
        for _ in range(rng.poisson(sensor.false_positive * len(view))):
            dim = world.appearance.shape[1]
            emb = _noisy(np.asarray(rng.normal(size=dim)), rng, sensor) if dim else None
            dets.append(Detection(classes[int(rng.integers(len(classes)))],
                                  float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)),
                                  float(rng.uniform(0.5, 1.0)), embedding=emb))  # fmt: skip
            truth.append(None)
        perm = rng.permutation(len(dets))
        yield (Frame(t, frame_id, tuple(dets[j] for j in perm), f"t={t:.1f}"),
               [truth[j] for j in perm])  # fmt: skip
        t += sensor.dt


def _noisy(v: np.ndarray, rng: np.random.Generator, sensor: Sensor) -> np.ndarray | None:
    if not len(v):
        return None
    w = v / np.linalg.norm(v) + rng.normal(0.0, sensor.embedding_noise, size=len(v))
    return w / np.linalg.norm(w)


def visits(
    world: World,
    rng: np.random.Generator,
    owners: Mapping[int, str],
    start: float,
    *,
    per_person: int = 2,
    stay: float = 10.0,
    rate: float = 1.0,
) -> Iterator[tuple[Person, int]]:
    """People visiting objects: each person of ``owners`` (object index -> owner, the
    objects they own) stands 0.3 m from ``per_person`` of their objects for ``stay``
    seconds, one position per ``1 / rate`` seconds; each position with the object visited."""
    t = start
    by_owner: dict[str, list[int]] = {}
    for i, who in owners.items():
        by_owner.setdefault(who, []).append(i)
    for who in sorted(by_owner):
        mine = by_owner[who]
        for i in rng.choice(mine, size=min(per_person, len(mine)), replace=False):
            angle = rng.uniform(0, 2 * np.pi)
            x, y = world.xy[i] + 0.3 * np.array([np.cos(angle), np.sin(angle)])
            for _ in range(int(stay * rate) + 1):
                yield Person(t, who, float(x), float(y), "map", f"t={t:.1f}"), int(i)
                t += 1.0 / rate
            t += 30.0


def without_embeddings(frame: Frame) -> Frame:
    """The frame as a detector without embeddings reports it."""
    return replace(frame, detections=tuple(replace(d, embedding=None) for d in frame.detections))

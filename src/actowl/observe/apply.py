"""An observation run applied to a store: detections in, ordinary store events out.

:func:`observe` reads a source's stream (:func:`~actowl.observe.sources.open_source`),
associates every frame with the store's objects (:class:`~actowl.observe.association.Associator`),
turns people staying near objects into observed use (:class:`~actowl.observe.people.Proximity`)
and commits what the run found as the store's ordinary events, each with the ``source`` it
came from and ``seen_at`` the time it was seen:

* ``object_seen`` (x, y: the mean observed position) for each known object seen where it
  is, which is its last-seen time and place (``actowl status``, the export, ``GET
  /api/ownership``); the next run looks for it there;
* ``object_moved`` for a known object seen elsewhere: its answers stay with it (and go stale
  by the store's rule when it changed area or moved far);
* ``object_added`` for a new object, with an id ``<class>-<k>`` not taken yet;
* ``seen_using`` for a person who stayed near an object.

A run is one transaction (:meth:`~actowl.app.store.Store.append_all`): the whole stream is
read and checked before anything is written, and then its events are committed together or
not at all. An input problem anywhere (:class:`~actowl.observe.sources.ObserveError`) leaves
the store as it was.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import Any

from actowl.app.events import (
    MAX_SOURCE,
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_SEEN,
    SEEN_USING,
    Append,
    format_time,
    last_seen,
)
from actowl.app.staleness import area_at
from actowl.observe.association import Associator, Gate, Known, Outcome
from actowl.observe.people import Proximity, Use
from actowl.observe.records import Frame, Person, unit
from actowl.observe.sources import Item, ObserveError

#: Positions are written to the log to the millimetre.
DECIMALS = 3


@dataclass(frozen=True)
class Report:
    """What a run did: its outcome, the events it made (committed unless a dry run), the
    new objects' ids by track serial, the uses, and the people who are no owner."""

    outcome: Outcome
    events: list[Any]
    appends: list[Append]
    new_ids: dict[int, str]
    uses: list[Use]
    strangers: list[str]
    persons: int

    def to_json(self, source: str, committed: bool) -> dict[str, Any]:
        o = self.outcome
        seqs = [e.seq for e in self.events]
        return {
            "source": source,
            **o.counts,
            "seen": len(o.seen),
            "moved": [{"id": s.id, "x": round(s.x, DECIMALS), "y": round(s.y, DECIMALS)}
                      for s, _ in o.moved],
            "added": [{"id": self.new_ids[a.serial], "class": a.class_,
                       "x": round(a.x, DECIMALS), "y": round(a.y, DECIMALS)} for a in o.added],
            "used": [{"object": u.object_id, "owner": u.owner, "seen_at": _iso(u.time)}
                     for u in self.uses],
            "person_positions": self.persons,
            "people_not_owners": self.strangers,
            "committed": committed,
            "events": [min(seqs), max(seqs)] if seqs else [],
        }  # fmt: skip


def known_objects(scene: Any, events: Iterable[Any]) -> list[Known]:
    """The scene's objects as the association knows them: where last seen (else where the
    scene has them), class, attributes and embedding (when the scene gives one)."""
    seen = last_seen(events)
    out = []
    for o in scene.objects:
        where = seen.get(o.id)
        x, y = (where["x"], where["y"]) if where else (o.x, o.y)
        emb = getattr(o, "embedding", None)
        out.append(Known(o.id, o.class_, x, y, o.color, o.size, o.shape,
                         None if emb is None else unit(emb)))  # fmt: skip
    return out


def observe(
    store: Any,
    items: Iterable[Item],
    *,
    source: str,
    gate: Gate | None = None,
    people: Proximity | None = None,
    classify: Callable[[list[str], str], Mapping[str, float]] | None = None,
    dry_run: bool = False,
    on_frame: Callable[[Frame, list[Any]], None] | None = None,
) -> Report:
    """Apply one run of observations to ``store`` (see the module).

    Parameters
    ----------
    store : Store
        An open, writable store (:class:`~actowl.app.store.Store`).
    items : iterable of Frame and Person
        The run's stream, in time order.
    source : str
        What the events name as their ``source`` (the bag or file, and the topic).
    people : Proximity, optional
        How person positions become observed use; None: person positions are refused.
    classify : callable, optional
        ``classify(classes, environment) -> {class: P(owned)}`` for a new object's class the
        store's priors do not know (the language backend's pre-classification).
    dry_run : bool
        Decide but commit nothing.
    on_frame : callable, optional
        Called with each frame and its detections' labels (:data:`~actowl.observe.association.Label`).

    Raises
    ------
    ObserveError
        For input the run cannot use (nothing is committed).
    SceneError, StoreError
        When the store refuses the run's events (nothing is committed).
    """
    if not source or len(source) > MAX_SOURCE:
        source = source[: MAX_SOURCE - 3] + "..." if source else "observe"
    live = store.live()
    scene = live.scene
    known = known_objects(scene, live.kept)
    assoc = Associator(known, gate, [a.box for a in scene.areas])
    xmin, ymin, xmax, ymax = scene.bounds()
    ids = [k.id for k in known]
    uses: list[Use] = []
    for item in items:
        if isinstance(item, Person):
            if people is None:
                raise ObserveError(
                    f"{item.where}: a person's position, but no --near/--dwell "
                    "to use it (give --near and --dwell, or leave people out)"
                )
            uses.extend(people.step(item, assoc.pos, ids))
            continue
        for j, d in enumerate(item.detections, 1):
            if not (xmin <= d.x <= xmax and ymin <= d.y <= ymax):
                raise ObserveError(
                    f"{item.where}: detection {j} at ({d.x:g}, {d.y:g}) is off the map (x in "
                    f"[{xmin:g}, {xmax:g}], y in [{ymin:g}, {ymax:g}]): is --frame right?"
                )
        labels = assoc.step(item)
        if on_frame is not None:
            on_frame(item, labels)
    outcome = assoc.finish()
    taken = {o.id for o in scene.objects}
    new_ids: dict[int, str] = {}
    appends: list[tuple[float, Append]] = []
    for s in outcome.seen:
        data = {"x": _mm(s.x), "y": _mm(s.y), "source": source}
        appends.append((s.time, Append(OBJECT_SEEN, s.id, data, _iso(s.time))))
    objects = {o.id: o for o in scene.objects}
    for s, _ in outcome.moved:
        fixed = objects[s.id].area
        area = area_at(scene, s.x, s.y) if fixed is not None else None
        data = {"x": _mm(s.x), "y": _mm(s.y), "area": area, "source": source}
        appends.append((s.time, Append(OBJECT_MOVED, s.id, data, _iso(s.time))))
    priors = store.config.priors
    fresh = sorted({a.class_ for a in outcome.added if a.class_ not in priors})
    p_owned = dict(classify(fresh, scene.environment)) if classify and fresh else {}
    embeds = "embedding" in type(scene.objects[0]).model_fields
    for a in outcome.added:
        oid = new_ids[a.serial] = _new_id(a.class_, taken)
        fields: dict[str, Any] = {"id": oid, "class": a.class_, "x": _mm(a.x), "y": _mm(a.y)}
        for name in ("color", "size", "shape"):
            if getattr(a, name) is not None:
                fields[name] = getattr(a, name)
        if embeds and a.embedding is not None:
            fields["embedding"] = [round(v, 6) for v in a.embedding]
        payload: dict[str, Any] = {"object": fields, "source": source}
        if a.class_ in fresh:
            payload["p_owned"] = round(float(p_owned.get(a.class_, 1.0)), 6)
        appends.append((a.time, Append(OBJECT_ADDED, oid, payload, _iso(a.time))))
    for u in uses:
        data = {"user": u.owner, "source": source}
        appends.append((u.time, Append(SEEN_USING, u.object_id, data, _iso(u.time))))
    # adds first at equal times, so that nothing refers to an object not there yet
    order = sorted(appends, key=lambda ta: (ta[0], ta[1].kind != OBJECT_ADDED))
    items_ = [a for _, a in order]
    events = [] if dry_run else store.append_all(items_)
    strangers = sorted(people.strangers) if people else []
    persons = people.positions if people else 0
    return Report(outcome, events, items_, new_ids, uses, strangers, persons)


def _mm(v: float) -> float:
    return round(float(v), DECIMALS)


def _iso(t: float) -> str:
    return format_time(datetime.fromtimestamp(float(t), UTC))


def _new_id(class_: str, taken: set[str]) -> str:
    """``<class>-<k>``, the class lower-case with runs of other characters as ``-``, and
    ``k`` the least number not taken; the id is then taken."""
    slug = re.sub(r"[^0-9a-z]+", "-", class_.lower()).strip("-")[:60] or "object"
    k = 1
    while f"{slug}-{k}" in taken:
        k += 1
    oid = f"{slug}-{k}"
    taken.add(oid)
    return oid

"""People near things: a person who stays near an object becomes observed-use evidence.

A :class:`Proximity` is fed person positions in time order (:meth:`Proximity.step`). A
*visit* of a person to an object starts at the first position within ``near`` metres of it
and lasts while their positions stay within ``near`` and come no more than
:data:`VISIT_GAP` seconds apart; a visit that has lasted ``dwell`` seconds gives one
:class:`Use` (one ``seen_using`` event, the weak observed-use modality of the model), never
more than one per visit. Person ids are mapped to owners by ``people`` (a label map, or the
owners' names themselves); positions of a person who is no owner are counted and give no
evidence.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from actowl.observe.records import Person

#: Seconds without a position of the person after which a visit has ended: person trackers
#: publish at 1 Hz or more, so five missing positions mean the person was lost.
VISIT_GAP = 5.0


@dataclass(frozen=True)
class Use:
    """``owner`` was seen using the object ``object_id`` (at ``time``, seconds)."""

    object_id: str
    owner: str
    time: float


@dataclass
class _Visit:
    start: float
    last: float
    told: bool = False


@dataclass
class Proximity:
    """Visits of people to objects (see the module).

    Parameters
    ----------
    near : float
        Metres: how close counts as near.
    dwell : float
        Seconds a visit lasts before it is evidence.
    owner_of : callable
        ``owner_of(person_id)``: the owner a person is, or None for someone who is no owner.
    """

    near: float
    dwell: float
    owner_of: Callable[[str], str | None]
    visits: dict[str, dict[int, _Visit]] = field(default_factory=dict)
    strangers: set[str] = field(default_factory=set)
    positions: int = 0

    def __post_init__(self) -> None:
        if not 0.0 < self.near <= 100.0:
            raise ValueError(f"near must be in (0, 100] metres, not {self.near!r}")
        if not 0.0 <= self.dwell <= 86400.0:
            raise ValueError(f"dwell must be in [0, 86400] seconds, not {self.dwell!r}")

    def step(self, p: Person, positions: np.ndarray, ids: Sequence[str]) -> list[Use]:
        """The uses one position gives; ``positions`` (K, 2) are the objects', ``ids`` theirs."""
        self.positions += 1
        owner = self.owner_of(p.id)
        if owner is None:
            self.strangers.add(p.id)
            return []
        d2 = ((positions - np.array([p.x, p.y])) ** 2).sum(axis=1)
        close = set(np.flatnonzero(d2 <= self.near**2).tolist())
        old = self.visits.get(p.id, {})
        now: dict[int, _Visit] = {}
        out = []
        for k in sorted(close):
            v = old.get(k)
            if v is None or p.time - v.last > VISIT_GAP:
                v = _Visit(p.time, p.time)
            v.last = p.time
            if not v.told and v.last - v.start >= self.dwell:
                v.told = True
                out.append(Use(ids[k], owner, p.time))
            now[k] = v
        self.visits[p.id] = now
        return out

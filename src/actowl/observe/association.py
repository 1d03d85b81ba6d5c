"""Which known object each detection is: a likelihood gate, an optimal assignment, tracks.

An :class:`Associator` is made from the objects a store knows (:class:`Known`) and fed one
:class:`~actowl.observe.records.Frame` at a time (:meth:`Associator.step`). It keeps, for the
run, how often and where each known object was seen, and *tentative tracks* for detections
that match no known object. At the end (:meth:`Associator.finish`) it says what the run
found (:class:`Outcome`): objects seen where they are, known objects seen elsewhere (a
move), and new objects.

The rule, per frame (stage 1)
-----------------------------
A detection *d* and a candidate *c* (a known object or a tentative track) are compatible when

* they are of the same class (a hard gate: there is no class confusion model);
* the squared distance is within the gate, ``|d - c|^2 <= chi2_2(p) * var`` with
  ``var = sigma^2 (1 + 1/n)`` (the detection's noise plus that of the candidate's mean of
  ``n`` sightings; a known object counts as ``n = 1``) and ``chi2_2(p)`` the gate
  probability's quantile of the chi-square law with 2 degrees of freedom (p = 0.999: a true
  match is refused once in a thousand);
* when both carry an embedding, their cosine is at least ``min_cosine``.

Their cost is the negative log-likelihood ratio of the match against "not this one":
``d^2 / (2 var)``, plus ``-log(attribute_error)`` for each of colour, size and shape that
both give and that differ (a detector misreads an attribute with probability
``attribute_error``), plus ``kappa (1 - cos)`` for embeddings (a von Mises-Fisher likelihood
of concentration ``kappa``), minus ``log(track_ratio)`` when the detector's tracking id is
the one the candidate had last. A detection left unmatched costs the gate itself,
``chi2_2(p) / 2``: the assignment (``scipy.optimize.linear_sum_assignment`` over the frame's
detections and their candidates, with one "unmatched" column per detection) matches a
detection only where that is better than leaving it. Two detections of one frame never go
to the same object.

Detections below ``min_score`` are ignored. An unmatched detection starts a tentative
track; a track is *confirmed* after ``min_hits`` frames with a match, and a track not
confirmed and not matched for ``track_timeout`` seconds is dropped (a blip: a false
positive, seen once, does not become an object).

The end of a run (stage 2)
--------------------------
Nothing is removed because it was not seen (there is no field of view). A known object may
have been moved; it is a *move candidate* only when

* no detection of the run matched it, and
* its place was *looked at and found empty*: it lay in the view of at least ``min_hits``
  frames (the confirmation rule's count: a present object is missed in all of them with
  probability ``miss ** min_hits``). No field of view is known, so a place counts as in
  view of a frame when it lies in the box the frame's detections span, widened by
  ``view_margin`` metres, or in a scene area some of the frame's detections are in (a robot
  that reports things in a room has been through the room); the larger of the two counts
  is taken.
  An object whose place the run never came near is not a candidate: not seeing it there
  says nothing.

The confirmed tracks and the move candidates are compared with the same class gate and
attribute (a difference refuses) and embedding gates, at cost ``kappa (1 - cos) + distance
/ move_scale`` (the negative log-likelihood of the track being that object, moved: a von
Mises-Fisher term for the embeddings and an exponential law of how far people carry things,
about a room). A pair is decided a move only when it is *unambiguous*: its cost is at least
``log(move_margin)`` below that of every other candidate for the track and of every other
track for the object (a likelihood ratio of ``move_margin`` against the second best; with
two candidates the chosen one is right with probability at least ``move_margin / (1 +
move_margin)``). Decided pairs leave the comparison, which is repeated until no pair is
decided; every other confirmed track is a new object. The reason: a wrong move hands one
object's answers to another, which the learner then believes (a wrong owner), while a new
object costs a question; so when two unseen objects of one look were both moved, or one
was moved and a new one of its look came in, the run adds new objects and the unseen ones
stay where they were last seen (their answers with them).

Memory is the known objects, the live tracks and the run's counts: flat in the length of
the stream.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree
from scipy.stats import chi2

from actowl.observe.records import Detection, Frame

#: The attribute fields compared (the scene's words).
ATTRIBUTES = ("color", "size", "shape")
#: A cost no match reaches (an infeasible pair in the assignment).
_NEVER = 1.0e9


@dataclass(frozen=True)
class Gate:
    """The association's parameters (see the module for each one's role).

    Attributes
    ----------
    sigma : float
        Standard deviation of a detection's position error per axis (metres).
    gate_probability : float
        The probability a true match falls inside the distance gate.
    min_score : float
        Detections scoring below it are ignored.
    min_hits : int
        Frames with a match a new track needs before it is an object.
    track_timeout : float
        Seconds without a match after which an unconfirmed track is dropped.
    attribute_error : float
        How often a detector gets colour, size or shape wrong.
    min_cosine : float
        The least cosine of two embeddings of one object.
    kappa : float
        Concentration of the embeddings' von Mises-Fisher likelihood.
    track_ratio : float
        How much likelier a match is when the detector's tracking id is the candidate's.
    move_scale : float
        Metres: the scale of how far people move things (stage 2).
    move_margin : float
        The likelihood ratio a move must have against the second best (stage 2).
    view_margin : float
        Metres a frame's view reaches beyond the box of its detections (stage 2).
    """

    sigma: float = 0.1
    gate_probability: float = 0.999
    min_score: float = 0.5
    min_hits: int = 3
    track_timeout: float = 2.0
    attribute_error: float = 0.1
    min_cosine: float = 0.5
    kappa: float = 10.0
    track_ratio: float = 10.0
    move_scale: float = 5.0
    move_margin: float = 20.0
    view_margin: float = 1.0

    def __post_init__(self) -> None:
        checks = (
            ("sigma", 0.0 < self.sigma <= 10.0, "in (0, 10] metres"),
            ("gate_probability", 0.5 <= self.gate_probability < 1.0, "in [0.5, 1)"),
            ("min_score", 0.0 <= self.min_score <= 1.0, "in [0, 1]"),
            ("min_hits", 1 <= self.min_hits <= 1000, "an integer in [1, 1000]"),
            ("track_timeout", 0.0 < self.track_timeout <= 3600.0, "in (0, 3600] seconds"),
            ("attribute_error", 0.0 < self.attribute_error < 1.0, "in (0, 1)"),
            ("min_cosine", -1.0 <= self.min_cosine <= 1.0, "in [-1, 1]"),
            ("kappa", 0.0 <= self.kappa <= 1000.0, "in [0, 1000]"),
            ("track_ratio", 1.0 <= self.track_ratio <= 1e6, "in [1, 1e6]"),
            ("move_scale", 0.0 < self.move_scale <= 1e4, "in (0, 1e4] metres"),
            ("move_margin", 1.0 < self.move_margin <= 1e6, "in (1, 1e6]"),
            ("view_margin", 0.0 <= self.view_margin <= 100.0, "in [0, 100] metres"),
        )
        for name, ok, rule in checks:
            value = getattr(self, name)
            if not ok or (isinstance(value, float) and not math.isfinite(value)):
                raise ValueError(f"{name} must be {rule}, not {value!r}")

    @property
    def chi2(self) -> float:
        """The gate's squared Mahalanobis radius, chi2_2(gate_probability)."""
        return float(chi2.ppf(self.gate_probability, 2))


@dataclass(frozen=True)
class Known:
    """An object the store knows: where it was last known to be, and what it looks like."""

    id: str
    class_: str
    x: float
    y: float
    color: str | None = None
    size: str | None = None
    shape: str | None = None
    embedding: np.ndarray | None = None  # unit length


@dataclass
class Track:
    """A tentative object: detections that matched no known object, and their mean."""

    serial: int
    class_: str
    code: int
    sx: float
    sy: float
    hits: int
    first: float
    last: float
    track: str | None
    attrs: dict[str, dict[str, int]] = field(default_factory=dict)
    embedding: np.ndarray | None = None  # sum of unit embeddings

    @property
    def x(self) -> float:
        return self.sx / self.hits

    @property
    def y(self) -> float:
        return self.sy / self.hits

    def attribute(self, name: str) -> str | None:
        """The word most of its detections gave (ties: the first in alphabetical order)."""
        votes = self.attrs.get(name)
        if not votes:
            return None
        return sorted(votes.items(), key=lambda kv: (-kv[1], kv[0]))[0][0]

    def codes(self) -> list[int]:
        """Its attributes' words as :func:`_attr_code` numbers (-1: none given)."""
        return [_attr_code(self.attribute(a)) for a in ATTRIBUTES]

    def unit_embedding(self) -> np.ndarray | None:
        if self.embedding is None:
            return None
        norm = float(np.linalg.norm(self.embedding))
        return self.embedding / norm if norm > 0 else None


@dataclass(frozen=True)
class Sighting:
    """A known object seen during the run: its id, mean observed position, last time."""

    id: str
    x: float
    y: float
    time: float
    hits: int


@dataclass(frozen=True)
class NewObject:
    """A confirmed track that is no known object: what an ``object_added`` will hold."""

    serial: int
    class_: str
    x: float
    y: float
    time: float
    hits: int
    color: str | None
    size: str | None
    shape: str | None
    embedding: tuple[float, ...] | None


@dataclass(frozen=True)
class Outcome:
    """What a run found.

    Attributes
    ----------
    seen : list of Sighting
        Known objects seen near where they are.
    moved : list of tuple (Sighting, int)
        Known objects seen elsewhere, each with the serial of the track that was it.
    added : list of NewObject
    counts : dict
        frames, detections, ignored (below min_score), matched, blips (tracks dropped).
    """

    seen: list[Sighting]
    moved: list[tuple[Sighting, int]]
    added: list[NewObject]
    counts: dict[str, int]


#: What :meth:`Associator.step` says of each detection: ("known", index into the known
#: objects), ("track", a track's serial) or None (ignored, below min_score).
Label = tuple[str, int] | None


class Associator:
    """Associates a run's frames with known objects (see the module for the rule)."""

    def __init__(
        self,
        known: Sequence[Known],
        gate: Gate | None = None,
        areas: Sequence[tuple[float, float, float, float]] = (),
    ):
        self.gate = gate or Gate()
        self.known = list(known)
        self._codes: dict[str, int] = {}
        k = len(self.known)
        self.pos = np.array([[o.x, o.y] for o in self.known], dtype=np.float64).reshape(k, 2)
        self.cls = np.array([self._code(o.class_) for o in self.known], dtype=np.int64)
        dims = {len(o.embedding) for o in self.known if o.embedding is not None}
        self._dim = dims.pop() if len(dims) == 1 else None
        self.emb: np.ndarray | None = None
        if self._dim is not None:
            self.emb = np.full((k, self._dim), np.nan)  # an object without one compares as NaN
            for i, o in enumerate(self.known):
                if o.embedding is not None and o.embedding.shape == (self._dim,):
                    self.emb[i] = o.embedding
        self.attr_codes = np.array(
            [[_attr_code(getattr(o, a)) for a in ATTRIBUTES] for o in self.known], dtype=np.int64
        ).reshape(k, 3)
        self.hits = np.zeros(k, dtype=np.int64)
        self.sums = np.zeros((k, 2))
        self.last = np.full(k, np.nan)
        self.looked = np.zeros(k, dtype=np.int64)  # frames whose view held the object's place
        self.areas = np.array(areas, dtype=np.float64).reshape(-1, 4)  # xmin, ymin, xmax, ymax
        self.area_of = self._area_index(self.pos)
        self.area_looks = np.zeros(len(self.areas), dtype=np.int64)  # frames seen in each area
        self.last_track = np.full(k, None, dtype=object)
        self.tracks: list[Track] = []
        self._serial = 0
        self.counts = {"frames": 0, "detections": 0, "ignored": 0, "matched": 0, "blips": 0}
        self._chi2 = self.gate.chi2
        self._var_known = self.gate.sigma**2 * 2.0
        self._unmatched = self._chi2 / 2.0
        self._attr_cost = -math.log(self.gate.attribute_error)
        self._track_bonus = math.log(self.gate.track_ratio)
        # the known objects stay where they are during a run: one tree finds those in reach
        self._radius = math.sqrt(self._chi2 * self._var_known) * (1.0 + 1e-9)
        self._tree = cKDTree(self.pos)

    def _code(self, class_: str) -> int:
        return self._codes.setdefault(class_, len(self._codes))

    # -- stage 1 -------------------------------------------------------------------------
    def step(self, frame: Frame) -> list[Label]:
        """Associate one frame's detections; one :data:`Label` per detection, in order."""
        g = self.gate
        self.counts["frames"] += 1
        self.counts["detections"] += len(frame.detections)
        labels: list[Label] = [None] * len(frame.detections)
        now = frame.time
        self._expire(now)  # a track lost for longer than the timeout cannot be matched now
        idx = [i for i, d in enumerate(frame.detections) if d.score >= g.min_score]
        self.counts["ignored"] += len(frame.detections) - len(idx)
        if not idx:
            return labels
        dets = [frame.detections[i] for i in idx]
        pos = np.array([(d.x, d.y) for d in dets], dtype=np.float64)
        codes = np.array([self._code(d.class_) for d in dets], dtype=np.int64)
        self._look(pos)
        cost, kcols, tcols = self._costs(dets, pos, codes)
        rows, cols = linear_sum_assignment(cost)
        nk, nc = len(kcols), len(kcols) + len(tcols)
        for r, c in zip(rows.tolist(), cols.tolist()):
            det = dets[r]
            if c >= nc or cost[r, c] >= _NEVER:
                t = self._new_track(det, int(codes[r]), now)
                labels[idx[r]] = ("track", t.serial)
                continue
            self.counts["matched"] += 1
            if c < nk:
                k = int(kcols[c])
                self.hits[k] += 1
                self.sums[k] += pos[r]
                self.last[k] = now
                self.last_track[k] = det.track
                labels[idx[r]] = ("known", k)
            else:
                t = self.tracks[int(tcols[c - nk])]
                self._hit(t, det, now)
                labels[idx[r]] = ("track", t.serial)
        return labels

    def _area_index(self, pos: np.ndarray) -> np.ndarray:
        """Per position, the index of the first area box holding it; -1: none."""
        if not len(self.areas) or not len(pos):
            return np.full(len(pos), -1, dtype=np.int64)
        a = self.areas
        inside = (
            (pos[:, None, 0] >= a[None, :, 0]) & (pos[:, None, 1] >= a[None, :, 1])
            & (pos[:, None, 0] <= a[None, :, 2]) & (pos[:, None, 1] <= a[None, :, 3])
        )  # fmt: skip
        return np.where(inside.any(axis=1), inside.argmax(axis=1), -1)

    def _look(self, pos: np.ndarray) -> None:
        """Count the frame's view: for the known objects whose place is in the box of its
        detections widened by ``view_margin``, and for the areas its detections are in."""
        if not len(self.known):
            return
        lo = pos.min(axis=0) - self.gate.view_margin
        hi = pos.max(axis=0) + self.gate.view_margin
        centre = (lo + hi) / 2.0
        reach = float(np.hypot(*(hi - lo))) / 2.0 * (1.0 + 1e-9)
        near = np.asarray(self._tree.query_ball_point(centre, reach), dtype=np.int64)
        if len(near):
            p = self.pos[near]
            self.looked[near[((p >= lo) & (p <= hi)).all(axis=1)]] += 1
        if len(self.areas):
            found = np.unique(self._area_index(pos))
            self.area_looks[found[found >= 0]] += 1

    def _costs(
        self, dets: list[Detection], pos: np.ndarray, codes: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The frame's cost matrix (D, Ck + Ct + D) and the candidates (indices of known
        objects, of tracks) its first Ck + Ct columns stand for."""
        g = self.gate
        n = len(dets)
        # known objects: only those some detection's gate reaches
        if len(self.known):
            near = self._tree.query_ball_point(pos, self._radius)
            kcols = np.unique(np.fromiter(itertools.chain.from_iterable(near), dtype=np.int64))
        else:
            kcols = np.zeros(0, dtype=np.int64)
        cpos, ccls, cvar = self.pos[kcols], self.cls[kcols], np.full(len(kcols), self._var_known)
        cattr, ctrack = self.attr_codes[kcols], self.last_track[kcols]
        tcols = np.zeros(0, dtype=np.int64)
        present = set(codes.tolist())
        where = [i for i, t in enumerate(self.tracks) if t.code in present]
        live = [self.tracks[i] for i in where]
        if live:
            tpos = np.array([(t.sx / t.hits, t.sy / t.hits) for t in live])
            tvar = g.sigma**2 * (1.0 + 1.0 / np.array([t.hits for t in live], dtype=np.float64))
            tcode = np.array([t.code for t in live], dtype=np.int64)
            d2t = ((pos[:, None, :] - tpos[None, :, :]) ** 2).sum(-1)
            okt = (d2t <= self._chi2 * tvar[None, :]) & (codes[:, None] == tcode[None, :])
            reach = np.flatnonzero(okt.any(axis=0))
            if len(reach):
                chosen = [live[int(c)] for c in reach]
                tcols = np.array(where, dtype=np.int64)[reach]
                cpos = np.concatenate([cpos, tpos[reach]])
                ccls = np.concatenate([ccls, tcode[reach]])
                cvar = np.concatenate([cvar, tvar[reach]])
                tattr = np.array([t.codes() for t in chosen], dtype=np.int64)
                cattr = np.concatenate([cattr, tattr])
                ctrack = np.concatenate([ctrack, np.array([t.track for t in chosen], dtype=object)])
        d2 = ((pos[:, None, :] - cpos[None, :, :]) ** 2).sum(-1)  # (D, C)
        feasible = (d2 <= self._chi2 * cvar[None, :]) & (codes[:, None] == ccls[None, :])
        cost = d2 / (2.0 * cvar)[None, :]
        if cost.shape[1]:
            # attributes both give and that differ
            dattr = np.array([[_attr_code(d.color), _attr_code(d.size), _attr_code(d.shape)]
                              for d in dets], dtype=np.int64)  # fmt: skip
            differ = (dattr[:, None, :] >= 0) & (cattr[None, :, :] >= 0)
            differ &= dattr[:, None, :] != cattr[None, :, :]
            cost += differ.sum(axis=2) * self._attr_cost
            # the tracking id the candidate had last
            dtrack = np.array([d.track for d in dets], dtype=object)
            if any(t is not None for t in dtrack):
                same = (dtrack[:, None] == ctrack[None, :]) & (dtrack != None)[:, None]  # noqa: E711
                cost -= same.astype(np.float64) * self._track_bonus
            # embeddings, where both have one
            if any(d.embedding is not None for d in dets):
                cos = self._cosines(dets, kcols, [self.tracks[int(c)] for c in tcols])
                if cos is not None:
                    both = ~np.isnan(cos)
                    feasible &= ~both | (cos >= g.min_cosine)
                    cost += np.where(both, g.kappa * (1.0 - np.nan_to_num(cos)), 0.0)
        cost = np.where(feasible, cost, _NEVER)
        unmatched = np.full((n, n), _NEVER)
        np.fill_diagonal(unmatched, self._unmatched)
        return np.concatenate([cost, unmatched], axis=1), kcols, tcols

    def _cosines(
        self, dets: list[Detection], kcols: np.ndarray, tracks: list[Track]
    ) -> np.ndarray | None:
        """(D, C) cosines of detections' and candidates' embeddings, NaN where either has
        none (or they differ in length); None when no dimension is known."""
        if self._dim is None:
            dims = {d.embedding.shape[0] for d in dets if d.embedding is not None}
            if len(dims) != 1:
                return None
            self._dim = dims.pop()
        dim = self._dim
        demb = np.full((len(dets), dim), np.nan)
        for i, d in enumerate(dets):
            if d.embedding is not None and d.embedding.shape == (dim,):
                demb[i] = d.embedding
        kemb = self.emb[kcols] if self.emb is not None else np.full((len(kcols), dim), np.nan)
        temb = np.full((len(tracks), dim), np.nan)
        for i, t in enumerate(tracks):
            u = t.unit_embedding()
            if u is not None and u.shape == (dim,):
                temb[i] = u
        return demb @ np.concatenate([kemb, temb], axis=0).T

    def _new_track(self, det: Detection, code: int, now: float) -> Track:
        self._serial += 1
        t = Track(self._serial, det.class_, code, 0.0, 0.0, 0, now, now, None)
        self.tracks.append(t)
        self._hit(t, det, now)
        return t

    @staticmethod
    def _hit(t: Track, det: Detection, now: float) -> None:
        t.sx += det.x
        t.sy += det.y
        t.hits += 1
        t.last = now
        t.track = det.track
        for a in ATTRIBUTES:
            word = getattr(det, a)
            if word is not None:
                votes = t.attrs.setdefault(a, {})
                votes[word] = votes.get(word, 0) + 1
        if det.embedding is not None:
            t.embedding = (
                det.embedding.copy() if t.embedding is None else t.embedding + det.embedding
            )

    def _expire(self, now: float) -> None:
        g = self.gate
        keep = []
        for t in self.tracks:
            if t.hits < g.min_hits and now - t.last > g.track_timeout:
                self.counts["blips"] += 1
            else:
                keep.append(t)
        self.tracks = keep

    # -- stage 2 -------------------------------------------------------------------------
    def views(self) -> np.ndarray:
        """Per known object, the frames whose view held its place: the more of those that
        held it in their widened box and those with detections in its area."""
        if not len(self.areas):
            return self.looked.copy()
        by_area = np.where(self.area_of >= 0, self.area_looks[np.maximum(self.area_of, 0)], 0)
        return np.maximum(self.looked, by_area)

    def candidates(self) -> np.ndarray:
        """The move candidates: known objects no detection matched whose place was in the
        view of at least ``min_hits`` frames (indices into the known objects)."""
        return np.flatnonzero((self.hits == 0) & (self.views() >= self.gate.min_hits))

    def finish(self) -> Outcome:
        """What the run found (see the module's "end of a run")."""
        g = self.gate
        confirmed = [t for t in self.tracks if t.hits >= g.min_hits]
        self.counts["blips"] += len(self.tracks) - len(confirmed)
        seen = [
            Sighting(self.known[k].id, float(self.sums[k, 0] / self.hits[k]),
                     float(self.sums[k, 1] / self.hits[k]), float(self.last[k]),
                     int(self.hits[k]))
            for k in np.flatnonzero(self.hits > 0)
        ]  # fmt: skip
        unseen = self.candidates()
        moved: list[tuple[Sighting, int]] = []
        matched_tracks: set[int] = set()
        if confirmed and len(unseen):
            cost = self.move_costs(confirmed, unseen)
            for r, c in decide_moves(cost, math.log(g.move_margin)):
                t, o = confirmed[r], self.known[int(unseen[c])]
                moved.append((Sighting(o.id, t.x, t.y, t.last, t.hits), t.serial))
                matched_tracks.add(t.serial)
        moved.sort(key=lambda m: m[1])
        added = [
            NewObject(t.serial, t.class_, t.x, t.y, t.last, t.hits, t.attribute("color"),
                      t.attribute("size"), t.attribute("shape"),
                      None if (u := t.unit_embedding()) is None else tuple(float(v) for v in u))
            for t in confirmed
            if t.serial not in matched_tracks
        ]  # fmt: skip
        return Outcome(seen, moved, added, dict(self.counts))

    def move_costs(self, tracks: list[Track], unseen: np.ndarray) -> np.ndarray:
        """(T, U) negative log-likelihoods of each track being each unseen object, moved;
        ``inf`` where a gate refuses (another class, an attribute that differs, embeddings
        below ``min_cosine``)."""
        g = self.gate
        tpos = np.array([(t.x, t.y) for t in tracks])
        tcode = np.array([t.code for t in tracks], dtype=np.int64)
        tattr = np.array([t.codes() for t in tracks], dtype=np.int64)
        opos, ocode, oattr = self.pos[unseen], self.cls[unseen], self.attr_codes[unseen]
        ok = tcode[:, None] == ocode[None, :]
        both = (tattr[:, None, :] >= 0) & (oattr[None, :, :] >= 0)
        ok &= ~(both & (tattr[:, None, :] != oattr[None, :, :])).any(axis=2)
        dist = np.sqrt(((tpos[:, None, :] - opos[None, :, :]) ** 2).sum(-1))
        cost = dist / g.move_scale
        if self.emb is not None or any(t.embedding is not None for t in tracks):
            dim = self._dim
            if dim is not None:
                temb = np.full((len(tracks), dim), np.nan)
                for i, t in enumerate(tracks):
                    u = t.unit_embedding()
                    if u is not None and u.shape == (dim,):
                        temb[i] = u
                oemb = (
                    self.emb[unseen]
                    if self.emb is not None
                    else np.full((len(unseen), dim), np.nan)
                )
                cos = temb @ oemb.T
                has = ~np.isnan(cos)
                ok &= ~has | (cos >= g.min_cosine)
                cost = cost + np.where(has, g.kappa * (1.0 - np.nan_to_num(cos)), 0.0)
        return np.where(ok, cost, np.inf)


def decide_moves(cost: np.ndarray, margin: float) -> list[tuple[int, int]]:
    """The (track, object) pairs of ``cost`` (T, U; ``inf``: refused) decided as moves: a
    pair whose cost is at least ``margin`` (> 0) below every other finite cost in its row
    and in its column; decided pairs leave the matrix and the rule is applied again, until no
    pair is decided."""
    c = np.array(cost, dtype=np.float64)
    out: list[tuple[int, int]] = []
    while np.isfinite(c).any():
        decided = []
        for r in np.flatnonzero(np.isfinite(c).any(axis=1)):
            k = int(np.argmin(c[r]))
            best = c[r, k]
            row = np.delete(c[r], k)
            col = np.delete(c[:, k], r)
            if (row.size == 0 or row.min() - best >= margin) and (
                col.size == 0 or col.min() - best >= margin
            ):
                decided.append((int(r), k))
        if not decided:
            break
        for row_, col_ in decided:
            out.append((row_, col_))
            c[row_, :] = np.inf
            c[:, col_] = np.inf
    return sorted(out)


#: Attribute words as small integers (the scene's words; -1: not given).
_WORDS: dict[str, int] = {}


def _attr_code(word: str | None) -> int:
    if word is None:
        return -1
    return _WORDS.setdefault(word, len(_WORDS))

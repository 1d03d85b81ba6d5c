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
Nothing is removed because it was not seen (there is no field of view). A known object that
no detection of the run matched may have been moved: the confirmed tracks and these unseen
objects are assigned once more, with the same class, attribute (here a difference refuses)
and embedding gates, at cost ``kappa (1 - cos) + distance / move_scale`` (the nearer of two
otherwise equal candidates: how far people carry things, about a room). A matched track is
that object, moved; an unmatched one is a new object. Without embeddings or attributes
two unseen objects of one class that were both moved are told apart by distance only.

Memory is the known objects, the live tracks and the run's counts: flat in the length of
the stream.
"""

from __future__ import annotations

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
        Metres: the scale of how far people move things (stage 2's tie-break).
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

    def __init__(self, known: Sequence[Known], gate: Gate | None = None):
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
            self.emb = np.zeros((k, self._dim))
            for i, o in enumerate(self.known):
                if o.embedding is not None:
                    self.emb[i] = o.embedding
        self.attr_codes = np.array(
            [[_attr_code(getattr(o, a)) for a in ATTRIBUTES] for o in self.known], dtype=np.int64
        ).reshape(k, 3)
        if self.emb is not None:  # an object without an embedding compares as NaN
            missing = np.array([o.embedding is None for o in self.known])
            self.emb[missing] = np.nan
        self.hits = np.zeros(k, dtype=np.int64)
        self.sums = np.zeros((k, 2))
        self.last = np.full(k, np.nan)
        self.last_track: list[str | None] = [None] * k
        self.tracks: list[Track] = []
        self._serial = 0
        self.counts = {"frames": 0, "detections": 0, "ignored": 0, "matched": 0, "blips": 0}
        self._chi2 = self.gate.chi2
        self._var_known = self.gate.sigma**2 * 2.0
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
        if idx:
            dets = [frame.detections[i] for i in idx]
            pos = np.array([[d.x, d.y] for d in dets])
            codes = np.array([self._code(d.class_) for d in dets])
            cost, columns = self._costs(dets, pos, codes)
            rows, cols = linear_sum_assignment(cost)
            nk = len(columns[0])
            for r, c in zip(rows, cols):
                det = dets[r]
                if c >= len(columns[0]) + len(columns[1]) or cost[r, c] >= _NEVER:
                    t = self._new_track(det, codes[r], now)
                    labels[idx[r]] = ("track", t.serial)
                    continue
                self.counts["matched"] += 1
                if c < nk:
                    k = int(columns[0][c])
                    self.hits[k] += 1
                    self.sums[k] += pos[r]
                    self.last[k] = now
                    self.last_track[k] = det.track
                    labels[idx[r]] = ("known", k)
                else:
                    t = self.tracks[int(columns[1][c - nk])]
                    self._hit(t, det, now)
                    labels[idx[r]] = ("track", t.serial)
        return labels

    def _costs(
        self, dets: list[Detection], pos: np.ndarray, codes: np.ndarray
    ) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
        """The frame's cost matrix (D, Ck + Ct + D) and the candidates' indices (known
        objects, tracks) its first Ck + Ct columns stand for."""
        g = self.gate
        n = len(dets)
        # known objects: only those some detection's gate reaches
        near = self._tree.query_ball_point(pos, self._radius) if len(self.known) else []
        kcols = np.unique(np.fromiter((k for ks in near for k in ks), dtype=np.int64))
        d2k = ((pos[:, None, :] - self.pos[None, kcols, :]) ** 2).sum(-1)  # (D, Ck)
        okk = (d2k <= self._chi2 * self._var_known) & (codes[:, None] == self.cls[None, kcols])
        d2 = [d2k]
        var = [np.full(len(kcols), self._var_known)]
        ok = [okk]
        attrs = [self.attr_codes[kcols]]
        tracks = [self.last_track[k] for k in kcols]
        embs: list[np.ndarray | None] = [None if self.emb is None else self.emb[kcols]]
        tcols = np.arange(len(self.tracks))
        if len(self.tracks):
            tpos = np.array([[t.x, t.y] for t in self.tracks])
            tvar = g.sigma**2 * (1.0 + 1.0 / np.array([t.hits for t in self.tracks]))
            tcode = np.array([t.code for t in self.tracks])
            d2t = ((pos[:, None, :] - tpos[None, :, :]) ** 2).sum(-1)
            okt = (d2t <= self._chi2 * tvar[None, :]) & (codes[:, None] == tcode[None, :])
            tcols = np.flatnonzero(okt.any(axis=0))
            chosen = [self.tracks[int(c)] for c in tcols]
            d2.append(d2t[:, tcols])
            var.append(tvar[tcols])
            ok.append(okt[:, tcols])
            attrs.append(np.array([[_attr_code(t.attribute(a)) for a in ATTRIBUTES]
                                   for t in chosen], dtype=np.int64).reshape(-1, 3))  # fmt: skip
            tracks.extend(t.track for t in chosen)
            embs.append(self._track_embeddings(chosen))
        cost = np.concatenate(d2, axis=1) / (2.0 * np.concatenate(var))[None, :]
        feasible = np.concatenate(ok, axis=1)
        if cost.shape[1]:
            # attributes both give and that differ
            dattr = np.array([[_attr_code(getattr(d, a)) for a in ATTRIBUTES] for d in dets])
            cattr = np.concatenate(attrs, axis=0)
            differ = (dattr[:, None, :] >= 0) & (cattr[None, :, :] >= 0)
            differ &= dattr[:, None, :] != cattr[None, :, :]
            cost += differ.sum(axis=2) * -math.log(g.attribute_error)
            # the tracking id the candidate had last
            same = np.array([[d.track is not None and d.track == t for t in tracks] for d in dets],
                            dtype=bool).reshape(n, -1)  # fmt: skip
            cost -= same * math.log(g.track_ratio)
            # embeddings, where both have one
            cos = self._cosines(dets, embs, [len(kcols), len(tcols)])
            if cos is not None:
                both = ~np.isnan(cos)
                feasible &= ~both | (cos >= g.min_cosine)
                cost += np.where(both, g.kappa * (1.0 - np.nan_to_num(cos)), 0.0)
        cost = np.where(feasible, cost, _NEVER)
        unmatched = np.full((n, n), _NEVER)
        np.fill_diagonal(unmatched, self._chi2 / 2.0)
        return np.concatenate([cost, unmatched], axis=1), (kcols, tcols)

    def _track_embeddings(self, tracks: list[Track]) -> np.ndarray | None:
        if self._dim is None:
            dims = {t.embedding.shape[0] for t in tracks if t.embedding is not None}
            if len(dims) != 1:
                return None
            self._dim = dims.pop()
        out = np.full((len(tracks), self._dim), np.nan)
        for i, t in enumerate(tracks):
            u = t.unit_embedding()
            if u is not None and u.shape == (self._dim,):
                out[i] = u
        return out

    def _cosines(
        self, dets: list[Detection], embs: list[np.ndarray | None], sizes: list[int]
    ) -> np.ndarray | None:
        """(D, C) cosines of detections' and candidates' embeddings, NaN where either has
        none (or they differ in length); None when no detection has one."""
        if all(d.embedding is None for d in dets):
            return None
        dim = self._dim if self._dim is not None else next(
            d.embedding.shape[0] for d in dets if d.embedding is not None)  # fmt: skip
        demb = np.full((len(dets), dim), np.nan)
        for i, d in enumerate(dets):
            if d.embedding is not None and d.embedding.shape == (dim,):
                demb[i] = d.embedding
        parts = [np.full((size, dim), np.nan) if e is None or e.shape[1] != dim else e
                 for e, size in zip(embs, sizes)]  # fmt: skip
        return demb @ np.concatenate(parts, axis=0).T

    def _new_track(self, det: Detection, code: int, now: float) -> Track:
        self._serial += 1
        t = Track(self._serial, det.class_, int(code), 0.0, 0.0, 0, now, now, None)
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
    def finish(self) -> Outcome:
        """What the run found (see the module's "end of a run")."""
        g = self.gate
        confirmed = [t for t in self.tracks if t.hits >= g.min_hits]
        self.counts["blips"] += len(self.tracks) - len(confirmed)
        unseen = np.flatnonzero(self.hits == 0)
        seen = [
            Sighting(self.known[k].id, float(self.sums[k, 0] / self.hits[k]),
                     float(self.sums[k, 1] / self.hits[k]), float(self.last[k]),
                     int(self.hits[k]))
            for k in np.flatnonzero(self.hits > 0)
        ]  # fmt: skip
        moved: list[tuple[Sighting, int]] = []
        matched_tracks: set[int] = set()
        if confirmed and len(unseen):
            cost = self._move_costs(confirmed, unseen)
            rows, cols = linear_sum_assignment(cost)
            for r, c in zip(rows, cols):
                if cost[r, c] >= _NEVER:
                    continue
                t, o = confirmed[r], self.known[int(unseen[c])]
                moved.append((Sighting(o.id, t.x, t.y, t.last, t.hits), t.serial))
                matched_tracks.add(t.serial)
        added = [
            NewObject(t.serial, t.class_, t.x, t.y, t.last, t.hits, t.attribute("color"),
                      t.attribute("size"), t.attribute("shape"),
                      None if (u := t.unit_embedding()) is None else tuple(float(v) for v in u))
            for t in confirmed
            if t.serial not in matched_tracks
        ]  # fmt: skip
        return Outcome(seen, moved, added, dict(self.counts))

    def _move_costs(self, tracks: list[Track], unseen: np.ndarray) -> np.ndarray:
        g = self.gate
        cost = np.full((len(tracks), len(unseen)), _NEVER)
        for r, t in enumerate(tracks):
            emb = t.unit_embedding()
            attrs = [t.attribute(a) for a in ATTRIBUTES]
            for c, k in enumerate(unseen):
                o = self.known[int(k)]
                if o.class_ != t.class_:
                    continue
                if any(a is not None and b is not None and a != b
                       for a, b in zip(attrs, (getattr(o, n) for n in ATTRIBUTES))):  # fmt: skip
                    continue
                value = math.hypot(t.x - o.x, t.y - o.y) / g.move_scale
                if emb is not None and o.embedding is not None:
                    cos = _cosine(emb, o.embedding)
                    if cos < g.min_cosine:
                        continue
                    value += g.kappa * (1.0 - cos)
                cost[r, c] = value
        return cost


#: Attribute words as small integers (the scene's words; -1: not given).
_WORDS: dict[str, int] = {}


def _attr_code(word: str | None) -> int:
    if word is None:
        return -1
    return _WORDS.setdefault(word, len(_WORDS))


def _cosine(a: np.ndarray, b: np.ndarray) -> float:
    if a.shape != b.shape:
        return -1.0  # embeddings of different models never match
    return float(np.dot(a, b))

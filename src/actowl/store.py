"""The persistent knowledge store: one SQLite file per household or laboratory.

A store holds

* the scene as first written, and its later edits (objects added, moved, removed) as events;
* the append-only log of every answer given (text, responder, what it was understood as, the
  confidence, the question it answered, the time), every skip and every undo;
* the configuration (particles, selector, the class priors of the pre-classification) and the
  seed.

The learner's state is never stored as the truth: :meth:`Store.learner` rebuilds it
deterministically from scene + log + seed (a :class:`~actowl.learner.Learner` with the same
seed, then ``tell``/``skip`` in log order), because the learner's UPDATE-MODEL is a pure
function of those. Posterior marginals are cached per log position only to answer read-only
requests quickly.

Durability: WAL journal, ``synchronous=FULL``, one ``BEGIN IMMEDIATE`` transaction per event.
A process killed at any moment loses no committed event and leaves a file that opens. A
second writer waits up to ``busy_timeout`` milliseconds and then gets :class:`StoreBusy`
("in use"), never a corrupt file.

Schema versions live in ``PRAGMA user_version``; :data:`MIGRATIONS` maps each version to the
function that brings a file from it to the next, starting from an empty file (version 0).
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from actowl.scene import SHARED, Scene, SceneError, scene_from_data

#: The schema version this code writes.
SCHEMA_VERSION = 1
#: Export format name and version (``actowl export``).
EXPORT_FORMAT = "actowl-store"
#: How long a writer waits for another process's transaction (milliseconds).
BUSY_TIMEOUT_MS = 5000

#: Event kinds of the log.
ANSWER, SKIP, UNDO = "answer", "skip", "undo"
OBJECT_ADDED, OBJECT_MOVED, OBJECT_REMOVED = "object_added", "object_moved", "object_removed"
EVENT_KINDS = (ANSWER, SKIP, UNDO, OBJECT_ADDED, OBJECT_MOVED, OBJECT_REMOVED)
#: What an answer event does to the learner: ``tell`` (an owner or shared), ``skip`` ("I don't
#: know") or ``none`` (not understood; the question is asked again).
EFFECTS = ("tell", "skip", "none")


class StoreError(ValueError):
    """A store that cannot be used (missing, not a store, newer schema, bad import)."""


class StoreBusy(StoreError):
    """Another process holds the store's write lock longer than the busy timeout."""


@dataclass(frozen=True)
class StoreConfig:
    """How the learner of a store is built.

    Attributes
    ----------
    particles : int
        R of the particle filter.
    selector : str
        Question selector (see :class:`~actowl.learner.LearnerConfig`).
    preclassify : bool
        Apply the shared/owned pre-classification (the ``actowl`` method).
    priors : mapping of class -> P(owned)
        The language backend's answer to Prompt 1 at creation time, stored so that rebuilding
        never depends on a backend that may have changed since.
    backend : str
        Name of the language backend used for questions and answers.
    """

    particles: int = 100
    selector: str = "paper-ig"
    preclassify: bool = True
    priors: Mapping[str, float] = field(default_factory=dict)
    backend: str = "rules"

    def to_json(self) -> dict[str, Any]:
        return {
            "particles": self.particles,
            "selector": self.selector,
            "preclassify": self.preclassify,
            "priors": dict(self.priors),
            "backend": self.backend,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> StoreConfig:
        try:
            return cls(
                particles=int(data.get("particles", 100)),
                selector=str(data.get("selector", "paper-ig")),
                preclassify=bool(data.get("preclassify", True)),
                priors={str(k): float(v) for k, v in dict(data.get("priors", {})).items()},
                backend=str(data.get("backend", "rules")),
            )
        except (TypeError, ValueError, AttributeError) as exc:
            raise StoreError(f"store configuration is malformed ({exc})") from None


@dataclass(frozen=True)
class Event:
    """One entry of the log.

    Attributes
    ----------
    seq : int
        Position in the log (1, 2, ...), the order the learner replays.
    kind : str
        One of :data:`EVENT_KINDS`.
    object_id : str or None
    data : dict
        Kind-specific fields. ``answer``: text, responder, owner (owner name, ``shared`` or
        ``unknown``), confidence, effect (:data:`EFFECTS`), question, reason. ``skip``:
        question. ``undo``: undoes (the seq undone). ``object_added``: object (scene-file
        form). ``object_moved``: x, y and optionally area.
    time : str
        ISO 8601 UTC time of the commit.
    """

    seq: int
    kind: str
    object_id: str | None
    data: dict[str, Any]
    time: str

    def to_json(self) -> dict[str, Any]:
        return {
            "seq": self.seq,
            "kind": self.kind,
            "object": self.object_id,
            "time": self.time,
            **self.data,
        }


# ------------------------------------------------------------------------------------------
# Schema and migrations
# ------------------------------------------------------------------------------------------
def _migrate_0_to_1(db: sqlite3.Connection) -> None:
    for statement in (
        "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
        "CREATE TABLE events (seq INTEGER PRIMARY KEY, kind TEXT NOT NULL, object_id TEXT,"
        " data TEXT NOT NULL, time TEXT NOT NULL)",
        "CREATE TABLE posterior_cache (seq INTEGER PRIMARY KEY, data TEXT NOT NULL)",
    ):
        db.execute(statement)


#: version -> function bringing a file from that version to version + 1 (inside a transaction).
MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {0: _migrate_0_to_1}


def migrate(db: sqlite3.Connection) -> int:
    """Bring an open database to :data:`SCHEMA_VERSION`; return the version it had.

    Raises
    ------
    StoreError
        For a file written by a newer version of actowl.
    """
    version = int(db.execute("PRAGMA user_version").fetchone()[0])
    if version > SCHEMA_VERSION:
        raise StoreError(
            f"store schema version {version} is newer than this actowl understands "
            f"({SCHEMA_VERSION}); upgrade actowl"
        )
    start = version
    while version < SCHEMA_VERSION:
        db.execute("BEGIN IMMEDIATE")
        try:
            MIGRATIONS[version](db)
            db.execute(f"PRAGMA user_version = {version + 1}")
            db.execute("COMMIT")
        except BaseException:
            db.execute("ROLLBACK")
            raise
        version += 1
    return start


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def _connect(path: Path) -> sqlite3.Connection:
    try:
        db = sqlite3.connect(
            str(path),
            timeout=BUSY_TIMEOUT_MS / 1000.0,
            isolation_level=None,
            check_same_thread=False,
        )
        db.execute(f"PRAGMA busy_timeout = {BUSY_TIMEOUT_MS}")
        mode = db.execute("PRAGMA journal_mode = WAL").fetchone()[0]
        if str(mode).lower() != "wal":
            raise StoreError(f"{path}: cannot switch the store to WAL mode (got {mode})")
        db.execute("PRAGMA synchronous = FULL")
        db.execute("PRAGMA foreign_keys = ON")
    except sqlite3.DatabaseError as exc:
        raise _db_error(path, exc) from None
    return db


def _db_error(path: Path, exc: sqlite3.Error) -> StoreError:
    text = str(exc)
    if "locked" in text or "busy" in text:
        return StoreBusy(
            f"{path} is in use by another process (waited {BUSY_TIMEOUT_MS / 1000:.0f} s); "
            "try again when it has finished"
        )
    if "not a database" in text or "malformed" in text:
        return StoreError(f"{path}: not an actowl store ({text})")
    return StoreError(f"{path}: {text}")


# ------------------------------------------------------------------------------------------
# The store
# ------------------------------------------------------------------------------------------
class Store:
    """An open store. Use :meth:`create` or :meth:`open`, and :meth:`close` (or ``with``)."""

    def __init__(self, path: Path, db: sqlite3.Connection):
        self.path = path
        self._db = db
        meta = dict(db.execute("SELECT key, value FROM meta").fetchall())
        for key in ("scene", "config", "seed"):
            if key not in meta:
                raise StoreError(f"{path}: not an actowl store (no {key} recorded)")
        try:
            self.base_scene: Scene = scene_from_data(json.loads(meta["scene"]))
        except SceneError as exc:
            raise StoreError(f"{path}: the stored scene is invalid: {exc.problems[0]}") from None
        self.config = StoreConfig.from_json(json.loads(meta["config"]))
        self.seed = int(meta["seed"])
        self.created = meta.get("created", "")

    # -- opening -----------------------------------------------------------------------
    @classmethod
    def create(
        cls,
        path: str | Path,
        scene: Scene,
        config: StoreConfig | None = None,
        seed: int = 0,
        *,
        force: bool = False,
    ) -> Store:
        """Make a new store for ``scene``.

        Raises
        ------
        StoreError
            If ``path`` exists (unless ``force``, which replaces it).
        """
        p = Path(path)
        if p.exists():
            if not force:
                raise StoreError(f"{p} already exists (use --force to replace it)")
            for suffix in ("", "-wal", "-shm"):
                Path(str(p) + suffix).unlink(missing_ok=True)
        if not p.parent.exists():
            raise StoreError(f"{p.parent}: no such directory")
        db = _connect(p)
        try:
            migrate(db)
            cfg = config or StoreConfig()
            with _transaction(db, p):
                rows = {
                    "scene": json.dumps(scene.to_dict(), ensure_ascii=False),
                    "config": json.dumps(cfg.to_json(), ensure_ascii=False),
                    "seed": str(int(seed)),
                    "created": _now(),
                }
                db.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", rows.items())
        except BaseException:
            db.close()
            raise
        return cls(p, db)

    @classmethod
    def open(cls, path: str | Path) -> Store:
        """Open an existing store, migrating an older schema.

        Raises
        ------
        StoreError
            If the file does not exist, is not a store, or was written by a newer actowl.
        """
        p = Path(path)
        if not p.is_file():
            raise StoreError(f"{p}: no such store")
        db = _connect(p)
        try:
            migrate(db)
            store = cls(p, db)
        except sqlite3.DatabaseError as exc:
            db.close()
            raise _db_error(p, exc) from None
        except BaseException:
            db.close()
            raise
        return store

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def schema_version(self) -> int:
        return int(self._db.execute("PRAGMA user_version").fetchone()[0])

    # -- the log -----------------------------------------------------------------------
    def events(self, after: int = 0) -> list[Event]:
        """Every event with seq > ``after``, in log order."""
        try:
            rows = self._db.execute(
                "SELECT seq, kind, object_id, data, time FROM events WHERE seq > ? ORDER BY seq",
                (after,),
            ).fetchall()
        except sqlite3.DatabaseError as exc:
            raise _db_error(self.path, exc) from None
        return [Event(int(s), k, o, json.loads(d), t) for s, k, o, d, t in rows]

    def last_seq(self) -> int:
        row = self._db.execute("SELECT MAX(seq) FROM events").fetchone()
        return int(row[0] or 0)

    def append(self, kind: str, object_id: str | None, data: Mapping[str, Any]) -> Event:
        """Append one event in its own transaction (committed when this returns)."""
        if kind not in EVENT_KINDS:
            raise ValueError(f"unknown event kind {kind!r}")
        when = _now()
        payload = json.dumps(dict(data), ensure_ascii=False)
        with _transaction(self._db, self.path):
            cur = self._db.execute(
                "INSERT INTO events (kind, object_id, data, time) VALUES (?, ?, ?, ?)",
                (kind, object_id, payload, when),
            )
            seq = int(cur.lastrowid or 0)
        return Event(seq, kind, object_id, json.loads(payload), when)

    def record_answer(
        self,
        object_id: str,
        *,
        text: str,
        responder: str | None,
        owner: str,
        confidence: float,
        effect: str,
        question: str = "",
        reason: str = "",
    ) -> Event:
        """Log an answer. ``effect`` says what it does to the learner (:data:`EFFECTS`)."""
        scene = self.scene()
        scene.index_of(object_id)
        if effect not in EFFECTS:
            raise ValueError(f"unknown effect {effect!r}")
        if effect == "tell" and owner != SHARED and owner not in scene.owners:
            raise SceneError([f"answer: {owner!r} is not an owner of this scene (nor 'shared')"])
        return self.append(
            ANSWER,
            object_id,
            {
                "text": text,
                "responder": responder,
                "owner": owner,
                "confidence": round(float(confidence), 6),
                "effect": effect,
                "question": question,
                "reason": reason,
            },
        )

    def record_skip(self, object_id: str, question: str = "") -> Event:
        self.scene().index_of(object_id)
        return self.append(SKIP, object_id, {"question": question})

    def record_undo(self) -> Event | None:
        """Undo the last answer or skip still in effect; None when there is none."""
        target = undoable(self.events())
        if target is None:
            return None
        return self.append(UNDO, target.object_id, {"undoes": target.seq})

    # -- scene edits -------------------------------------------------------------------
    def add_object(self, obj: Mapping[str, Any]) -> Event:
        """Log a new object (scene-file form); the scene is re-validated with it."""
        data = dict(obj)
        scene = self.scene()
        if data.get("id") in scene.object_ids:
            raise SceneError([f"objects[{data.get('id')}].id: duplicate id {data.get('id')!r}"])
        scene_from_data({**scene.to_dict(), "objects": [*scene.to_dict()["objects"], data]})
        return self.append(OBJECT_ADDED, str(data["id"]), {"object": data})

    def move_object(self, object_id: str, x: float, y: float, area: str | None = None) -> Event:
        """Log a move; ``area`` replaces the object's area (None keeps no fixed area)."""
        scene = self.scene()
        scene.index_of(object_id)
        apply_edits(scene, [Event(0, OBJECT_MOVED, object_id, {"x": x, "y": y, "area": area}, "")])
        return self.append(OBJECT_MOVED, object_id, {"x": float(x), "y": float(y), "area": area})

    def remove_object(self, object_id: str) -> Event:
        scene = self.scene()
        scene.index_of(object_id)
        if len(scene.objects) == 1:
            raise SceneError(["objects: must list at least one object"])
        return self.append(OBJECT_REMOVED, object_id, {})

    def scene(self, events: Iterable[Event] | None = None) -> Scene:
        """The current scene: the stored scene with every logged edit applied."""
        evs = self.events() if events is None else events
        return apply_edits(self.base_scene, evs)

    # -- the learner -------------------------------------------------------------------
    def learner(self, events: list[Event] | None = None) -> Any:
        """Rebuild the learner from scene + log + seed (deterministic)."""
        evs = self.events() if events is None else events
        return rebuild_learner(self.base_scene, self.config, self.seed, evs)

    def cached_ownership(self, seq: int) -> dict[str, Any] | None:
        row = self._db.execute("SELECT data FROM posterior_cache WHERE seq = ?", (seq,)).fetchone()
        return None if row is None else json.loads(row[0])

    def cache_ownership(self, seq: int, data: Mapping[str, Any]) -> None:
        """Cache posterior marginals for log position ``seq`` (best effort, never blocks)."""
        try:
            with _transaction(self._db, self.path):
                self._db.execute("DELETE FROM posterior_cache WHERE seq <> ?", (seq,))
                self._db.execute(
                    "INSERT OR REPLACE INTO posterior_cache (seq, data) VALUES (?, ?)",
                    (seq, json.dumps(dict(data))),
                )
        except StoreBusy:
            pass

    # -- export / import ---------------------------------------------------------------
    def export(self) -> dict[str, Any]:
        """The whole store as plain data (scene, configuration, seed and the full log)."""
        return {
            "format": EXPORT_FORMAT,
            "schema_version": SCHEMA_VERSION,
            "created": self.created,
            "scene": self.base_scene.to_dict(),
            "config": self.config.to_json(),
            "seed": self.seed,
            "events": [e.to_json() for e in self.events()],
        }

    @classmethod
    def import_data(cls, path: str | Path, data: Any, *, force: bool = False) -> Store:
        """Make a store at ``path`` from :meth:`export` data.

        Raises
        ------
        StoreError
            For data that is not an export, or an existing ``path`` without ``force``.
        """
        if not isinstance(data, Mapping) or data.get("format") != EXPORT_FORMAT:
            raise StoreError(f"not an actowl store export (expected format {EXPORT_FORMAT!r})")
        for key in ("scene", "config", "seed", "events"):
            if key not in data:
                raise StoreError(f"store export: missing {key!r}")
        if not isinstance(data["events"], list):
            raise StoreError("store export: 'events' must be a list")
        try:
            scene = scene_from_data(data["scene"])
        except SceneError as exc:
            raise StoreError(f"store export: scene: {exc.problems[0]}") from None
        events: list[tuple[int, str, str | None, str, str]] = []
        last = 0
        for j, item in enumerate(data["events"]):
            if not isinstance(item, Mapping) or item.get("kind") not in EVENT_KINDS:
                raise StoreError(f"store export: events[{j}]: not an event")
            seq = int(item.get("seq", last + 1))
            if seq <= last:
                raise StoreError(f"store export: events[{j}]: seq must increase")
            last = seq
            rest = {k: v for k, v in item.items() if k not in ("seq", "kind", "object", "time")}
            events.append(
                (
                    seq,
                    str(item["kind"]),
                    item.get("object"),
                    json.dumps(rest, ensure_ascii=False),
                    str(item.get("time", "")),
                )
            )
        config = StoreConfig.from_json(data["config"])
        store = cls.create(path, scene, config, int(data["seed"]), force=force)
        with _transaction(store._db, store.path):
            store._db.executemany(
                "INSERT INTO events (seq, kind, object_id, data, time) VALUES (?, ?, ?, ?, ?)",
                events,
            )
            if data.get("created"):
                store._db.execute(
                    "UPDATE meta SET value = ? WHERE key = 'created'", (str(data["created"]),)
                )
        return cls(store.path, store._db)


class _transaction:
    """``BEGIN IMMEDIATE`` … ``COMMIT``; a lock held too long becomes :class:`StoreBusy`."""

    def __init__(self, db: sqlite3.Connection, path: Path):
        self.db, self.path = db, path

    def __enter__(self) -> None:
        deadline = time.monotonic() + BUSY_TIMEOUT_MS / 1000.0
        while True:
            try:
                self.db.execute("BEGIN IMMEDIATE")
                return
            except sqlite3.OperationalError as exc:
                if time.monotonic() > deadline or "locked" not in str(exc):
                    raise _db_error(self.path, exc) from None
                time.sleep(0.05)

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if exc_type is None:
            try:
                self.db.execute("COMMIT")
            except sqlite3.Error as err:
                self.db.execute("ROLLBACK")
                raise _db_error(self.path, err) from None
        else:
            self.db.execute("ROLLBACK")


# ------------------------------------------------------------------------------------------
# Pure functions of scene + log
# ------------------------------------------------------------------------------------------
def undone_seqs(events: Iterable[Event]) -> set[int]:
    return {int(e.data["undoes"]) for e in events if e.kind == UNDO}


def undoable(events: list[Event]) -> Event | None:
    """The last answer or skip that changed the learner and is not undone yet."""
    undone = undone_seqs(events)
    for e in reversed(events):
        if e.seq in undone:
            continue
        if e.kind == SKIP or (e.kind == ANSWER and e.data.get("effect") in ("tell", "skip")):
            return e
    return None


def effective_answers(events: Iterable[Event], scene: Scene) -> list[tuple[str, str | None]]:
    """(object id, answer word or None for a skip), in log order, undos and removed objects out.

    An object answered twice keeps its latest answer (as :meth:`Learner.tell` does).
    """
    evs = list(events)
    undone = undone_seqs(evs)
    ids = set(scene.object_ids)
    out: list[tuple[str, str | None]] = []
    for e in evs:
        if e.seq in undone or e.object_id not in ids:
            continue
        if e.kind == SKIP or (e.kind == ANSWER and e.data.get("effect") == "skip"):
            out.append((e.object_id, None))
        elif e.kind == ANSWER and e.data.get("effect") == "tell":
            out.append((e.object_id, str(e.data["owner"])))
    return out


def apply_edits(scene: Scene, events: Iterable[Event]) -> Scene:
    """The scene after the logged object edits (added, moved, removed), validated."""
    data = scene.to_dict()
    objects: list[dict[str, Any]] = [dict(o) for o in data["objects"]]
    changed = False
    for e in events:
        if e.kind == OBJECT_ADDED:
            objects.append(dict(e.data["object"]))
        elif e.kind == OBJECT_MOVED:
            for o in objects:
                if o["id"] == e.object_id:
                    o["x"], o["y"] = float(e.data["x"]), float(e.data["y"])
                    if e.data.get("area") is None:
                        o.pop("area", None)
                    else:
                        o["area"] = e.data["area"]
        elif e.kind == OBJECT_REMOVED:
            objects = [o for o in objects if o["id"] != e.object_id]
        else:
            continue
        changed = True
    if not changed:
        return scene
    return scene_from_data({**data, "objects": objects})


def rebuild_learner(scene: Scene, config: StoreConfig, seed: int, events: list[Event]) -> Any:
    """A :class:`~actowl.learner.Learner` in the state the log describes.

    Same seed and configuration, the pre-classification with the stored priors, then
    ``tell``/``skip`` for every answer still in effect, in log order.
    """
    from actowl.learner import Learner, LearnerConfig

    current = apply_edits(scene, events)
    learner = Learner(
        current, LearnerConfig(particles=config.particles, selector=config.selector), seed
    )
    if config.preclassify:
        learner.preclassify(dict(config.priors))
    for object_id, word in effective_answers(events, current):
        if word is None:
            learner.skip(object_id)
        else:
            learner.tell(object_id, word)
    return learner


def ownership_json(learner: Any) -> dict[str, Any]:
    """Posterior ownership as docs/interface.md §3's ``objects`` list (rounded to 6 places)."""
    return {
        "objects": [
            {
                "id": oid,
                "owner": b.owner,
                "confidence": round(b.confidence, 6),
                "probabilities": {w: round(p, 6) for w, p in b.probabilities.items()},
            }
            for oid, b in learner.ownership().items()
        ]
    }

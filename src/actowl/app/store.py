"""The persistent knowledge store: one SQLite file per household or laboratory.

A store holds

* the scene as first written, and its later edits (objects added, moved, removed) as events;
* the append-only log of every answer given (text, responder, what it was understood as, the
  confidence, the question it answered, the time), every skip and every undo;
* the configuration (particles, selector, the class priors of the pre-classification, the
  staleness rule) and the seed.

Every event has two times: ``time``, when it was committed, and ``seen_at``, when it happened
(a robot's observation, a person's statement; given by the caller, default the commit time).

Ownership changes over time (docs/robot.md, "Ownership that changes"): an answer stays in
effect until the object moves to another area or further than ``move_distance`` from where it
was when answered, until an ``owner_changed`` event ("this is now Jiro's") supersedes it,
until the object is removed, or (optionally) until it is older than ``max_age_days``. An
answer out of effect is kept in the log but not replayed, so the object becomes a candidate
again. :func:`answer_states` computes this as a pure function of scene + log + configuration
(+ the clock when an age limit is set).

The learner's state is never stored as the truth: it is a pure function of scene + log + seed
+ configuration (:func:`rebuild_learner`: a :class:`~actowl.engine.learner.Learner` with the
same seed, then ``tell``/``skip`` in log order). An open store keeps the *live* learner
(:class:`LiveState`) and applies each new event as one update: an answer about an object whose
earlier answers it leaves alone is one ``tell`` on a copy, which is what the replay would do
next; an event that rewrites the past (an undo, an edit of the scene, an owner change that
supersedes earlier answers, answers that aged) is one rebuild from the log. Where the settings
make the replay path-independent (:func:`replay_is_path_free`) that rebuild sets the answers
and updates the model once, not once per answer. The live learner is kept with its log
position as a snapshot in the same transaction as every :data:`SNAPSHOT_EVERY`-th event and
each event that needed a rebuild, under a key of the code, the
configuration, the seed and the scene (:func:`snapshot_key`); a snapshot with another key, a
damaged one, one that does not validate, or one that does not match the log is ignored and
the learner rebuilt (and a store that writes replaces it). A snapshot is data, never code
(:mod:`actowl.engine.snapshot`: numeric arrays and JSON of one schema; a store file is
copied, mailed and attached to bug reports): the pickles earlier versions wrote are never
read.

Every event passes one validation before it is committed (:class:`LogCheck`): the object
exists, coordinates are numbers on the map (:func:`~actowl.scenes.scene.check_position`),
owners and responders are the scene's. A log written by an older version that holds an
event these rules refuse still opens: the event is left out of the replay and named in
:attr:`LiveState.problems` (``actowl check`` lists them).

Files that are not actowl stores, damaged files and read-only files are refused with one line
(:class:`StoreError`) before anything is written: a foreign SQLite file is only ever opened
read-only.

Durability: WAL journal, ``synchronous=FULL``, one ``BEGIN IMMEDIATE`` transaction per event.
A process killed at any moment loses no committed event and leaves a file that opens. A
second writer waits up to ``busy_timeout`` milliseconds and then gets :class:`StoreBusy`
("in use"), never a corrupt file. A write the disk cannot take (it is full, a file-size
limit, an I/O error) is rolled back whole and raises :class:`StoreFull`; every event
committed before it stays. A new store (:meth:`Store.create`, :meth:`Store.import_data`,
``force`` included) is built whole in a file beside its target and renamed over it only when
complete and synced (:mod:`actowl.files`): a failure leaves no file, or the old store as it
was.

Schema versions live in ``PRAGMA user_version``; :data:`MIGRATIONS` maps each version to the
function that brings a file from it to the next, starting from an empty file (version 0).
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import platform
import sqlite3
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime, timedelta
from functools import cache
from pathlib import Path
from typing import Any

from actowl import files
from actowl.engine.learner import REBUILD_MAX_OBJECTS, Learner
from actowl.engine.settings import Settings
from actowl.engine.snapshot import SnapshotError, dump_learner, is_pickle, load_learner
from actowl.scenes.scene import (
    MAX_COORDINATE,
    SHARED,
    Scene,
    SceneError,
    check_number,
    check_position,
    scene_from_data,
)

#: The schema version this code writes (2: events have ``seen_at``; ``owner_changed``;
#: 3: the learner snapshot and the idempotency keys; 4: answers may carry a ``batch`` mark).
SCHEMA_VERSION = 4
#: The oldest schema a read-only command reads without upgrading the file (every one: a
#: version-1 file's events are read with their commit time as ``seen_at``, as the upgrade
#: would give them).
READABLE_SCHEMA = 1
#: The learner snapshot is written with every this many events (and after each rebuild from
#: the log), so opening a store applies at most this many answers after it, one update each.
SNAPSHOT_EVERY = 25
#: The longest text an event may carry (an answer, a question, an owner change).
MAX_TEXT = 2000
#: Export format name and version (``actowl export``).
EXPORT_FORMAT = "actowl-store"
#: The longest string an import takes anywhere in an export (a name, a class, a time, a
#: setting, a key; an event's texts keep :data:`MAX_TEXT`).
MAX_EXPORT_STRING = MAX_TEXT
#: The fields of an export (``actowl export``); an import refuses any other, naming it.
EXPORT_FIELDS = ("format", "schema_version", "created", "scene", "config", "seed", "events")
#: The fields every exported event has, and those of each kind (an import refuses others).
EVENT_FIELDS = ("seq", "kind", "object", "time", "seen_at")
KIND_FIELDS: dict[str, tuple[str, ...]] = {
    "answer": ("text", "responder", "owner", "confidence", "effect", "question", "reason",
               "batch"),
    "skip": ("question",),
    "undo": ("undoes",),
    "object_added": ("fields", "p_owned"),
    "object_moved": ("x", "y", "area"),
    "object_removed": (),
    "owner_changed": ("owner", "responder", "text"),
    "seen_using": ("user",),
    "relation_set": ("who", "relation", "owner"),
}  # fmt: skip
#: How long a writer waits for another process's transaction (milliseconds).
BUSY_TIMEOUT_MS = 5000

#: Event kinds of the log.
ANSWER, SKIP, UNDO = "answer", "skip", "undo"
OBJECT_ADDED, OBJECT_MOVED, OBJECT_REMOVED = "object_added", "object_moved", "object_removed"
OWNER_CHANGED = "owner_changed"
SEEN_USING = "seen_using"
#: A relation someone told the robot ("my dad is Taro"): used to read answers from then on.
RELATION_SET = "relation_set"
EVENT_KINDS = (
    ANSWER,
    SKIP,
    UNDO,
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    OWNER_CHANGED,
    SEEN_USING,
    RELATION_SET,
)
#: Default distance (metres) an object may move within its area before its answers are stale.
MOVE_DISTANCE = 1.5
#: What happened to an answer (:func:`answer_states`).
IN_EFFECT, UNDONE, SUPERSEDED, MOVED, AGED, REMOVED = (
    "in-effect", "undone", "superseded", "moved", "aged", "removed"
)  # fmt: skip
#: What an answer event does to the learner: ``tell`` (an owner or shared), ``skip`` ("I don't
#: know") or ``none`` (not understood; the question is asked again).
EFFECTS = ("tell", "skip", "none")


class StoreError(ValueError):
    """A store that cannot be used (missing, not a store, newer schema, bad import)."""


class StoreBusy(StoreError):
    """Another process holds the store's write lock longer than the busy timeout."""


class StoreUnavailable(StoreError):
    """The store cannot take writes or reads now: read-only, damaged, or a disk error."""


class StoreFull(StoreUnavailable):
    """A write the disk cannot take: it is full, a file-size limit is reached, or it failed
    to write (an I/O error). The write is rolled back whole; what was committed before stays.
    ``cause`` is the system's or SQLite's own words ("disk I/O error")."""

    def __init__(self, message: str, cause: str = ""):
        super().__init__(message)
        self.cause = cause


#: What :class:`StoreFull` says happened.
NO_ROOM = "the disk is full, a file-size limit is reached or the disk failed"


@dataclass(frozen=True)
class StoreConfig:
    """How the learner of a store is built, and how answers go stale.

    Attributes
    ----------
    settings : Settings
        The learner's settings, kept whole (:class:`~actowl.engine.settings.Settings`).
    preclassify : bool
        Apply the shared/owned pre-classification (the ``actowl`` method).
    priors : mapping of class -> P(owned)
        The language backend's answer to Prompt 1 at creation time, stored so that rebuilding
        never depends on a backend that may have changed since.
    backend : str
        Name of the language backend used for questions and answers.
    forget_moved : bool
        A move to another area, or further than ``move_distance``, since an object's last
        answer makes its answers stale (False: answers are trusted wherever the object goes).
    move_distance : float
        Metres, see ``forget_moved``.
    max_age_days : float or None
        Answers seen longer ago than this are stale (None: answers do not age).
    """

    settings: Settings = field(default_factory=Settings)
    preclassify: bool = True
    priors: Mapping[str, float] = field(default_factory=dict)
    backend: str = "rules"
    forget_moved: bool = True
    move_distance: float = MOVE_DISTANCE
    max_age_days: float | None = None

    def __post_init__(self) -> None:
        if not self.move_distance >= 0.0:
            raise StoreError("move distance must be >= 0 metres")
        if self.max_age_days is not None and not self.max_age_days > 0.0:
            raise StoreError("max age must be > 0 days")

    def to_json(self) -> dict[str, Any]:
        """The stored form: the policy, and the learner's settings whole under ``settings``."""
        return {
            "settings": self.settings.to_json(),
            "preclassify": self.preclassify,
            "priors": dict(self.priors),
            "backend": self.backend,
            "forget_moved": self.forget_moved,
            "move_distance": self.move_distance,
            "max_age_days": self.max_age_days,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> StoreConfig:
        """The inverse of :meth:`to_json`; a store written before the settings were kept whole
        gives its flat keys (the rest take their defaults)."""
        try:
            if "settings" in data:
                settings = Settings.from_json(data["settings"])
            else:
                settings = Settings.from_json({k: data[k] for k in LEGACY_SETTINGS if k in data})
            return cls(
                settings=settings,
                preclassify=bool(data.get("preclassify", True)),
                priors={str(k): float(v) for k, v in dict(data.get("priors", {})).items()},
                backend=str(data.get("backend", "rules")),
                forget_moved=bool(data.get("forget_moved", True)),
                move_distance=float(data.get("move_distance", MOVE_DISTANCE)),
                max_age_days=(
                    None if data.get("max_age_days") is None else float(data["max_age_days"])
                ),
            )
        except (TypeError, ValueError, AttributeError) as exc:
            raise StoreError(f"store configuration is malformed ({exc})") from None


#: Learner settings that stores written before the settings were kept whole had as flat keys.
LEGACY_SETTINGS = (
    "particles", "selector", "reliability", "sharedness", "weights", "elimination", "calibration"
)  # fmt: skip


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
        form) and optionally p_owned (its class's P(owned) when the stored priors lack it).
        ``object_moved``: x, y and optionally area. ``owner_changed``: owner, responder, text
        (a new answer that supersedes every earlier one about the object).
    time : str
        ISO 8601 UTC time of the commit.
    seen_at : str
        ISO 8601 UTC time the event happened (default: ``time``); the age rule uses it.
    """

    seq: int
    kind: str
    object_id: str | None
    data: dict[str, Any]
    time: str
    seen_at: str = ""

    @property
    def seen(self) -> str:
        return self.seen_at or self.time

    def to_json(self) -> dict[str, Any]:
        """Flat JSON; an added object's scene-file form is under ``fields`` (``object`` is
        its id, as in every event)."""
        data = dict(self.data)
        if self.kind == OBJECT_ADDED and "object" in data:
            data["fields"] = data.pop("object")
        return {
            "seq": self.seq,
            "kind": self.kind,
            "object": self.object_id,
            "time": self.time,
            "seen_at": self.seen,
            **data,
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


def _migrate_1_to_2(db: sqlite3.Connection) -> None:
    """Version 2: every event has the time it happened (``seen_at``; old events: their commit
    time)."""
    db.execute("ALTER TABLE events ADD COLUMN seen_at TEXT NOT NULL DEFAULT ''")
    db.execute("UPDATE events SET seen_at = time")


def _migrate_2_to_3(db: sqlite3.Connection) -> None:
    """Version 3: the learner snapshot (one row) and the idempotency keys of answers."""
    db.execute(
        "CREATE TABLE snapshot (id INTEGER PRIMARY KEY CHECK (id = 1), seq INTEGER NOT NULL,"
        " key TEXT NOT NULL, states TEXT NOT NULL, digest TEXT NOT NULL, data BLOB NOT NULL)"
    )
    db.execute(
        "CREATE TABLE idempotency (key TEXT PRIMARY KEY, seq INTEGER NOT NULL,"
        " request TEXT NOT NULL, reply TEXT NOT NULL)"
    )


def _migrate_3_to_4(db: sqlite3.Connection) -> None:
    """Version 4: answers committed together carry ``batch`` (the seq of the batch's first
    answer) and are replayed with one model update. No table changes; the version is raised
    so that an older actowl, which would replay a batch one answer at a time and reach other
    numbers, refuses the file instead."""


#: version -> function bringing a file from that version to version + 1 (inside a transaction).
MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {
    0: _migrate_0_to_1,
    1: _migrate_1_to_2,
    2: _migrate_2_to_3,
    3: _migrate_3_to_4,
}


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
            _rollback(db)
            raise
        version += 1
    return start


def _rollback(db: sqlite3.Connection) -> None:
    """Roll back the transaction under way, if any: after a failed COMMIT (the disk full, an
    I/O error) SQLite has often rolled it back itself, and a second ROLLBACK would fail with
    "no transaction is active", hiding the cause."""
    if db.in_transaction:
        try:
            db.execute("ROLLBACK")
        except sqlite3.Error:
            pass  # SQLite rolls back what is left when the connection closes


def _now() -> str:
    return format_time(datetime.now(UTC))


def format_time(when: datetime) -> str:
    """ISO 8601 UTC with milliseconds and ``Z`` (a naive time is taken as UTC)."""
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return when.astimezone(UTC).isoformat(timespec="milliseconds").replace("+00:00", "Z")


def parse_time(value: str | datetime) -> datetime:
    """An ISO 8601 time (``2025-03-01``, ``2025-03-01T09:30:00Z``, ...) as an aware UTC time.

    Raises
    ------
    StoreError
        For text that is not such a time.
    """
    if isinstance(value, datetime):
        when = value
    else:
        try:
            when = datetime.fromisoformat(str(value).strip())
        except ValueError:
            raise StoreError(
                f"seen_at: {value!r} is not an ISO 8601 time (e.g. 2025-03-01T09:30:00Z)"
            ) from None
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return when.astimezone(UTC)


SQLITE_HEADER = b"SQLite format 3\x00"
#: The tables every actowl store has (whatever its version).
STORE_TABLES = ("meta", "events")


def _connect(path: Path, *, readonly: bool = False) -> sqlite3.Connection:
    """A connection; read-only ones never write to the file (nor switch its journal)."""
    try:
        if readonly:
            db = sqlite3.connect(
                path.resolve().as_uri() + "?mode=ro",
                uri=True,
                timeout=BUSY_TIMEOUT_MS / 1000.0,
                isolation_level=None,
                check_same_thread=False,
            )
            db.execute(f"PRAGMA busy_timeout = {BUSY_TIMEOUT_MS}")
            return db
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
    except sqlite3.Error as exc:
        raise _db_error(path, exc) from None
    return db


#: SQLite's primary result codes of a write the disk cannot take (SQLITE_IOERR, SQLITE_FULL),
#: and the I/O errors among them that are reads (SQLITE_IOERR_READ, SQLITE_IOERR_SHORT_READ).
_NO_ROOM_CODES, _READ_ERRORS = (10, 13), (266, 522)


def _no_room(exc: sqlite3.Error) -> bool:
    code = getattr(exc, "sqlite_errorcode", None)
    if isinstance(code, int):
        return (code & 0xFF) in _NO_ROOM_CODES and code not in _READ_ERRORS
    return "disk is full" in str(exc) or "disk I/O error" in str(exc)


def _db_error(path: Path, exc: sqlite3.Error) -> StoreError:
    text = str(exc)
    if _no_room(exc):
        return StoreFull(
            f"{path}: cannot write: {NO_ROOM} ({text}); that write was not kept, everything "
            "before it is",
            text,
        )
    if "locked" in text or "busy" in text:
        return StoreBusy(
            f"{path} is in use by another process (waited {BUSY_TIMEOUT_MS / 1000:.0f} s); "
            "try again when it has finished"
        )
    if "not a database" in text:
        return StoreError(f"{path}: not an actowl store ({text})")
    if "malformed" in text or "corrupt" in text:
        return StoreUnavailable(
            f"{path}: the store is damaged ({text}); run actowl check --db {path}"
        )
    if "readonly" in text or "read-only" in text:
        return StoreUnavailable(f"{path}: the store is read-only ({text}); nothing was changed")
    return StoreUnavailable(f"{path}: {text}")


def inspect_file(path: Path) -> tuple[int, set[str], dict[str, str]]:
    """(schema version, tables, meta) of a file, read without writing to it.

    Raises
    ------
    StoreError
        For a file that is not SQLite, is damaged, or holds no actowl store.
    """
    try:
        with path.open("rb") as fh:
            head = fh.read(100)
    except OSError as exc:
        raise StoreUnavailable(f"{path}: cannot read ({exc.strerror})") from None
    if len(head) < 100 or not head.startswith(SQLITE_HEADER):
        raise StoreError(f"{path}: not an actowl store (not an SQLite file); nothing was changed")
    db = _connect(path, readonly=True)
    try:
        version = int(db.execute("PRAGMA user_version").fetchone()[0])
        tables = {
            str(r[0]) for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")
        }
        meta: dict[str, str] = {}
        if "meta" in tables:
            meta = {str(k): str(v) for k, v in db.execute("SELECT key, value FROM meta")}
    except sqlite3.Error as exc:
        raise _db_error(path, exc) from None
    finally:
        db.close()
    missing = [t for t in STORE_TABLES if t not in tables]
    missing += [k for k in ("scene", "config", "seed") if tables and k not in meta]
    if missing:
        raise StoreError(
            f"{path}: not an actowl store (no {missing[0]} {'table' if missing[0] in STORE_TABLES else 'recorded'}); "
            "nothing was changed"
        )
    if version > SCHEMA_VERSION:
        raise StoreError(
            f"store schema version {version} is newer than this actowl understands "
            f"({SCHEMA_VERSION}); upgrade actowl"
        )
    return version, tables, meta


def _writable(path: Path) -> bool:
    files = [path, *(Path(str(path) + s) for s in ("-wal", "-shm"))]
    return os.access(path.parent, os.W_OK) and all(
        os.access(f, os.W_OK) for f in files if f.exists()
    )


# ------------------------------------------------------------------------------------------
# The store
# ------------------------------------------------------------------------------------------
#: The event kinds :meth:`Store.append_many` commits together as one batch.
BATCHED = (ANSWER,)


@dataclass(frozen=True)
class Append:
    """One event to append (:meth:`Store.append_many`): its kind, object, data, when it
    happened (None: now) and the idempotency (key, request, reply) or None."""

    kind: str
    object_id: str | None
    data: Mapping[str, Any]
    seen_at: str | datetime | None = None
    idempotency: tuple[str, str, Callable[[Event], Mapping[str, Any]]] | None = None


def answer_event(
    object_id: str,
    *,
    text: str,
    responder: str | None,
    owner: str,
    confidence: float,
    effect: str,
    question: str = "",
    reason: str = "",
    seen_at: str | datetime | None = None,
    idempotency: tuple[str, str, Callable[[Event], Mapping[str, Any]]] | None = None,
) -> Append:
    """An answer to append (:meth:`Store.record_answer`, :meth:`Store.append_many`).
    ``effect`` says what it does to the learner (:data:`EFFECTS`)."""
    if effect not in EFFECTS:
        raise ValueError(f"unknown effect {effect!r}")
    data = {
        "text": text,
        "responder": responder,
        "owner": owner,
        "confidence": round(float(confidence), 6),
        "effect": effect,
        "question": question,
        "reason": reason,
    }
    return Append(ANSWER, object_id, data, seen_at, idempotency)


class Store:
    """An open store. Use :meth:`create` or :meth:`open`, and :meth:`close` (or ``with``).

    ``readonly`` stores (:meth:`open` with ``readonly=True``) read the file without ever
    writing to it; their write methods raise :class:`StoreUnavailable`.
    """

    def __init__(self, path: Path, db: sqlite3.Connection, *, readonly: bool = False):
        self.path = path
        self._db = db
        self.readonly = readonly
        meta = dict(self._read("SELECT key, value FROM meta"))
        for key in ("scene", "config", "seed"):
            if key not in meta:
                raise StoreError(f"{path}: not an actowl store (no {key} recorded)")
        try:
            self.base_scene: Scene = scene_from_data(json.loads(meta["scene"]))
            self.seed = int(meta["seed"])
            config = json.loads(meta["config"])
        except SceneError as exc:
            raise StoreError(f"{path}: the stored scene is invalid: {exc.problems[0]}") from None
        except (ValueError, TypeError) as exc:
            raise StoreError(f"{path}: the stored settings are damaged ({exc})") from None
        if not isinstance(config, Mapping):
            raise StoreError(f"{path}: the stored settings are damaged (not a mapping)")
        self.config = StoreConfig.from_json(config)
        check_store_config(self.config)
        self.created = meta.get("created", "")
        columns = {str(r[1]) for r in self._read("PRAGMA table_info(events)")}
        # a version-1 file read without upgrading it: its events happened when committed
        self._seen_column = "seen_at" if "seen_at" in columns else "time"
        self._live: LiveState | None = None
        self._reader: sqlite3.Connection | None = None  # committed_replay's own connection
        self._reader_lock = threading.Lock()
        snap = self._read("SELECT seq FROM snapshot") if "snapshot" in self._tables() else []
        self._snapshot_seq = int(snap[0][0]) if snap else 0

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
        """Make a new store for ``scene``, whole or not at all (:func:`build_store`).

        Raises
        ------
        StoreError
            If ``path`` exists (unless ``force``, which replaces a store, never another
            file). :class:`StoreFull` when the disk cannot take it: then no file is left at
            ``path``, or the old store as it was.
        """
        p = Path(path)
        cfg = config or StoreConfig()
        check_store_config(cfg)
        rows = _meta_rows(scene, cfg, int(seed), _now())
        build_store(p, lambda db: _fill(db, rows, []), force=force)
        return cls.open(p)

    @classmethod
    def open(cls, path: str | Path, *, readonly: bool = False) -> Store:
        """Open an existing store, migrating an older schema (never in ``readonly`` mode).

        The file is looked at read-only first: one that is not an actowl store, is damaged,
        or was written by a newer actowl is refused before anything is written to it. A
        read-only file is refused unless ``readonly``.

        Raises
        ------
        StoreError
            If the file does not exist, is not a store, or was written by a newer actowl.
        StoreUnavailable
            If it is damaged, or read-only and ``readonly`` is False.
        """
        p = Path(path)
        if not p.is_file():
            raise StoreError(f"{p}: no such store")
        version, _, _ = inspect_file(p)
        if readonly:
            if version < READABLE_SCHEMA:
                raise StoreError(
                    f"{p}: store schema version {version} must be upgraded before it can be "
                    "read; open it once with a command that writes (e.g. actowl ask)"
                )
        elif not _writable(p):
            raise StoreUnavailable(
                f"{p}: the store is read-only (no write permission); nothing was changed"
            )
        db = _connect(p, readonly=readonly)
        try:
            integrity = " ".join(str(db.execute("PRAGMA quick_check(1)").fetchone()[0]).split())
            if integrity.lower() != "ok":
                raise StoreUnavailable(
                    f"{p}: the store is damaged (integrity check: {integrity}); nothing was "
                    f"changed; actowl check --db {p} says more"
                )
            if not readonly:
                migrate(db)
            store = cls(p, db, readonly=readonly)
        except sqlite3.Error as exc:
            db.close()
            raise _db_error(p, exc) from None
        except BaseException:
            db.close()
            raise
        return store

    def close(self) -> None:
        """Close the file, first saving the live learner when it is ahead of the snapshot."""
        live = self._live
        if live is not None and not self.readonly and live.seq > self._snapshot_seq:
            try:
                with _transaction(self._db, self.path):
                    self._write_snapshot(live)
                self._snapshot_seq = live.seq
            except (StoreError, sqlite3.Error):
                pass  # best effort: the next open rebuilds or catches up from an older one
        if self._reader is not None and self._reader is not self._db:
            self._reader.close()
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def schema_version(self) -> int:
        return int(self._read("PRAGMA user_version")[0][0])

    def _read(self, sql: str, args: tuple[Any, ...] = ()) -> list[Any]:
        try:
            return self._db.execute(sql, args).fetchall()
        except sqlite3.Error as exc:
            raise _db_error(self.path, exc) from None

    def _tables(self) -> set[str]:
        return {str(r[0]) for r in self._read("SELECT name FROM sqlite_master WHERE type='table'")}

    # -- the log -----------------------------------------------------------------------
    def events(self, after: int = 0) -> list[Event]:
        """Every event with seq > ``after``, in log order."""
        rows = self._read(
            f"SELECT seq, kind, object_id, data, time, {self._seen_column} FROM events"
            " WHERE seq > ? ORDER BY seq",
            (after,),
        )
        out = []
        for s, k, o, d, t, a in rows:
            try:
                data = json.loads(d)
            except (TypeError, ValueError):
                data = None
            if not isinstance(data, dict):  # left for LogCheck to name
                data = {"__damaged__": str(d)[:60]}
            out.append(Event(int(s), str(k), o, data, str(t), str(a or t)))
        return out

    def last_seq(self) -> int:
        row = self._read("SELECT MAX(seq) FROM events")
        return int(row[0][0] or 0)

    def append(
        self,
        kind: str,
        object_id: str | None,
        data: Mapping[str, Any],
        seen_at: str | datetime | None = None,
        *,
        idempotency: tuple[str, str, Callable[[Event], Mapping[str, Any]]] | None = None,
    ) -> Event:
        """Check, apply and commit one event (all three or none); return it.

        The event is checked (:class:`LogCheck`) and applied to a copy of the live learner
        first; it is committed in its own transaction with the new snapshot, and only then
        does the live state move on. ``seen_at`` is when it happened (default: now).

        ``idempotency`` is (key, request, reply): a key already stored for the same request
        returns the event it made without appending anything (see :meth:`replay_of`); for
        another request it is refused. ``reply(event)`` is stored with the key.

        Raises
        ------
        SceneError
            For an event the rules refuse (nothing is committed).
        StoreUnavailable
            For a read-only or damaged store.
        """
        (result,) = self.append_many([Append(kind, object_id, data, seen_at, idempotency)])
        if isinstance(result, Exception):
            raise result
        return result

    def append_many(self, items: Sequence[Append]) -> list[Event | Exception]:
        """Check, apply and commit several answers as one batch; one result per item.

        Each item is checked as :meth:`append` checks one (an item refused, or whose
        idempotency key is used for another request, gets its exception and is left out;
        one whose key is stored already gets the stored event, as does a second item with
        the key of an earlier one). The rest are applied to a copy of the live learner as
        **one model update** and committed in one transaction, each event marked with the
        batch (``batch``: the seq of its first event) so that every replay of the log
        updates the model once for them too. A batch of one is an :meth:`append` (no mark).
        Only answers are batched (:data:`BATCHED`).

        A commit the disk cannot take with the learner snapshot it carries is tried once more
        without it (the snapshot only saves work when the store is next opened).

        Raises
        ------
        StoreError
            When the batch cannot be applied or committed (nothing is): the caller may
            retry the items one at a time. :class:`StoreFull` when the disk cannot take it.
        """
        if self.readonly:
            raise StoreUnavailable(f"{self.path}: opened read-only; nothing was changed")
        if len(items) > 1 and any(it.kind not in BATCHED for it in items):
            raise ValueError(f"only {', '.join(BATCHED)} events are batched")
        for it in items:
            if it.kind not in EVENT_KINDS:
                raise ValueError(f"unknown event kind {it.kind!r}")
        when = _now()
        now = self._clock()
        tried: list[bool] = []
        try:
            return self._append_many(items, when, now, True, tried)
        except StoreFull:
            if not any(tried):  # it carried no snapshot: the events alone do not fit
                raise
            return self._append_many(items, when, now, False, tried)

    def _append_many(
        self,
        items: Sequence[Append],
        when: str,
        now: datetime | None,
        snapshots: bool,
        tried: list[bool],
    ) -> list[Event | Exception]:
        """:meth:`append_many`'s one transaction; ``snapshots`` False leaves the snapshot
        out; whether it was in is appended to ``tried``."""
        results: list[Event | Exception | int | None] = [None] * len(items)
        with _transaction(self._db, self.path):
            live = self.live(now)
            check = live.check.copy()
            taken: dict[str, tuple[int, str]] = {}
            accepted: list[tuple[int, Event]] = []
            for i, it in enumerate(items):
                if it.idempotency is not None:
                    key, request, _ = it.idempotency
                    if key in taken:
                        j, first = taken[key]
                        results[i] = (
                            -j - 1
                            if first == request  # the event item j makes, replayed
                            else IdempotencyConflict(
                                f"Idempotency-Key {key!r} was used for another request"
                            )
                        )
                        continue
                    try:
                        done = self._idempotent(key, request)
                    except IdempotencyConflict as exc:
                        results[i] = exc
                        continue
                    if done is not None:
                        results[i] = done
                        continue
                seen = when if it.seen_at is None else format_time(parse_time(it.seen_at))
                payload = json.loads(json.dumps(dict(it.data), ensure_ascii=False))
                event = Event(live.seq + len(accepted) + 1, it.kind, it.object_id, payload,
                              when, seen)  # fmt: skip
                why = check.problem(event)
                if why is not None:
                    results[i] = SceneError([why])
                    continue
                check.apply(event)
                accepted.append((i, event))
                if it.idempotency is not None:
                    taken[it.idempotency[0]] = (i, it.idempotency[1])
            if len(accepted) > 1:
                first_seq = accepted[0][1].seq
                accepted = [(i, replace(e, data={**e.data, "batch": first_seq}))
                            for i, e in accepted]  # fmt: skip
            events = [e for _, e in accepted]
            new = live.advance(events, self, now, strict=True) if events else live
            snapshot = False
            try:
                for i, event in accepted:
                    self._db.execute(
                        "INSERT INTO events (seq, kind, object_id, data, time, seen_at)"
                        " VALUES (?, ?, ?, ?, ?, ?)",
                        (event.seq, event.kind, event.object_id,
                         json.dumps(event.data, ensure_ascii=False), event.time, event.seen),
                    )  # fmt: skip
                    idem = items[i].idempotency
                    if idem is not None:
                        key, request, reply = idem
                        self._db.execute(
                            "INSERT INTO idempotency (key, seq, request, reply)"
                            " VALUES (?, ?, ?, ?)",
                            (key, event.seq, request, json.dumps(dict(reply(event)))),
                        )
                    results[i] = event
                snapshot = (
                    snapshots
                    and bool(events)
                    and (
                        new.rebuilds > live.rebuilds
                        or new.seq - self._snapshot_seq >= SNAPSHOT_EVERY
                    )
                )
                tried.append(snapshot)
                if snapshot:
                    self._write_snapshot(new)
            except sqlite3.Error as exc:
                raise _db_error(self.path, exc) from None
        self._live = new
        if snapshot:
            self._snapshot_seq = new.seq
        out: list[Event | Exception] = []
        for r in results:
            if isinstance(r, int):  # the same key twice in the batch: the first one's event
                made = results[-r - 1]
                assert isinstance(made, Event)
                r = replace(made, data={**made.data, "__replayed__": True})
            assert r is not None
            out.append(r)
        return out

    def _idempotent(self, key: str, request: str) -> Event | None:
        row = self._read("SELECT seq, request FROM idempotency WHERE key = ?", (key,))
        if not row:
            return None
        if row[0][1] != request:
            raise IdempotencyConflict(
                f"Idempotency-Key {key!r} was used for another request (event {row[0][0]})"
            )
        seq = int(row[0][0])
        (event,) = [e for e in self.events(seq - 1) if e.seq == seq]
        return replace(event, data={**event.data, "__replayed__": True})

    def committed_replay(self, key: str) -> tuple[str, Event] | None:
        """(request, event) of an idempotency key as committed, or None for a new key.

        Read on a connection of its own, so it never waits for a write under way and never
        sees one half done (a write's transaction is on the store's connection)."""
        if "idempotency" not in self._tables():
            return None
        with self._reader_lock:
            if self._reader is None:
                self._reader = self._db if self.readonly else _connect(self.path, readonly=True)
            try:
                row = self._reader.execute(
                    "SELECT i.request, e.seq, e.kind, e.object_id, e.data, e.time, e.seen_at"
                    " FROM idempotency i JOIN events e ON e.seq = i.seq WHERE i.key = ?",
                    (key,),
                ).fetchall()
            except sqlite3.Error as exc:
                raise _db_error(self.path, exc) from None
        if not row:
            return None
        request, seq, kind, oid, data, when, seen = row[0]
        try:
            payload = json.loads(data)
        except (TypeError, ValueError):
            payload = None
        if not isinstance(payload, dict):
            raise StoreError(f"{self.path}: event {seq} is damaged")
        return str(request), Event(int(seq), str(kind), oid, payload, str(when), str(seen or when))

    def replay_of(self, key: str) -> dict[str, Any] | None:
        """The stored reply of an idempotency key (None when the key is new)."""
        if "idempotency" not in self._tables():
            return None
        row = self._read("SELECT seq, request, reply FROM idempotency WHERE key = ?", (key,))
        if not row:
            return None
        return {"seq": int(row[0][0]), "request": row[0][1], "reply": json.loads(row[0][2])}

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
        seen_at: str | datetime | None = None,
        idempotency: tuple[str, str, Callable[[Event], Mapping[str, Any]]] | None = None,
    ) -> Event:
        """Log an answer. ``effect`` says what it does to the learner (:data:`EFFECTS`)."""
        item = answer_event(object_id, text=text, responder=responder, owner=owner,
                            confidence=confidence, effect=effect, question=question,
                            reason=reason, seen_at=seen_at, idempotency=idempotency)  # fmt: skip
        return self.append(item.kind, item.object_id, item.data, item.seen_at,
                           idempotency=item.idempotency)  # fmt: skip

    def record_skip(
        self, object_id: str, question: str = "", seen_at: str | datetime | None = None
    ) -> Event:
        return self.append(SKIP, object_id, {"question": question}, seen_at)

    def record_undo(self) -> Event | None:
        """Undo the last answer, skip or owner change not undone yet; None when there is none."""
        target = undoable(self.live().kept)
        if target is None:
            return None
        return self.append(UNDO, target.object_id, {"undoes": target.seq})

    # -- scene edits -------------------------------------------------------------------
    def add_object(
        self,
        obj: Mapping[str, Any],
        *,
        p_owned: float | None = None,
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log a new object (scene-file form); the scene is re-validated with it.

        It has no answers, so it is a candidate (unless its class is pre-classified shared).

        Parameters
        ----------
        p_owned : float, optional
            P(owned) of its class for the pre-classification, recorded with the event when
            the stored priors have no entry for the class (a class new to the scene).
        """
        data = dict(obj)
        oid = data.get("id")
        if not isinstance(oid, str):
            raise SceneError([f"objects[{oid!r}].id: must be text"])
        payload: dict[str, Any] = {"object": data}
        if p_owned is not None and str(data.get("class")) not in self.config.priors:
            payload["p_owned"] = round(float(p_owned), 6)
        return self.append(OBJECT_ADDED, oid, payload, seen_at)

    def move_object(
        self,
        object_id: str,
        x: float,
        y: float,
        area: str | None = None,
        *,
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log a move; ``area`` replaces the object's area (None keeps no fixed area).

        A move to another area, or further than ``config.move_distance`` from where the
        object was when last answered, makes its answers stale (:func:`answer_states`).
        The position must be on the map (:func:`~actowl.scenes.scene.check_position`).
        """
        return self.append(OBJECT_MOVED, object_id, {"x": x, "y": y, "area": area}, seen_at)

    def remove_object(self, object_id: str, *, seen_at: str | datetime | None = None) -> Event:
        """Log that an object is gone: it leaves the scene, the questions and resolve."""
        return self.append(OBJECT_REMOVED, object_id, {}, seen_at)

    def record_use(
        self, object_id: str, user: str, *, seen_at: str | datetime | None = None
    ) -> Event:
        """Log that ``user`` was seen using an object (observed use, a weak modality).

        Raises
        ------
        SceneError
            For an unknown object or a user who is not an owner.
        """
        return self.append(SEEN_USING, object_id, {"user": user}, seen_at)

    def record_relation(
        self, who: str, relation: str, owner: str, *, seen_at: str | datetime | None = None
    ) -> Event:
        """Log that ``owner`` is ``who``'s ``relation`` ("hanako's dad is taro").

        Raises
        ------
        SceneError
            When ``who`` or ``owner`` is not an owner, they are the same person, or the
            relation word is empty or longer than 40 characters.
        """
        scene = self.scene()
        problems = [
            f"relation: {name!r} is not in owners"
            for name in (who, owner)
            if name not in scene.owners
        ]
        word = " ".join(str(relation).split())
        if not word or len(word) > 40:
            problems.append(f"relation: {relation!r} must be a word of 1 to 40 characters")
        if who == owner and not problems:
            problems.append(f"relation: {who!r} cannot be their own {word}")
        if problems:
            raise SceneError(problems)
        return self.append(
            RELATION_SET, None, {"who": who, "relation": word, "owner": owner}, seen_at
        )

    def change_owner(
        self,
        object_id: str,
        owner: str,
        responder: str | None = None,
        *,
        text: str = "",
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log "this is now Jiro's": a new answer that supersedes every earlier one.

        Raises
        ------
        SceneError
            For an unknown object, owner (not an owner, ``shared`` or a known group) or
            responder.
        """
        from actowl.scenes.scene import normalise_owner

        scene = self.live().scene
        scene.index_of(object_id)
        word = normalise_owner(scene, owner)
        data = {"owner": word, "responder": responder, "text": text or owner}
        return self.append(OWNER_CHANGED, object_id, data, seen_at)

    def set_policy(
        self,
        *,
        forget_moved: bool | None = None,
        move_distance: float | None = None,
        max_age_days: float | str | None = "keep",
    ) -> StoreConfig:
        """Change the staleness rule (configuration, not evidence: the log is untouched).

        ``max_age_days=None`` turns the age rule off; ``"keep"`` leaves it as it is.
        """
        if self.readonly:
            raise StoreUnavailable(f"{self.path}: opened read-only; nothing was changed")
        changes: dict[str, Any] = {}
        if forget_moved is not None:
            changes["forget_moved"] = bool(forget_moved)
        if move_distance is not None:
            changes["move_distance"] = float(move_distance)
        if max_age_days != "keep":
            changes["max_age_days"] = None if max_age_days is None else float(max_age_days)
        config = replace(self.config, **changes)
        if config == self.config:
            return config
        with _transaction(self._db, self.path):
            try:
                self._db.execute(
                    "UPDATE meta SET value = ? WHERE key = 'config'",
                    (json.dumps(config.to_json(), ensure_ascii=False),),
                )
            except sqlite3.Error as exc:
                raise _db_error(self.path, exc) from None
        self.config = config
        self._live = None
        return config

    def scene(self, events: Iterable[Event] | None = None) -> Scene:
        """The current scene: the stored scene with every logged edit applied."""
        if events is None:
            return self.live().scene
        return apply_edits(self.base_scene, valid_log(self.base_scene, events)[0])

    # -- the learner -------------------------------------------------------------------
    def live(self, now: str | datetime | None = None) -> LiveState:
        """The live state: the log as read, the answers in effect and the learner.

        Brought up to date with the file (another process may have appended) and with the
        clock (answers may have aged); built from the snapshot, else rebuilt, on first use.
        """
        when = self._now(now) if now is not None else self._clock()
        live = self._live
        if live is None:
            live = self._live = LiveState.load(self, when)
            if live.source != "snapshot" and self.read_snapshot_seq() is not None:
                self._snapshot_seq = -1  # a snapshot not used: replaced at the next write
            return live
        live = self._advance(live, when)
        self._live = live
        return live

    def _advance(self, live: LiveState, now: datetime | None) -> LiveState:
        last = self.last_seq()
        if last != live.seq:
            return live.advance(self.events(live.seq), self, now)
        return live.at(self, now)

    def _clock(self) -> datetime | None:
        return self._now(None)

    def learner(self, events: list[Event] | None = None, now: str | datetime | None = None) -> Any:
        """The learner of the log (a copy of the live one, or rebuilt for ``events``).

        ``now`` (default: the clock) matters only with an age limit (``max_age_days``).
        """
        if events is None:
            return copy.copy(self.live(now).learner)
        kept, _ = valid_log(self.base_scene, events)
        return rebuild_learner(self.base_scene, self.config, self.seed, kept, now=self._now(now))

    def answer_states(
        self, events: list[Event] | None = None, now: str | datetime | None = None
    ) -> list[AnswerState]:
        """What happened to every answer of the log (:func:`answer_states`)."""
        if events is None:
            return list(self.live(now).states)
        kept, _ = valid_log(self.base_scene, events)
        return answer_states(self.base_scene, kept, self.config, self._now(now))

    def _now(self, now: str | datetime | None) -> datetime | None:
        if self.config.max_age_days is None:
            return None
        return datetime.now(UTC) if now is None else parse_time(now)

    # -- the snapshot ------------------------------------------------------------------
    def _write_snapshot(self, live: LiveState) -> None:
        if "snapshot" not in self._tables():
            return
        try:
            data = dump_learner(live.learner)
        except Exception:  # a learner the format cannot hold (SnapshotError) is rebuilt next time
            self._db.execute("DELETE FROM snapshot")
            return
        self._db.execute(
            "INSERT OR REPLACE INTO snapshot (id, seq, key, states, digest, data)"
            " VALUES (1, ?, ?, ?, ?, ?)",
            (
                live.seq,
                snapshot_key(self),
                live.signature(),
                hashlib.sha256(data).hexdigest(),
                data,
            ),
        )

    def read_snapshot(self) -> tuple[int, str, str, str, bytes] | None:
        """(seq, key, states signature, digest, data) of the stored snapshot, or None."""
        if "snapshot" not in self._tables():
            return None
        row = self._read("SELECT seq, key, states, digest, data FROM snapshot WHERE id = 1")
        if not row:
            return None
        seq, key, states, digest, data = row[0]
        return int(seq), str(key), str(states), str(digest), bytes(data)

    def read_snapshot_seq(self) -> int | None:
        """The log position of the stored snapshot, or None when there is none."""
        if "snapshot" not in self._tables():
            return None
        row = self._read("SELECT seq FROM snapshot WHERE id = 1")
        return int(row[0][0]) if row else None

    def save_snapshot(self) -> bool:
        """Store the live learner as the snapshot (best effort); True when written."""
        if self.readonly:
            return False
        try:
            live = self.live()
            with _transaction(self._db, self.path):
                self._write_snapshot(live)
            self._snapshot_seq = live.seq
        except (StoreError, sqlite3.Error):
            return False
        return True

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
        """Make a store at ``path`` from :meth:`export` data, whole or not at all
        (:func:`build_store`).

        The export is checked first (:func:`parse_export`: every event as it would be when
        it was first written, no unknown field, no string longer than
        :data:`MAX_EXPORT_STRING`, the batch marks as committed); the first problem refuses
        the whole import, and nothing is written. The learner must build from it.

        Raises
        ------
        StoreError
            For data that is not an export, or an existing ``path`` without ``force``;
            :class:`StoreFull` when the disk cannot take it (``path`` is left as it was).
        """
        scene, config, seed, events, created = parse_export(data)
        rows = _meta_rows(scene, config, seed, created or _now())

        def builds(store: Store) -> None:
            try:  # the learner must build from it: settings the scene cannot take are refused
                store.live()
            except StoreError:
                raise
            except Exception as exc:
                raise StoreError(
                    f"store export: its settings and scene give no learner "
                    f"({type(exc).__name__}: {exc})".splitlines()[0][:300]
                ) from None
            store.save_snapshot()  # best effort, as on closing a store

        build_store(Path(path), lambda db: _fill(db, rows, events), force=force, check=builds)
        return cls.open(path)


class IdempotencyConflict(StoreError):
    """An idempotency key given again for a different request."""


# ------------------------------------------------------------------------------------------
# Making a store whole or not at all
# ------------------------------------------------------------------------------------------
def _meta_rows(scene: Scene, config: StoreConfig, seed: int, created: str) -> dict[str, str]:
    return {
        "scene": json.dumps(scene.to_dict(), ensure_ascii=False),
        "config": json.dumps(config.to_json(), ensure_ascii=False),
        "seed": str(int(seed)),
        "created": created,
    }


def _fill(db: sqlite3.Connection, meta: Mapping[str, str], events: Sequence[Event]) -> None:
    db.executemany("INSERT INTO meta (key, value) VALUES (?, ?)", meta.items())
    db.executemany(
        "INSERT INTO events (seq, kind, object_id, data, time, seen_at) VALUES (?, ?, ?, ?, ?, ?)",
        [(e.seq, e.kind, e.object_id, json.dumps(e.data, ensure_ascii=False), e.time, e.seen)
         for e in events],
    )  # fmt: skip


def _check_target(path: Path, force: bool) -> None:
    """Refuse a target that exists (without ``force``), is not a store (``force`` replaces
    only a store, or an empty file), or lies where nothing can be written."""
    if path.exists() or path.is_symlink():
        if not force:
            raise StoreError(f"{path} already exists (use --force to replace it)")
        if not path.is_file():
            raise StoreError(f"{path}: not a file; nothing was changed")
        if path.stat().st_size > 0:
            inspect_file(path)  # --force replaces a store, never some other file
    if not path.parent.is_dir():
        raise StoreError(f"{path.parent}: no such directory")
    if not os.access(path.parent, os.W_OK):
        raise StoreUnavailable(f"{path.parent}: cannot write there; nothing was made")


def _release(path: Path) -> None:
    """Just before a new store is renamed over the store at ``path``: the old store's WAL
    (committed pages not yet in its file) checkpointed into it, then its WAL and WAL index
    removed, as a WAL left beside the new file would be read as part of it.

    Raises
    ------
    StoreBusy
        When another process has the old store open and the WAL cannot be emptied.
    StoreFull
        When the checkpoint cannot be written (the old store keeps its WAL, and all of it).
    """
    wal = Path(f"{path}-wal")
    if wal.is_file() and wal.stat().st_size > 0:
        db = _connect(path)
        try:
            busy = int(db.execute("PRAGMA wal_checkpoint(TRUNCATE)").fetchone()[0])
        except sqlite3.Error as exc:
            raise _db_error(path, exc) from None
        finally:
            db.close()
        if busy:
            raise StoreBusy(f"{path} is in use by another process; nothing was changed")
    for suffix in ("-wal", "-shm"):
        Path(f"{path}{suffix}").unlink(missing_ok=True)


def build_store(
    path: Path,
    fill: Callable[[sqlite3.Connection], None],
    *,
    force: bool = False,
    check: Callable[[Store], None] | None = None,
) -> None:
    """Make the store at ``path`` whole or not at all.

    The new file is built beside ``path`` (:func:`actowl.files.replacing`): the schema, then
    ``fill`` in one transaction, then ``check`` on the new store (an import: the learner
    builds), then it is switched to the WAL journal and closed. Only then, after the old
    store's WAL is emptied into it (:func:`_release`), is it synced and renamed over
    ``path``. Any failure removes the new file and leaves ``path`` as it was: no file, or the
    old store with every event it had.

    Raises
    ------
    StoreError
        For a target :func:`_check_target` refuses, and whatever ``check`` raises.
    StoreFull
        When the disk (or a file-size limit) cannot take the new store.
    """
    left = "the old store is left as it was" if path.is_file() else "no file was made"
    try:
        _check_target(path, force)
        with files.replacing(path) as tmp:
            db = sqlite3.connect(str(tmp), isolation_level=None, check_same_thread=False)
            try:
                db.execute("PRAGMA synchronous = FULL")  # a rollback journal until it is whole
                migrate(db)
                with _transaction(db, path):
                    fill(db)
                if check is not None:
                    check(Store(tmp, db))
                mode = db.execute("PRAGMA journal_mode = WAL").fetchone()[0]
                if str(mode).lower() != "wal":
                    raise StoreUnavailable(f"{path}: cannot switch the new store to WAL mode")
            finally:
                db.close()
            for suffix in files.SQLITE_SIDE_FILES:  # closed whole: nothing may be left beside
                side = Path(f"{tmp}{suffix}")
                if side.is_file() and side.stat().st_size > 0 and suffix != "-shm":
                    raise StoreFull(f"{path}: cannot write: the new store was not finished "
                                    f"({suffix} left); {left}")  # fmt: skip
                side.unlink(missing_ok=True)
            if path.is_file():
                _release(path)
    except sqlite3.Error as exc:
        err = _db_error(path, exc)
        if isinstance(err, StoreFull):
            raise StoreFull(f"{path}: cannot write: {NO_ROOM} ({err.cause}); {left}",
                            err.cause) from None  # fmt: skip
        raise err from None
    except StoreFull as exc:
        raise StoreFull(f"{path}: cannot write: {NO_ROOM} ({exc.cause}); {left}",
                        exc.cause) from None  # fmt: skip
    except OSError as exc:
        if files.no_room(exc):
            raise StoreFull(f"{path}: cannot write: {files.why(exc)}; {left}",
                            exc.strerror or "") from None  # fmt: skip
        raise StoreUnavailable(f"{path}: cannot write: {files.why(exc)}; {left}") from None


def check_store_config(config: StoreConfig) -> None:
    """The limits a store's policy must keep (priors, distances); the learner's settings
    keep their own (:class:`~actowl.engine.settings.Settings`)."""
    for cls_, p in dict(config.priors).items():
        try:
            value = check_number(p, limit=1.0)
        except ValueError as exc:
            raise StoreError(f"priors[{cls_}]: {exc}") from None
        if value < 0:
            raise StoreError(f"priors[{cls_}]: must be in [0, 1]")
    if not config.move_distance <= MAX_COORDINATE:
        raise StoreError(f"move distance must be at most {MAX_COORDINATE:g} metres")
    if config.max_age_days is not None and not math.isfinite(config.max_age_days):
        raise StoreError("max age must be a finite number of days")


#: The JSON type each known setting of a store must have in an export (others are left to
#: :meth:`StoreConfig.from_json`).
_SETTING_TYPES: dict[str, tuple[type, ...]] = {
    "particles": (int,),
    "preclassify": (bool,),
    "forget_moved": (bool,),
    "move_distance": (int, float),
    "max_age_days": (int, float, type(None)),
    "elimination": (int, float, type(None)),
    "selector": (str,),
    "backend": (str,),
    "reliability": (str,),
    "sharedness": (str,),
    "calibration": (str,),
    "weights": (str, type(None)),
    "priors": (dict,),
}


def check_settings_data(data: Mapping[str, Any]) -> None:
    """Refuse stored settings of the wrong JSON type (``"100"`` particles, ``"false"``)."""
    for key, kinds in _SETTING_TYPES.items():
        if key not in data:
            continue
        value = data[key]
        bad = not isinstance(value, kinds) or (isinstance(value, bool) and bool not in kinds)
        if bad:
            names = " or ".join("null" if k is type(None) else k.__name__ for k in kinds)
            raise StoreError(f"store settings: {key!r} must be {names}, not {value!r}"[:200])
    for cls_, p in dict(data.get("priors") or {}).items():
        if isinstance(p, bool) or not isinstance(p, int | float):
            raise StoreError(f"store settings: priors[{cls_}] must be a number")


def parse_export(data: Any) -> tuple[Scene, StoreConfig, int, list[Event], str]:
    """(scene, configuration, seed, events, created) of :meth:`Store.export` data, checked.

    The export must be strict: no field :meth:`Store.export` does not write
    (:data:`EXPORT_FIELDS`, :data:`EVENT_FIELDS` and :data:`KIND_FIELDS`, the configuration's
    keys), no string anywhere longer than :data:`MAX_EXPORT_STRING`, and batch marks as
    :meth:`Store.append_many` commits them (:func:`check_batches`).

    Raises
    ------
    StoreError
        Naming the first problem (``store export: events[3]: ...``).
    """
    if not isinstance(data, Mapping) or data.get("format") != EXPORT_FORMAT:
        raise StoreError(f"not an actowl store export (expected format {EXPORT_FORMAT!r})")
    check_strings(data)
    _no_other_fields(data, EXPORT_FIELDS, "store export")
    for key in ("scene", "config", "seed", "events"):
        if key not in data:
            raise StoreError(f"store export: missing {key!r}")
    version = data.get("schema_version", SCHEMA_VERSION)
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise StoreError("store export: 'schema_version' must be a whole number >= 1")
    if version > SCHEMA_VERSION:
        raise StoreError(
            f"store export: schema version {version} is newer than this actowl understands "
            f"({SCHEMA_VERSION}); upgrade actowl"
        )
    if not isinstance(data["events"], list):
        raise StoreError("store export: 'events' must be a list")
    seed = data["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**63:
        raise StoreError("store export: 'seed' must be a whole number >= 0")
    if not isinstance(data["config"], Mapping):
        raise StoreError("store export: 'config' must be a mapping")
    _no_other_fields(data["config"], CONFIG_FIELDS, "store export: config")
    created = data.get("created", "")
    if not isinstance(created, str):
        raise StoreError("store export: 'created' must be text")
    if created:
        try:
            parse_time(created)
        except StoreError as exc:
            raise StoreError(f"store export: created: {exc}") from None
    try:
        scene = scene_from_data(data["scene"])
    except SceneError as exc:
        raise StoreError(f"store export: scene: {exc.problems[0]}") from None
    check_settings_data(data["config"])
    try:
        config = StoreConfig.from_json(data["config"])
    except StoreError:
        raise
    except Exception as exc:  # e.g. a 30-digit integer setting: OverflowError
        raise StoreError(f"store export: config: {type(exc).__name__}: {exc}"[:300]) from None
    check_store_config(config)
    events: list[Event] = []
    last = 0
    check = LogCheck(scene)
    for j, item in enumerate(data["events"]):
        where = f"store export: events[{j}]"
        if not isinstance(item, Mapping) or item.get("kind") not in EVENT_KINDS:
            raise StoreError(f"{where}: not an event (a mapping with a known 'kind')")
        _no_other_fields(item, (*EVENT_FIELDS, *KIND_FIELDS[item["kind"]]),
                         f"{where} ({item['kind']})")  # fmt: skip
        seq = item.get("seq", last + 1)
        if isinstance(seq, bool) or not isinstance(seq, int) or not last < seq < 2**62:
            raise StoreError(f"{where}: 'seq' must be a whole number that increases")
        last = seq
        skip = ("seq", "kind", "object", "time", "seen_at")
        rest = {k: v for k, v in item.items() if k not in skip}
        object_id = item.get("object")
        if item["kind"] == OBJECT_ADDED:
            fields = rest.pop("fields", object_id)  # older exports: the dict as "object"
            if not isinstance(fields, Mapping) or not isinstance(fields.get("id"), str):
                raise StoreError(f"{where}: the added object is missing")
            rest["object"], object_id = dict(fields), fields["id"]
        if object_id is not None and not isinstance(object_id, str):
            raise StoreError(f"{where}: 'object' must be text")
        when = item.get("time", "")
        seen = item.get("seen_at") or when
        if not isinstance(when, str) or not isinstance(seen, str):
            raise StoreError(f"{where}: 'time' and 'seen_at' must be text")
        if seen:
            try:
                parse_time(seen)
            except StoreError as exc:
                raise StoreError(f"{where}: {exc}") from None
        event = Event(seq, str(item["kind"]), object_id, rest, when, seen)
        why = check.problem(event)
        if why is not None:
            raise StoreError(f"{where}: {why}")
        check.apply(event)
        events.append(event)
    check_batches(events)
    return scene, config, int(seed), events, created


#: The keys of a store's configuration (:meth:`StoreConfig.to_json`, and the flat settings of
#: stores written before the settings were kept whole).
CONFIG_FIELDS = (
    "settings", "preclassify", "priors", "backend", "forget_moved", "move_distance",
    "max_age_days", *LEGACY_SETTINGS,
)  # fmt: skip


def _no_other_fields(data: Mapping[str, Any], known: Sequence[str], where: str) -> None:
    other = [k for k in data if k not in known]
    if other:
        raise StoreError(f"{where}: unknown field {str(other[0])[:60]!r}")


def check_strings(data: Any, limit: int = MAX_EXPORT_STRING) -> None:
    """Refuse a string (a value or a key) longer than ``limit`` anywhere in ``data``, naming
    where (``store export: scene.name: a string of 104857600 characters (at most 2000)``).

    Raises
    ------
    StoreError
    """
    stack: list[tuple[str, Any]] = [("", data)]
    while stack:
        where, value = stack.pop()
        if isinstance(value, str):
            if len(value) > limit:
                raise StoreError(
                    f"store export: {where or 'it'}: a string of {len(value)} characters "
                    f"(at most {limit})"
                )
        elif isinstance(value, Mapping):
            for key, item in value.items():
                name = f"{where}.{key}" if where else str(key)
                if isinstance(key, str) and len(key) > limit:
                    raise StoreError(
                        f"store export: {where or 'it'}: a field name of {len(key)} characters "
                        f"(at most {limit})"
                    )
                stack.append((name, item))
        elif isinstance(value, list | tuple):
            stack.extend((f"{where}[{j}]", item) for j, item in enumerate(value))


def check_batches(events: Sequence[Event]) -> None:
    """Refuse batch marks that :meth:`Store.append_many` cannot have written.

    A batch is two or more answers committed in one transaction: consecutive seqs, one commit
    time, each marked with the seq of the first (``batch``); an answer committed alone has no
    mark. A mark that was moved, merged with another batch's, given to a lone answer, or
    taken off the first or the last answer of a batch is refused, as each changes how the
    log is replayed (one model update per batch) and so the beliefs.

    Raises
    ------
    StoreError
        Naming the event (``store export: events[3]: ...``).
    """
    j = 0
    while j < len(events):
        first = events[j]
        mark = first.data.get("batch") if first.kind == ANSWER else None
        if mark is None:
            j += 1
            continue
        where = f"store export: events[{j}]"
        if mark != first.seq:
            raise StoreError(f"{where}: 'batch' {mark} is not the seq of its batch's first answer")
        k = j + 1
        while k < len(events) and events[k].kind == ANSWER and events[k].data.get("batch") == mark:
            if events[k].seq != events[k - 1].seq + 1 or events[k].time != first.time:
                raise StoreError(
                    f"store export: events[{k}]: batch {mark} joins answers committed apart "
                    "(their seqs or times differ)"
                )
            k += 1
        if k - j < 2:
            raise StoreError(
                f"{where}: batch {mark} has one answer (an answer committed alone has no mark)"
            )
        after = events[k] if k < len(events) else None
        if (
            after is not None
            and after.kind == ANSWER
            and "batch" not in after.data
            and after.seq == events[k - 1].seq + 1
            and after.time == first.time
        ):
            raise StoreError(
                f"store export: events[{k}]: committed with batch {mark} but not marked"
            )
        j = k


class _transaction:
    """``BEGIN IMMEDIATE`` … ``COMMIT``; a lock held too long becomes :class:`StoreBusy`, a
    failed statement or COMMIT is rolled back and becomes a :class:`StoreError` naming it
    (:class:`StoreFull` when the disk cannot take it)."""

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
                _rollback(self.db)
                raise _db_error(self.path, err) from None
        else:
            _rollback(self.db)
            if isinstance(exc, sqlite3.Error):  # a statement of the block: say what it means
                raise _db_error(self.path, exc) from None


# ------------------------------------------------------------------------------------------
# Pure functions of scene + log
# ------------------------------------------------------------------------------------------
def logged_relations(scene: Scene, events: Iterable[Event]) -> dict[str, dict[str, str]]:
    """The scene's ``relations`` with every logged :data:`RELATION_SET` added (later wins)."""
    out = {who: dict(rel) for who, rel in scene.relations.items()}
    for e in events:
        if e.kind == RELATION_SET:
            out.setdefault(str(e.data["who"]), {})[str(e.data["relation"])] = str(e.data["owner"])
    return out


def with_logged_relations(scene: Scene, events: Iterable[Event]) -> Scene:
    """The scene with the relations people told since (``relation_set`` events) added, so an
    instruction ("bring me my dad's mug") reads them as an answer does."""
    relations = logged_relations(scene, events)
    if relations == scene.relations:
        return scene
    return scene_from_data({**scene.to_dict(), "relations": relations})


def undone_seqs(events: Iterable[Event]) -> set[int]:
    return {int(e.data["undoes"]) for e in events if e.kind == UNDO}


def undoable(events: Sequence[Event]) -> Event | None:
    """The last answer, skip or owner change that changed the learner and is not undone yet."""
    undone = undone_seqs(events)
    for e in reversed(events):
        if e.seq in undone:
            continue
        if e.kind in (SKIP, OWNER_CHANGED) or (
            e.kind == ANSWER and e.data.get("effect") in ("tell", "skip")
        ):
            return e
    return None


@dataclass(frozen=True)
class AnswerState:
    """One answer (or skip, or owner change) of the log and whether it is still in effect.

    Attributes
    ----------
    seq : int
    object_id : str
    word : str or None
        The owner, ``shared`` or a group label; None for a skip ("I don't know").
    responder : str or None
    status : str
        ``in-effect``; ``undone``; ``superseded`` (a later owner change); ``moved`` (the
        object moved to another area or further than the move distance since it was
        answered); ``aged`` (older than the age limit); ``removed`` (the object is gone).
    replace_old : bool
        An owner change ("this is now Jiro's").
    seen_at : str
    why : str
        For ``moved``: where to ("the kitchen", or "2.3 m"); for ``aged``: the age in days.
    batch : int or None
        The batch it was committed in (:meth:`Store.append_many`): answers of one batch
        are replayed with one model update.
    """

    seq: int
    object_id: str
    word: str | None
    responder: str | None
    status: str
    replace_old: bool = False
    seen_at: str = ""
    why: str = ""
    batch: int | None = None


def area_at(scene: Scene, x: float, y: float, area: str | None = None) -> str | None:
    """The declared area, else the first of the scene's area boxes containing (x, y)."""
    if area is not None:
        return area
    for a in scene.areas:
        if a.contains(x, y):
            return a.name
    return None


def _answer_like(e: Event) -> bool:
    if e.kind in (SKIP, OWNER_CHANGED):
        return True
    return e.kind == ANSWER and e.data.get("effect") in ("tell", "skip")


def answer_states(
    scene: Scene,
    events: Iterable[Event],
    config: StoreConfig | None = None,
    now: datetime | None = None,
) -> list[AnswerState]:
    """What happened to every answer, skip and owner change of the log, in log order.

    The rule (docs/robot.md, "Ownership that changes"): an answer is in effect until

    * it is undone;
    * an owner change about the same object comes later (``superseded``);
    * the object moves, after it, to another area, or further than ``config.move_distance``
      from where it was when last answered (``moved``; only with ``config.forget_moved``);
    * the object is removed (``removed``; an object added again under the same id starts
      afresh);
    * with ``config.max_age_days`` and ``now``: it was seen longer ago than that (``aged``).

    Computed by one walk over the log (:class:`AnswerTracker`, which an open store carries
    forward one event at a time).

    Parameters
    ----------
    scene : Scene
        The stored scene (before any edit).
    events : iterable of Event
        The log, in order.
    config : StoreConfig, optional
        The staleness rule (default :class:`StoreConfig`'s).
    now : datetime, optional
        The clock for the age rule (ignored without ``max_age_days``).
    """
    return AnswerTracker.walk(scene, events, config).states(now)


class AnswerTracker:
    """:func:`answer_states` kept up to date one event at a time.

    It holds where every object is, which answers are in effect (per object) and where each
    object was when last answered, so that a new answer, skip, owner change or edit is
    applied in time independent of the length of the log: a new answer is appended; an
    owner change, a move that makes answers stale or a removal closes the object's answers
    in effect. Only an undo rewrites the past (the undone answer never counted: it did not
    supersede, anchor or get closed), so :meth:`add` refuses it and the caller walks the
    log again (:meth:`walk`). The age rule is applied on reading (:meth:`states`), as it
    depends on the clock. :meth:`add` changes this tracker; :meth:`copy` first to keep one.
    """

    def __init__(self, scene: Scene, config: StoreConfig | None = None):
        self.scene = scene
        self.config = config or StoreConfig()
        self.where: dict[str, tuple[float, float, str | None]] = {
            o.id: (o.x, o.y, area_at(scene, o.x, o.y, o.area)) for o in scene.objects
        }
        self._states: list[AnswerState] = []
        self.live: dict[str, list[int]] = {}  # object -> indexes into states still in effect
        self.anchor: dict[str, tuple[float, float, str | None]] = {}  # where when last answered

    @classmethod
    def walk(
        cls, scene: Scene, events: Iterable[Event], config: StoreConfig | None = None
    ) -> AnswerTracker:
        """The tracker after the whole log (undos included)."""
        evs = list(events)
        tracker = cls(scene, config)
        undone = undone_seqs(evs)
        for e in evs:
            tracker._step(e, e.seq in undone)
        return tracker

    def copy(self) -> AnswerTracker:
        other = copy.copy(self)
        other.where = dict(self.where)
        other._states = list(self._states)
        other.live = {k: list(v) for k, v in self.live.items()}
        other.anchor = dict(self.anchor)
        return other

    def add(self, e: Event) -> None:
        """Apply the log's next event (not an undo: that one needs :meth:`walk`)."""
        if e.kind == UNDO:
            raise ValueError("an undo rewrites earlier answers: walk the log again")
        self._step(e, False)

    def _close(self, oid: str, status: str, why: str = "") -> None:
        for j in self.live.pop(oid, []):
            self._states[j] = replace(self._states[j], status=status, why=why)
        self.anchor.pop(oid, None)

    def _step(self, e: Event, undone: bool) -> None:
        oid, where, states = e.object_id, self.where, self._states
        if _answer_like(e) and oid is not None:
            if e.kind == OWNER_CHANGED:
                word: str | None = str(e.data["owner"])
            elif e.kind == SKIP or e.data.get("effect") == "skip":
                word = None
            else:
                word = str(e.data["owner"])
            status = UNDONE if undone else (REMOVED if oid not in where else IN_EFFECT)
            states.append(
                AnswerState(e.seq, oid, word, e.data.get("responder"), status,
                            replace_old=e.kind == OWNER_CHANGED, seen_at=e.seen,
                            batch=e.data.get("batch") if e.kind == ANSWER else None)
            )  # fmt: skip
            if status != IN_EFFECT:
                return
            if e.kind == OWNER_CHANGED:
                self._close(oid, SUPERSEDED)
            self.live.setdefault(oid, []).append(len(states) - 1)
            self.anchor[oid] = where[oid]
        elif e.kind == OBJECT_ADDED and oid is not None:
            o = e.data["object"]
            x, y = float(o["x"]), float(o["y"])
            where[oid] = (x, y, area_at(self.scene, x, y, o.get("area")))
        elif e.kind == OBJECT_MOVED and oid in where:
            x, y = float(e.data["x"]), float(e.data["y"])
            where[oid] = (x, y, area_at(self.scene, x, y, e.data.get("area")))
            if self.config.forget_moved and oid in self.anchor:
                why = moved_since(self.anchor[oid], where[oid], self.config.move_distance)
                if why:
                    self._close(oid, MOVED, why)
        elif e.kind == OBJECT_REMOVED and oid in where:
            self._close(oid, REMOVED)
            del where[oid]

    def states(self, now: datetime | None = None) -> list[AnswerState]:
        """Every answer's state, in log order; with an age limit and ``now``, answers in
        effect seen longer ago than the limit are ``aged`` (the tracker itself is unchanged)."""
        out = list(self._states)
        cfg = self.config
        if cfg.max_age_days is not None and now is not None:
            limit = timedelta(days=cfg.max_age_days)
            for js in self.live.values():
                for j in js:
                    age = now - parse_time(out[j].seen_at)
                    if age > limit:
                        out[j] = replace(out[j], status=AGED, why=f"{age.days} days")
        return out


def moved_since(
    before: tuple[float, float, str | None], after: tuple[float, float, str | None], distance: float
) -> str:
    """Why a move makes answers stale ("the kitchen", "2.3 m"), or "" when it does not.

    ``before``/``after`` are (x, y, area or None); a change of known area counts, else a
    straight-line distance above ``distance`` metres.
    """
    if before[2] is not None and after[2] is not None and before[2] != after[2]:
        return "the " + after[2].replace("_", " ")
    d = float(((after[0] - before[0]) ** 2 + (after[1] - before[1]) ** 2) ** 0.5)
    if d > distance:
        return f"{d:.1f} m"
    return ""


def effective_answers(
    events: Iterable[Event],
    scene: Scene,
    config: StoreConfig | None = None,
    now: datetime | None = None,
) -> list[tuple[str, str | None]]:
    """(object id, answer word or None for a skip) still in effect, in log order.

    ``scene`` is the stored scene (before edits); see :func:`answer_states` for the rule.
    An object answered twice keeps both here (the learner decides: with trusted answers the
    latest replaces the earlier).
    """
    return [
        (s.object_id, s.word)
        for s in answer_states(scene, events, config, now)
        if s.status == IN_EFFECT
    ]


def apply_edits(scene: Scene, events: Iterable[Event]) -> Scene:
    """The scene after the logged object edits (added, moved, removed, seen used), validated."""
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
        elif e.kind == SEEN_USING:
            for o in objects:
                if o["id"] == e.object_id:
                    o["seen"] = [*o.get("seen", []), e.data["user"]]
        else:
            continue
        changed = True
    if not changed:
        return scene
    return scene_from_data({**data, "objects": objects})


def rebuild_learner(
    scene: Scene,
    config: StoreConfig,
    seed: int,
    events: list[Event],
    *,
    now: datetime | None = None,
    states: Sequence[AnswerState] | None = None,
) -> Any:
    """A :class:`~actowl.engine.learner.Learner` in the state the log describes.

    Same seed and configuration, the pre-classification with the stored priors (and those
    recorded with added objects), then ``tell``/``skip`` for every answer still in effect
    (:func:`answer_states`), in log order; an owner change is told with ``replace_old``.
    Stale answers are simply not replayed, which is what ``Learner.forget`` would leave.
    ``events`` must be ones :func:`valid_log` accepts. When the settings make the result
    path-independent (:func:`replay_is_path_free`) the model is updated once at the end
    rather than after every answer: the same learner, for a fraction of the work.
    ``states`` are :func:`answer_states` of ``events`` at ``now`` when the caller has them.
    """
    current = apply_edits(scene, events)
    learner = Learner(current, config.settings, seed)
    if states is None:
        states = answer_states(scene, events, config, now)
    states = [s for s in states if s.status == IN_EFFECT]
    path_free = replay_is_path_free(learner)
    with _one_update(learner) if path_free else _nothing():
        if config.preclassify:
            priors = dict(config.priors)
            for e in events:
                if e.kind == OBJECT_ADDED and "p_owned" in e.data:
                    priors.setdefault(str(e.data["object"].get("class")), float(e.data["p_owned"]))
            learner.preclassify(priors)
        replay(learner, states, once=path_free)
    return learner


def replay(learner: Any, states: Sequence[AnswerState], *, once: bool = False) -> None:
    """Tell (or skip) ``states`` in order; the answers of one batch (consecutive states with
    the same :attr:`AnswerState.batch`) with one model update, as they were committed.
    ``once``: the caller updates the model once at the end anyway (:class:`_one_update`)."""
    j = 0
    while j < len(states):
        k = j + 1
        batch = states[j].batch
        if batch is not None:
            while k < len(states) and states[k].batch == batch:
                k += 1
        with _one_update(learner) if k - j > 1 and not once else _nothing():
            for s in states[j:k]:
                _replay_one(learner, s)
        j = k


class _nothing:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


# ------------------------------------------------------------------------------------------
# One validation for every event, at every door (a new event, a replay, an import)
# ------------------------------------------------------------------------------------------
class LogCheck:
    """Walks a log with the scene as it stands after each event, and names what is wrong.

    :meth:`problem` says why an event cannot be applied now (None when it can); :meth:`apply`
    moves on past it. The rules: the object exists (or, for an added one, does not yet and
    is a valid scene object on the map); coordinates are numbers inside the stored scene's
    bounds (:func:`~actowl.scenes.scene.check_position`); areas are declared; owners,
    responders and users are the scene's; texts are text of bounded length; an undo undoes
    an earlier answer, skip or owner change not undone yet.
    """

    def __init__(self, base: Scene):
        self.base = base
        self._base_data = base.to_dict()
        self.objects: dict[str, dict[str, Any]] = {
            str(o["id"]): dict(o) for o in self._base_data["objects"]
        }
        self._areas = {a.name for a in base.areas}
        self._scene: Scene | None = base
        self._undoable: set[int] = set()

    def copy(self) -> LogCheck:
        other = copy.copy(self)
        other.objects = {k: dict(v) for k, v in self.objects.items()}
        other._undoable = set(self._undoable)
        return other

    @property
    def scene(self) -> Scene:
        """The scene after the events applied so far."""
        if self._scene is None:
            self._scene = scene_from_data(
                {**self._base_data, "objects": list(self.objects.values())}
            )
        return self._scene

    def problem(self, e: Event) -> str | None:
        try:
            self._check(e)
        except SceneError as exc:
            return exc.problems[0]
        except (StoreError, ValueError, TypeError) as exc:
            return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        return None

    def _check(self, e: Event) -> None:
        d = e.data
        if "__damaged__" in d:
            raise StoreError("its data is damaged (not a JSON mapping)")
        if e.kind not in EVENT_KINDS:
            raise StoreError(f"unknown event kind {e.kind!r}")
        parse_time(e.seen)
        oid = e.object_id
        if e.kind == OBJECT_ADDED:
            obj = d.get("object")
            if not isinstance(obj, Mapping) or obj.get("id") != oid or not isinstance(oid, str):
                raise StoreError("the added object is missing or its id differs")
            if oid in self.objects:
                raise SceneError([f"objects[{oid}].id: duplicate id {oid!r}"])
            check_position(self.base, obj.get("x"), obj.get("y"), f"objects[{oid}]")
            scene_from_data({**self._base_data, "objects": [*self.objects.values(), dict(obj)]})
            if "p_owned" in d:
                p = check_number(d["p_owned"], limit=1.0)
                if p < 0:
                    raise StoreError("p_owned must be in [0, 1]")
            return
        if e.kind == UNDO:
            target = d.get("undoes")
            if isinstance(target, bool) or not isinstance(target, int):
                raise StoreError("undo: 'undoes' must be the seq of an earlier event")
            if target not in self._undoable:
                raise StoreError(
                    f"undo: event {target} is not an answer, skip or owner change to undo"
                )
            return
        if e.kind == RELATION_SET:
            who, owner, word = d.get("who"), d.get("owner"), d.get("relation")
            for name in (who, owner):
                self._person(name, "relation")
            if who is None or owner is None or who == owner:
                raise SceneError(["relation: needs two different owners"])
            if not isinstance(word, str) or not 1 <= len(" ".join(word.split())) <= 40:
                raise SceneError([f"relation: {word!r} must be a word of 1 to 40 characters"])
            return
        if not isinstance(oid, str) or oid not in self.objects:
            raise SceneError([f"answers: unknown object {oid!r}"])
        owners = self.base.owners
        if e.kind == ANSWER:
            for key in ("text", "question", "reason"):
                value = d.get(key, "")
                if not isinstance(value, str) or len(value) > MAX_TEXT:
                    raise StoreError(
                        f"answer: {key!r} must be text of at most {MAX_TEXT} characters"
                    )
            effect = d.get("effect")
            if effect not in EFFECTS:
                raise StoreError(f"answer: unknown effect {effect!r}")
            self._person(d.get("responder"), "responder")
            confidence = check_number(d.get("confidence"), limit=1.0)
            if confidence < 0:
                raise StoreError("answer: confidence must be in [0, 1]")
            owner = d.get("owner")
            if not isinstance(owner, str):
                raise StoreError("answer: 'owner' must be text")
            if effect == "tell":
                self._word(owner)
            batch = d.get("batch")
            if batch is not None and (
                isinstance(batch, bool) or not isinstance(batch, int) or not 1 <= batch <= e.seq
            ):
                raise StoreError("answer: 'batch' must be the seq of its batch's first answer")
        elif e.kind == SKIP:
            question = d.get("question", "")
            if not isinstance(question, str) or len(question) > MAX_TEXT:
                raise StoreError(f"skip: 'question' must be text of at most {MAX_TEXT} characters")
        elif e.kind == OWNER_CHANGED:
            owner = d.get("owner")
            if not isinstance(owner, str):
                raise StoreError("owner change: 'owner' must be text")
            self._word(owner)
            self._person(d.get("responder"), "responder")
            text = d.get("text", "")
            if not isinstance(text, str) or len(text) > MAX_TEXT:
                raise StoreError(
                    f"owner change: 'text' must be text of at most {MAX_TEXT} characters"
                )
        elif e.kind == OBJECT_MOVED:
            check_position(self.base, d.get("x"), d.get("y"), f"objects[{oid}]")
            area = d.get("area")
            if area is not None and (not isinstance(area, str) or area not in self._areas):
                raise SceneError([f"objects[{oid}].area: {area!r} is not a declared area"])
        elif e.kind == OBJECT_REMOVED:
            if len(self.objects) == 1:
                raise SceneError(["objects: must list at least one object"])
        elif e.kind == SEEN_USING:
            user = d.get("user")
            if not isinstance(user, str) or user not in owners:
                raise SceneError([f"seen: {user!r} is not in owners"])

    def _person(self, who: Any, field: str) -> None:
        if who is not None and (not isinstance(who, str) or who not in self.base.owners):
            raise SceneError([f"{field}: {who!r} is not in owners"])

    def _word(self, word: str) -> None:
        scene = self.scene
        if word != SHARED and word not in scene.owners and word not in scene.group_labels:
            raise SceneError([f"answer: {word!r} is not an owner of this scene (nor 'shared')"])

    def apply(self, e: Event) -> None:
        """Move on past ``e`` (which :meth:`problem` accepted)."""
        oid = e.object_id
        if e.kind == OBJECT_ADDED:
            self.objects[str(oid)] = dict(e.data["object"])
            self._scene = None
        elif e.kind == OBJECT_MOVED and oid in self.objects:
            o = self.objects[oid]
            o["x"], o["y"] = float(e.data["x"]), float(e.data["y"])
            if e.data.get("area") is None:
                o.pop("area", None)
            else:
                o["area"] = e.data["area"]
            self._scene = None
        elif e.kind == OBJECT_REMOVED:
            self.objects.pop(str(oid), None)
            self._scene = None
        elif e.kind == SEEN_USING and oid in self.objects:
            o = self.objects[oid]
            o["seen"] = [*o.get("seen", []), e.data["user"]]
            self._scene = None
        elif e.kind == UNDO:
            self._undoable.discard(int(e.data["undoes"]))
        elif _answer_like(e):
            self._undoable.add(e.seq)


def valid_log(base: Scene, events: Iterable[Event]) -> tuple[list[Event], list[str]]:
    """The events :class:`LogCheck` accepts, in order, and one line per event it refuses.

    A store written by an older version may hold an event today's rules refuse (a move far
    off the map); it is left out of the replay, so the store still opens and can be repaired.
    """
    check = LogCheck(base)
    kept, problems = [], []
    for e in events:
        why = check.problem(e)
        if why is None:
            check.apply(e)
            kept.append(e)
        else:
            problems.append(f"event {e.seq} ({e.kind}) is left out: {why}")
    return kept, problems


# ------------------------------------------------------------------------------------------
# The live state: the learner kept up to date one event at a time
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LiveState:
    """The log as applied, the answers in effect and the learner they give.

    Never changed once made: :meth:`advance` returns a new state (on a copy of the learner),
    so a reader always sees one whole applied state.

    Attributes
    ----------
    seq : int
        The last event of the log applied (refused ones count: they were read).
    events : list of Event
        Every event read (the log).
    kept : list of Event
        Those :class:`LogCheck` accepted (the replay's input).
    problems : list of str
        Why each other event was left out.
    states : list of AnswerState
    learner : Learner
    check : LogCheck
        The validation state after ``kept``.
    now : datetime or None
        The clock the states were computed at (only with an age limit).
    rebuilds : int
        How many times the learner was rebuilt from the log since the store was opened.
    source : str
        ``snapshot`` or ``rebuilt``: how the store's first state was made.
    tracker : AnswerTracker
        The answers' states after ``kept``, carried to the next event (:meth:`advance`).
    """

    seq: int
    events: tuple[Event, ...]
    kept: tuple[Event, ...]
    problems: tuple[str, ...]
    states: tuple[AnswerState, ...]
    learner: Any
    check: LogCheck
    now: datetime | None = None
    rebuilds: int = 0
    source: str = "rebuilt"
    tracker: AnswerTracker | None = None

    @property
    def scene(self) -> Scene:
        return self.check.scene

    def signature(self) -> str:
        """The answers' statuses as text, the part of a snapshot checked against the log."""
        return json.dumps([[s.seq, s.status] for s in self.states])

    @classmethod
    def build(cls, store: Store, events: list[Event], now: datetime | None) -> LiveState:
        """Rebuilt from the log (:func:`rebuild_learner`)."""
        kept, problems = valid_log(store.base_scene, events)
        check = LogCheck(store.base_scene)
        for e in kept:
            check.apply(e)
        tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
        states = tracker.states(now)
        learner = rebuild_learner(
            store.base_scene, store.config, store.seed, kept, now=now, states=states
        )
        seq = events[-1].seq if events else 0
        return cls(seq, tuple(events), tuple(kept), tuple(problems), tuple(states), learner,
                   check, now, 1, tracker=tracker)  # fmt: skip

    @classmethod
    def load(cls, store: Store, now: datetime | None) -> LiveState:
        """From the stored snapshot and the events after it, else rebuilt from the log.

        The snapshot is used only when its key is this code's, configuration's, seed's and
        scene's (:func:`snapshot_key`), its digest matches, its log position exists, the
        answers in effect up to there are what the log says now and it validates
        (:func:`snapshot_learner`).
        """
        events = store.events()
        snap = store.read_snapshot()
        if snap is not None:
            seq, key, states, digest, data = snap
            if (
                key == snapshot_key(store)
                and hashlib.sha256(data).hexdigest() == digest
                and seq <= (events[-1].seq if events else 0)
            ):
                prefix = [e for e in events if e.seq <= seq]
                kept, problems = valid_log(store.base_scene, prefix)
                tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
                st = tracker.states(now)
                learner = None
                if json.dumps([[s.seq, s.status] for s in st]) == states:
                    try:
                        learner = snapshot_learner(store, data)
                    except SnapshotError:  # a pickle, or data that does not validate
                        pass
                if learner is not None:
                    check = LogCheck(store.base_scene)
                    for e in kept:
                        check.apply(e)
                    live = cls(seq, tuple(prefix), tuple(kept), tuple(problems), tuple(st),
                               learner, check, now, 0, "snapshot", tracker)  # fmt: skip
                    return live.advance([e for e in events if e.seq > seq], store, now)
        return cls.build(store, events, now)

    def advance(
        self, new: list[Event], store: Store, now: datetime | None, *, strict: bool = False
    ) -> LiveState:
        """The state after ``new`` events (the log's next ones), as one update.

        Answers, skips and owner changes that leave every earlier answer's status alone are
        told to a copy of the learner, which is what the replay does next; anything else
        (an edit, an undo, earlier answers going stale) rebuilds from the log once. With
        ``strict`` an event the rules refuse raises (a new write); otherwise it is left out
        and named in ``problems`` (an old log).
        """
        if not new:
            return self.at(store, now)
        check = self.check.copy()
        kept, problems = list(self.kept), list(self.problems)
        for e in new:
            why = check.problem(e)
            if why is not None:
                if strict:
                    raise SceneError([why])
                problems.append(f"event {e.seq} ({e.kind}) is left out: {why}")
                continue
            check.apply(e)
            kept.append(e)
        added = kept[len(self.kept) :]
        if any(e.kind == UNDO for e in added):  # it rewrites the past: walk the log again
            tracker = AnswerTracker.walk(store.base_scene, kept, store.config)
        else:
            tracker = self._tracker(store).copy()
            for e in added:
                tracker.add(e)
        states = tuple(tracker.states(now))
        old = self.states
        # a relation told ("my dad is Taro") changes how answers are read, not the learner
        simple = all(e.kind in (ANSWER, SKIP, OWNER_CHANGED, RELATION_SET) for e in added)
        fresh = states[len(old) :]
        learner, rebuilds = self.learner, self.rebuilds
        # the earlier answers' states are mostly the very same objects: a quick comparison
        if simple and states[: len(old)] == old and all(s.status == IN_EFFECT for s in fresh):
            if fresh:
                learner = copy.copy(self.learner)  # tell rebinds, never mutates
                replay(learner, fresh)
        else:
            learner = rebuild_learner(
                store.base_scene, store.config, store.seed, kept, now=now, states=states
            )
            rebuilds += 1
        events = (*self.events, *new)
        return LiveState(new[-1].seq, events, tuple(kept), tuple(problems), states,
                         learner, check, now, rebuilds, self.source, tracker)  # fmt: skip

    def _tracker(self, store: Store) -> AnswerTracker:
        if self.tracker is not None:
            return self.tracker
        return AnswerTracker.walk(store.base_scene, self.kept, store.config)

    def at(self, store: Store, now: datetime | None) -> LiveState:
        """The same log at another clock: rebuilt only if an answer aged in between."""
        if store.config.max_age_days is None or now == self.now:
            return self
        states = self._tracker(store).states(now)
        if tuple(states) == self.states:
            return replace(self, now=now)
        learner = rebuild_learner(
            store.base_scene, store.config, store.seed, list(self.kept), now=now, states=states
        )
        return replace(self, states=tuple(states), learner=learner, now=now,
                       rebuilds=self.rebuilds + 1)  # fmt: skip


def _replay_one(learner: Any, s: AnswerState) -> None:
    if s.word is None:
        learner.skip(s.object_id)
    else:
        learner.tell(s.object_id, s.word, s.responder, replace_old=s.replace_old)


# ------------------------------------------------------------------------------------------
# The snapshot's key and its learner
# ------------------------------------------------------------------------------------------
#: The layers whose code defines the learner's state (their source is part of the key).
_STATE_LAYERS = ("scenes", "core", "policies", "engine")


@cache
def code_fingerprint() -> str:
    """A hash of the source of every module the learner's state depends on."""
    import numpy

    root = Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for layer in _STATE_LAYERS:
        for f in sorted((root / layer).glob("*.py")):
            h.update(f.name.encode())
            h.update(f.read_bytes())
    h.update(Path(__file__).read_bytes())
    h.update(f"{platform.python_version()} numpy {numpy.__version__}".encode())
    return h.hexdigest()


def snapshot_key(store: Store) -> str:
    """The key a snapshot of ``store`` must carry: code, configuration, seed and scene."""
    h = hashlib.sha256(code_fingerprint().encode())
    h.update(json.dumps(store.config.to_json(), sort_keys=True).encode())
    h.update(str(store.seed).encode())
    h.update(json.dumps(store.base_scene.to_dict(), sort_keys=True).encode())
    return h.hexdigest()


def snapshot_learner(store: Store, data: bytes) -> Learner:
    """The learner of a snapshot's ``data``, validated as it is read
    (:func:`~actowl.engine.snapshot.load_learner`: arrays and JSON, no code) and checked to
    be one of ``store``'s settings and seed.

    Raises
    ------
    OldSnapshot
        For a pickle (an earlier version's snapshot): it is never read.
    SnapshotError
        For data that does not validate.
    """
    learner = load_learner(data)
    if learner.config != store.config.settings or learner.seed != store.seed:
        raise SnapshotError("the learner of other settings or another seed")
    return learner


def replay_is_path_free(learner: Any) -> bool:
    """Whether the learner after a replay depends only on the answers in the end.

    Then the model can be updated once after every answer is set, instead of after each:
    answers are trusted or of a fixed reliability (no EM per answer), the weights are not
    learned, the read-out is not calibrated (no record of earlier predictions) and each
    update rebuilds the particles (no incremental update that starts from the last state).
    """
    cfg = learner.config
    update = getattr(cfg, "update", "auto")
    rebuilds = update == "rebuild" or (
        update == "auto" and len(learner.scene.objects) <= REBUILD_MAX_OBJECTS
    )
    return (
        getattr(cfg, "reliability", "trust") in ("trust", "fixed")
        and getattr(cfg, "weights", None) != "auto"
        and getattr(cfg, "calibration", "none") == "none"
        and rebuilds
    )


class _one_update:
    """Within the block the learner's UPDATE-MODEL only notes that it is due; it runs once
    at the end (for :func:`replay_is_path_free` learners, the same result as each time)."""

    def __init__(self, learner: Any):
        self.learner = learner
        self.due = False

    def __enter__(self) -> None:
        def later() -> list[Any]:
            self.due = True
            return []

        self.learner.update_model = later

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        del self.learner.update_model
        if exc_type is None and self.due:
            self.learner.update_model()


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


# ------------------------------------------------------------------------------------------
# Health
# ------------------------------------------------------------------------------------------
def check_store(path: str | Path) -> dict[str, Any]:
    """What a store file holds and whether it is healthy, read without writing to it.

    Returns
    -------
    dict
        ``healthy`` (bool), ``problems`` (one line each), ``notes``, ``schema_version``,
        ``integrity`` (SQLite's ``integrity_check``), ``writable``, ``events`` (count per
        kind and in all), ``objects``, ``owners``, ``answers_in_effect``, ``stale``,
        ``left_out`` (events the replay leaves out, and why), ``snapshot`` (``current``,
        ``behind`` (events after it are applied on opening), ``old format`` (a pickle, never
        read), ``other code or settings``, ``damaged``, ``did not validate (why)``, ``none``)
        and ``scene``.

    Raises
    ------
    StoreError
        For a file that is missing or is not an actowl store at all (nothing is written).
    """
    p = Path(path)
    if not p.is_file():
        raise StoreError(f"{p}: no such store")
    version, _, _ = inspect_file(p)
    report: dict[str, Any] = {
        "path": str(p),
        "bytes": p.stat().st_size,
        "schema_version": version,
        "writable": _writable(p),
        "healthy": False,
        "problems": [],
        "notes": [],
    }
    db = _connect(p, readonly=True)
    try:
        rows = db.execute("PRAGMA integrity_check").fetchall()
        integrity = "; ".join(" ".join(str(r[0]).split()) for r in rows[:5])
    except sqlite3.Error as exc:
        integrity = str(exc)
    finally:
        db.close()
    report["integrity"] = integrity
    if integrity != "ok":
        report["problems"].append(f"SQLite integrity check: {integrity}")
        return report
    if version < SCHEMA_VERSION:
        report["notes"].append(
            f"schema version {version} (this actowl writes {SCHEMA_VERSION}); the next command "
            "that writes upgrades it"
        )
    if version < READABLE_SCHEMA:
        report["healthy"] = True
        return report
    try:
        store = Store.open(p, readonly=True)
    except StoreError as exc:
        report["problems"].append(str(exc))
        return report
    try:
        events = store.events()
        kinds: dict[str, int] = {}
        for e in events:
            kinds[e.kind] = kinds.get(e.kind, 0) + 1
        report["events"] = {"total": len(events), **dict(sorted(kinds.items()))}
        _check_snapshot(store, events, report)
        try:
            live = store.live()
        except Exception as exc:  # a report, not a crash: name what failed
            report["problems"].append(f"the learner cannot be rebuilt: {type(exc).__name__}: {exc}")
            return report
        states = live.states
        report["scene"] = live.scene.name
        report["objects"] = len(live.scene.objects)
        report["owners"] = list(live.scene.owners)
        report["answers_in_effect"] = sum(1 for s in states if s.status == IN_EFFECT)
        report["stale"] = sum(1 for s in states if s.status in (MOVED, AGED))
        report["left_out"] = list(live.problems)
        report["problems"].extend(live.problems)
    finally:
        store.close()
    report["healthy"] = not report["problems"]
    return report


def _check_snapshot(store: Store, events: Sequence[Event], report: dict[str, Any]) -> None:
    """``check_store``'s snapshot line, and its note or problem."""
    snap = store.read_snapshot()
    last = events[-1].seq if events else 0
    rebuilt = "the learner is rebuilt from the log"
    if snap is None:
        report["snapshot"] = "none"
    elif is_pickle(snap[4]):
        report["snapshot"] = f"old format (a pickle, never read; {rebuilt})"
        if snap[1] == snapshot_key(store):  # no earlier version wrote it under this key
            report["problems"].append(
                "the learner snapshot is a pickle (code, not data) that this actowl did not "
                f"write; it is never read, and {rebuilt}"
            )
        else:
            report["notes"].append(
                "the learner snapshot is a pickle from an earlier version; it is never read: "
                f"{rebuilt}, and the next command that writes replaces it"
            )
    elif snap[1] != snapshot_key(store):
        report["snapshot"] = "other code or settings (ignored; the learner is rebuilt)"
    elif hashlib.sha256(snap[4]).hexdigest() != snap[3]:
        report["snapshot"] = "damaged (ignored; the learner is rebuilt)"
        report["problems"].append("the learner snapshot is damaged; it is rebuilt")
    else:
        try:
            snapshot_learner(store, snap[4])
        except SnapshotError as exc:
            why = str(exc) if len(str(exc)) <= 160 else str(exc)[:159] + "…"
            report["snapshot"] = f"did not validate ({why}); rebuilt from the log"
            report["problems"].append(f"the learner snapshot did not validate ({why}); {rebuilt}")
            return
        report["snapshot"] = "current" if snap[0] == last else f"behind (event {snap[0]} of {last})"

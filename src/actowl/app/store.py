"""The persistent knowledge store: one SQLite file per household or laboratory.

A store holds

* the scene as first written, and its later edits (objects added, moved, removed) as events;
* the append-only log of every answer given (text, responder, what it was understood as, the
  confidence, the question it answered, the time), every skip and every undo;
* the configuration (particles, selector, the class priors of the pre-classification, the
  staleness rule) and the seed.

This module is the SQLite side of it: opening and creating files, the transactions and the
write lock, appending events (checked, applied and committed, all three or none) with their
idempotency keys, the learner snapshot's row, export and import. The rest is one module per
job, each importing only those before it:

* :mod:`actowl.app.errors` -- :class:`StoreError` and its kinds;
* :mod:`actowl.app.config` -- :class:`StoreConfig`, how the learner is built and answers go
  stale;
* :mod:`actowl.app.events` -- the log's event type (:class:`Event`, :class:`Append`, the kinds,
  the times);
* :mod:`actowl.app.edits` -- the one rule for what an edit does to the scene
  (:func:`~actowl.app.edits.apply_edit`), and the relations told;
* :mod:`actowl.app.validation` -- one validation for every event (:class:`LogCheck`,
  :func:`valid_log`);
* :mod:`actowl.app.staleness` -- which answers are still in effect (:func:`answer_states`,
  :class:`AnswerTracker`);
* :mod:`actowl.app.replay` -- the learner a log gives (:func:`rebuild_learner`,
  :func:`replay`);
* :mod:`actowl.app.snapshots` -- the learner snapshot's key, digest and learner;
* :mod:`actowl.app.live` -- :class:`LiveState`, the learner kept up to date one event at a
  time;
* :mod:`actowl.app.schema` -- the schema versions and :data:`MIGRATIONS`;
* :mod:`actowl.app.export` -- the export format and its strict parse;
* :mod:`actowl.app.health` -- ``actowl check`` (:func:`check_store`), built on this module
  (import it from there: this module does not import it back).

Every name those modules give the rest of actowl is importable from here too.

The learner's state is never stored as the truth: it is a pure function of scene + log + seed
+ configuration. The live learner is kept with its log position as a snapshot in the same
transaction as every :data:`SNAPSHOT_EVERY`-th event, and after each rebuild from the log; a
snapshot with another key, a damaged one, one that does not validate, or one that does not
match the log is ignored and the learner rebuilt (and a store that writes replaces it).

Rebuilds (:mod:`actowl.app.live`, "deferred"): an event that needs the learner rebuilt from
the log is applied with the stand-in learner and committed at once; then the rebuild runs.
By default it runs right after the commit, in the caller's thread, outside the transaction,
and the store claims it in the file meanwhile (``meta`` key ``rebuilding``: the seq, the
process and the store's token) so that a store rebuilding in the background in another
process (``actowl serve``) waits for its snapshot and adopts it instead of rebuilding too.
With a background worker attached (:func:`actowl.app.rebuild.open_background`, which
``actowl serve`` uses; :meth:`Store.attach_worker`) the rebuild runs in a worker thread while the store serves the provisional state: answers committed
meanwhile are committed at once, told to the stand-in, and marked as one batch *queued*
behind the rebuild (``batch``: the seq of the first, ``queued``: true; ended by any other
event), which the worker tells the rebuilt learner with one model update, as every later
replay of the log does, before it swaps it in. :meth:`Store.settle` waits for that.

Files that are not actowl stores, damaged files and read-only files are refused with one line
(:class:`StoreError`) before anything is written: a foreign SQLite file is only ever opened
read-only.

Durability: WAL journal, ``synchronous=FULL``, one ``BEGIN IMMEDIATE`` transaction per event.
A process killed at any moment loses no committed event and leaves a file that opens. A
second writer waits up to the store's busy timeout (:data:`BUSY_TIMEOUT_MS`; ``actowl serve``
:data:`SERVE_BUSY_TIMEOUT`) and then gets :class:`StoreBusy` ("in use"), never a corrupt file.
A transaction holds the lock for its event's check, one update and the inserts, never for a
rebuild from the log: an event that needs one is committed first and the learner rebuilt
after. A write the disk cannot take (it is full, a file-size limit, an I/O error) is rolled
back whole and raises :class:`StoreFull`; every event committed before it stays. A new store
(:meth:`Store.create`, :meth:`Store.import_data`, ``force`` included) is built whole in a file
beside its target and renamed over it only when complete and synced (:mod:`actowl.files`): a
failure leaves no file, or the old store as it was.
"""

from __future__ import annotations

import copy
import json
import os
import secrets
import socket
import sqlite3
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Protocol

from actowl import files
from actowl.app.config import (
    CONFIG_FIELDS,
    LEGACY_SETTINGS,
    MOVE_DISTANCE,
    StoreConfig,
    check_store_config,
)
from actowl.app.edits import apply_edits, logged_relations, with_logged_relations
from actowl.app.errors import (
    NO_ROOM,
    IdempotencyConflict,
    StoreBusy,
    StoreError,
    StoreFull,
    StoreUnavailable,
)
from actowl.app.events import (
    ANSWER,
    BATCHED,
    EFFECTS,
    EVENT_KINDS,
    MAX_TEXT,
    OBJECT_ADDED,
    OBJECT_MOVED,
    OBJECT_REMOVED,
    OWNER_CHANGED,
    PROFILE_SET,
    RELATION_SET,
    SEEN_USING,
    SKIP,
    UNDO,
    Append,
    Event,
    answer_event,
    format_time,
    parse_time,
    undoable,
    undone_seqs,
)
from actowl.app.export import (
    EVENT_FIELDS,
    EXPORT_FIELDS,
    EXPORT_FORMAT,
    KIND_FIELDS,
    MAX_EXPORT_STRING,
    check_batches,
    check_settings_data,
    check_strings,
    parse_export,
)
from actowl.app.live import LiveState
from actowl.app.replay import ownership_json, rebuild_learner, replay, replay_is_path_free
from actowl.app.schema import (
    MIGRATIONS,
    READABLE_SCHEMA,
    SCHEMA_VERSION,
    SQLITE_HEADER,
    STORE_TABLES,
    migrate,
)
from actowl.app.schema import rollback as _rollback
from actowl.app.snapshots import code_fingerprint, snapshot_key, snapshot_learner, snapshot_row
from actowl.app.staleness import (
    AGED,
    IN_EFFECT,
    MOVED,
    REMOVED,
    SUPERSEDED,
    UNDONE,
    AnswerState,
    AnswerTracker,
    answer_states,
    area_at,
    effective_answers,
    moved_since,
)
from actowl.app.validation import LogCheck, valid_log
from actowl.scenes.scene import Scene, SceneError, scene_from_data

__all__ = [
    "AGED", "ANSWER", "BATCHED", "BUSY_TIMEOUT_MS", "CONFIG_FIELDS", "EFFECTS", "EVENT_FIELDS",
    "EVENT_KINDS", "EXPORT_FIELDS", "EXPORT_FORMAT", "IN_EFFECT", "KIND_FIELDS", "LEGACY_SETTINGS",
    "MAX_EXPORT_STRING", "MAX_TEXT", "MIGRATIONS", "MOVED", "MOVE_DISTANCE", "NO_ROOM",
    "OBJECT_ADDED", "OBJECT_MOVED", "OBJECT_REMOVED", "OWNER_CHANGED", "READABLE_SCHEMA",
    "RELATION_SET", "REMOVED", "SCHEMA_VERSION", "SEEN_USING", "SKIP", "SNAPSHOT_EVERY",
    "SQLITE_HEADER", "STORE_TABLES", "SUPERSEDED", "UNDO", "UNDONE", "AnswerState",
    "AnswerTracker", "Append", "Event", "IdempotencyConflict", "LiveState", "LogCheck",
    "SceneError", "Store", "StoreBusy", "StoreConfig", "StoreError", "StoreFull",
    "StoreUnavailable", "answer_event", "answer_states", "apply_edits", "area_at",
    "build_store", "check_batches", "check_settings_data", "check_store_config",
    "check_strings", "code_fingerprint", "effective_answers", "format_time", "inspect_file",
    "logged_relations", "migrate", "moved_since", "ownership_json", "parse_export", "parse_time",
    "rebuild_learner", "replay", "replay_is_path_free", "snapshot_key", "snapshot_learner",
    "undoable", "undone_seqs", "valid_log", "with_logged_relations",
]  # fmt: skip

#: The learner snapshot is written with every this many events (and after each rebuild from
#: the log), so opening a store applies at most this many answers after it, one update each.
SNAPSHOT_EVERY = 25
#: How long a writer waits for another process's transaction (milliseconds).
BUSY_TIMEOUT_MS = 5000
#: How long ``actowl serve``'s writes wait for another process's transaction (seconds): a
#: request then gets 503 with ``Retry-After`` rather than waiting into its client's timeout.
SERVE_BUSY_TIMEOUT = 1.0
#: The ``meta`` key of a rebuild claimed by the store that will write its snapshot.
REBUILD_CLAIM = "rebuilding"


def _now() -> str:
    return format_time(datetime.now(UTC))


# ------------------------------------------------------------------------------------------
# Connections, SQLite's errors, files
# ------------------------------------------------------------------------------------------
def _connect(
    path: Path, *, readonly: bool = False, busy: float = BUSY_TIMEOUT_MS / 1000.0
) -> sqlite3.Connection:
    """A connection; read-only ones never write to the file (nor switch its journal).
    ``busy``: seconds a statement waits for another process's lock."""
    try:
        if readonly:
            db = sqlite3.connect(
                path.resolve().as_uri() + "?mode=ro",
                uri=True,
                timeout=busy,
                isolation_level=None,
                check_same_thread=False,
            )
            db.execute(f"PRAGMA busy_timeout = {round(busy * 1000)}")
            return db
        db = sqlite3.connect(
            str(path),
            timeout=busy,
            isolation_level=None,
            check_same_thread=False,
        )
        db.execute(f"PRAGMA busy_timeout = {round(busy * 1000)}")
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


def _db_error(path: Path, exc: sqlite3.Error, busy: float = BUSY_TIMEOUT_MS / 1000.0) -> StoreError:
    text = str(exc)
    if _no_room(exc):
        return StoreFull(
            f"{path}: cannot write: {NO_ROOM} ({text}); that write was not kept, everything "
            "before it is",
            text,
        )
    if "locked" in text or "busy" in text:
        return StoreBusy(
            f"{path} is in use by another process (waited {busy:g} s); "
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
class Worker(Protocol):
    """What a store asks of its background rebuild worker (:meth:`Store.attach_worker`)."""

    def kick(self) -> None:
        """A rebuild may be due: look."""

    def stop(self) -> None:
        """Stop working on this store."""


class Store:
    """An open store. Use :meth:`create` or :meth:`open`, and :meth:`close` (or ``with``).

    ``readonly`` stores (:meth:`open` with ``readonly=True``) read the file without ever
    writing to it; their write methods raise :class:`StoreUnavailable`. ``background`` and
    ``busy_timeout``: see :meth:`open`.

    Threads: the live state and every transaction are guarded by one lock of the store, held
    for an event's check, update and commit, never for a rebuild from the log.
    """

    def __init__(
        self,
        path: Path,
        db: sqlite3.Connection,
        *,
        readonly: bool = False,
        busy_timeout: float = BUSY_TIMEOUT_MS / 1000.0,
    ):
        self.path = path
        self._db = db
        self.readonly = readonly
        self.busy_timeout = float(busy_timeout)
        self._lock = threading.RLock()  # the live state and the transactions on _db
        self._settled = threading.Condition(self._lock)  # notified when a state is made whole
        self._token = secrets.token_hex(8)  # names this store's rebuild claims
        self._worker: Worker | None = None  # the background rebuild (attach_worker)
        self._closed = False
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
    def open(
        cls,
        path: str | Path,
        *,
        readonly: bool = False,
        busy_timeout: float | None = None,
    ) -> Store:
        """Open an existing store, migrating an older schema (never in ``readonly`` mode).

        The file is looked at read-only first: one that is not an actowl store, is damaged,
        or was written by a newer actowl is refused before anything is written to it. A
        read-only file is refused unless ``readonly``.

        ``busy_timeout``: seconds a
        write waits for another process's transaction before :class:`StoreBusy` (default
        :data:`BUSY_TIMEOUT_MS`).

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
        busy = BUSY_TIMEOUT_MS / 1000.0 if busy_timeout is None else float(busy_timeout)
        db = _connect(p, readonly=readonly, busy=busy)
        try:
            integrity = " ".join(str(db.execute("PRAGMA quick_check(1)").fetchone()[0]).split())
            if integrity.lower() != "ok":
                raise StoreUnavailable(
                    f"{p}: the store is damaged (integrity check: {integrity}); nothing was "
                    f"changed; actowl check --db {p} says more"
                )
            if not readonly:
                migrate(db)
            store = cls(p, db, readonly=readonly, busy_timeout=busy)
        except sqlite3.Error as exc:
            db.close()
            raise _db_error(p, exc) from None
        except BaseException:
            db.close()
            raise
        return store

    def attach_worker(self, worker: Worker) -> None:
        """Hand the rebuilds from the log to ``worker`` (a thread of its own, made on this
        store: :class:`actowl.app.rebuild.Rebuilder`): from now on an edit that rewrites the
        past is committed with the provisional state and the worker is kicked to make it whole
        (the module docstring). Refused on a read-only store, and once a worker is attached."""
        with self._lock:
            if self.readonly:
                raise StoreUnavailable(f"{self.path}: a read-only store does not rebuild")
            if self._worker is not None:
                raise StoreError(f"{self.path}: a background worker is already attached")
            self._worker = worker

    def close(self) -> None:
        """Close the file, first saving the live learner when it is ahead of the snapshot.

        A rebuild under way in the background is abandoned (a provisional learner is never
        saved: the next open catches up from the last snapshot)."""
        if self._worker is not None:
            self._worker.stop()
        with self._lock:
            if self._closed:
                return
            live = self._live
            if (
                live is not None
                and live.pending is None
                and not self.readonly
                and live.seq > self._snapshot_seq
            ):
                try:
                    with self._transaction():
                        self._write_snapshot(live)
                    self._snapshot_seq = live.seq
                except (StoreError, sqlite3.Error):
                    pass  # best effort: the next open rebuilds or catches up from an older one
            self._closed = True
            with self._reader_lock:
                if self._reader is not None and self._reader is not self._db:
                    self._reader.close()
            self._db.close()

    def _transaction(self) -> _transaction:
        return _transaction(self._db, self.path, self.busy_timeout)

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
            raise _db_error(self.path, exc, self.busy_timeout) from None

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

        An event that needs the learner rebuilt from the log is applied to the stand-in
        (:mod:`actowl.app.live`) and committed; the rebuild comes after the commit, here
        (the store claims it meanwhile) or, with ``background``, in the worker. Should the
        rebuild here fail, the event stays committed and the state provisional; the next
        write, or the next open, rebuilds.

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
        with self._lock:
            try:
                out = self._append_many(items, when, now, True, tried)
            except StoreFull:
                if not any(tried):  # it carried no snapshot: the events alone do not fit
                    raise
                out = self._append_many(items, when, now, False, tried)
            live = self._live
            if live is not None and live.pending is not None:
                if self._worker is not None:
                    self._worker.kick()
                else:  # rebuilt here and now, outside the transaction
                    self._rebuild_now(live, now)
        return out

    def _rebuild_now(self, live: LiveState, now: datetime | None) -> None:
        """Make the provisional ``live`` whole by rebuilding it from the log in this thread;
        then save the snapshot and drop this store's claim (both best effort)."""
        built = LiveState.build(self, list(live.events), now)
        whole = live.settled(built)
        assert whole is not None  # the same log, the same clock
        self._install(whole)

    def _install(self, whole: LiveState) -> None:
        """Serve ``whole`` (a state made whole, of the log as far as the live state has
        read it) and save it as the snapshot, dropping this store's rebuild claim."""
        with self._lock:
            self._live = whole
            self._settled.notify_all()
            if self.readonly or self._closed:
                return
            try:
                with self._transaction():
                    self._write_snapshot(whole)
                    self._db.execute(
                        "DELETE FROM meta WHERE key = ? AND value LIKE ?",
                        (REBUILD_CLAIM, f'%"token": "{self._token}"%'),
                    )
                self._snapshot_seq = whole.seq
            except (StoreError, sqlite3.Error):
                pass  # best effort: the next open rebuilds, or catches up from an older one

    def settle(self, timeout: float | None = None) -> bool:
        """Wait until the live state is whole (no rebuild pending); True when it is.

        Only a store rebuilding in the background (:meth:`open`) ever waits."""
        deadline = None if timeout is None else time.monotonic() + timeout
        with self._settled:
            while self._live is not None and self._live.pending is not None:
                if self._closed or self._worker is None:
                    return False
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    return False
                self._settled.wait(left)
        return True

    def latest(self) -> LiveState | None:
        """The live state as applied now, without reading the file (None before the first
        :meth:`live`): a state served earlier that is not this one has been replaced (by a
        write, or by a rebuild made whole in the background)."""
        return self._live

    def rebuild_claim(self) -> dict[str, Any] | None:
        """The rebuild a store has claimed in the file (``seq``, ``pid``, ``host``,
        ``token``), or None."""
        row = self._read("SELECT value FROM meta WHERE key = ?", (REBUILD_CLAIM,))
        if not row:
            return None
        try:
            claim = json.loads(row[0][0])
        except (TypeError, ValueError):
            return None
        return claim if isinstance(claim, dict) else None

    def append_all(self, items: Sequence[Append]) -> list[Event]:
        """Check, apply and commit several events of any kinds in one transaction, all or
        none (an observation run, ``actowl observe``); return them.

        Each is checked after the ones before it (:class:`LogCheck`) and the live learner
        moves on once for all of them (an edit among them rebuilds it once). No batch mark:
        every replay applies them one after the other, which gives the same learner.

        Raises
        ------
        SceneError
            For the first event the rules refuse (nothing is committed).
        StoreError
            When they cannot be committed (nothing is).
        """
        if self.readonly:
            raise StoreUnavailable(f"{self.path}: opened read-only; nothing was changed")
        for it in items:
            if it.kind not in EVENT_KINDS:
                raise ValueError(f"unknown event kind {it.kind!r}")
            if it.idempotency is not None:
                raise ValueError("append_all takes no idempotency keys")
        if not items:
            return []
        when, now = _now(), self._clock()
        tried: list[bool] = []
        try:
            results = self._append_many(items, when, now, True, tried, whole=True)
        except StoreFull:
            if not any(tried):
                raise
            results = self._append_many(items, when, now, False, tried, whole=True)
        return [r for r in results if isinstance(r, Event)]

    def _append_many(
        self,
        items: Sequence[Append],
        when: str,
        now: datetime | None,
        snapshots: bool,
        tried: list[bool],
        *,
        whole: bool = False,
    ) -> list[Event | Exception]:
        """:meth:`append_many`'s one transaction; ``snapshots`` False leaves the snapshot
        out; whether it was in is appended to ``tried``. ``whole``: the first event
        refused raises (nothing is committed) and no batch mark is made
        (:meth:`append_all`)."""
        results: list[Event | Exception | int | None] = [None] * len(items)
        with self._transaction():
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
                    if whole:
                        raise SceneError([f"event {i + 1} ({it.kind}): {why}"])
                    results[i] = SceneError([why])
                    continue
                check.apply(event)
                accepted.append((i, event))
                if it.idempotency is not None:
                    taken[it.idempotency[0]] = (i, it.idempotency[1])
            if (
                not whole
                and live.pending is not None
                and accepted
                and accepted[0][1].kind == ANSWER
            ):
                mark = _queued_mark(live)
                first_seq = accepted[0][1].seq if mark is None else mark
                accepted = [(i, replace(e, data={**e.data, "batch": first_seq, "queued": True}))
                            for i, e in accepted]  # fmt: skip
            elif len(accepted) > 1 and not whole:
                first_seq = accepted[0][1].seq
                accepted = [(i, replace(e, data={**e.data, "batch": first_seq}))
                            for i, e in accepted]  # fmt: skip
            events = [e for _, e in accepted]
            new = live.advance(events, self, now, strict=True, defer=True) if events else live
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
                    and new.pending is None
                    and (
                        new.rebuilds > live.rebuilds
                        or new.seq - self._snapshot_seq >= SNAPSHOT_EVERY
                    )
                )
                tried.append(snapshot)
                if snapshot:
                    self._write_snapshot(new)
                if new.pending is not None and self._worker is None:
                    self._claim(new.pending)
            except sqlite3.Error as exc:
                raise _db_error(self.path, exc, self.busy_timeout) from None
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

    def _claim(self, seq: int) -> None:
        """Claim the rebuild up to ``seq`` (in the transaction that commits its event): a
        store rebuilding in the background elsewhere waits for this one's snapshot."""
        claim = {"seq": seq, "pid": os.getpid(), "host": socket.gethostname(),
                 "token": self._token}  # fmt: skip
        self._db.execute(
            "INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)",
            (REBUILD_CLAIM, json.dumps(claim)),
        )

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

    def record_profile(
        self,
        who: str,
        fields: Mapping[str, Any],
        backend: Any = None,
        *,
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Log ``who``'s profile as a statement updated it ("Taro is a student"), with the
        owner prior of every profile then known (``backend``'s, else the rules'), so that a
        rebuild never asks a backend again.

        Raises
        ------
        SceneError
            When ``who`` is not an owner or the fields are no valid profile.
        """
        from actowl.app.edits import with_logged_profiles
        from actowl.language.profiles import prior_of, with_profile

        scene = self.scene()
        if who not in scene.owners:
            raise SceneError([f"profile: {who!r} is not in owners"])
        told, _ = with_logged_profiles(scene, self.events())
        try:
            after = with_profile(told, who, fields)
        except ValueError as exc:
            raise SceneError([f"profile: {str(exc).splitlines()[0]}"]) from None
        prior = prior_of(backend, after)
        data = {"who": who, "profile": after.profiles[who].model_dump(), "prior": prior}
        return self.append(PROFILE_SET, None, data, seen_at)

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
        with self._lock, self._transaction():
            try:
                self._db.execute(
                    "UPDATE meta SET value = ? WHERE key = 'config'",
                    (json.dumps(config.to_json(), ensure_ascii=False),),
                )
            except sqlite3.Error as exc:
                raise _db_error(self.path, exc, self.busy_timeout) from None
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
        A store rebuilding in the background may return a provisional state
        (:attr:`LiveState.pending`), whose rebuild is then under way.
        """
        when = self._now(now) if now is not None else self._clock()
        defer = self._worker is not None
        with self._lock:
            live = self._live
            if live is None:
                live = self._live = LiveState.load(self, when, defer=defer)
                if live.source != "snapshot" and self.read_snapshot_seq() is not None:
                    self._snapshot_seq = -1  # a snapshot not used: replaced at the next write
            else:
                live = self._live = self._advance(live, when, defer)
        if live.pending is not None and self._worker is not None:
            self._worker.kick()
        return live

    def _advance(self, live: LiveState, now: datetime | None, defer: bool) -> LiveState:
        last = self.last_seq()
        if last != live.seq:
            return live.advance(self.events(live.seq), self, now, defer=defer)
        return live.at(self, now, defer=defer)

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
        if "snapshot" not in self._tables() or live.pending is not None:
            return  # a provisional learner is never saved
        last = live.events[-1] if live.events else None
        if self._worker is None and last is not None and last.data.get("queued") is True:
            # a batch another store queues behind its rebuild may go on: a snapshot here
            # would be of no use to it (it adopts one the batch does not go on across) and
            # would replace the one it waits for
            return
        row = snapshot_row(self, live.seq, live.states, live.learner)
        if row is None:  # a learner the format cannot hold is rebuilt next time
            self._db.execute("DELETE FROM snapshot")
            return
        self._db.execute(
            "INSERT OR REPLACE INTO snapshot (id, seq, key, states, digest, data)"
            " VALUES (1, ?, ?, ?, ?, ?)",
            row,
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
            with self._lock:
                live = self.live()
                if live.pending is not None:
                    return False
                with self._transaction():
                    self._write_snapshot(live)
                self._snapshot_seq = live.seq
        except (StoreError, sqlite3.Error):
            return False
        return True

    # -- export / import ---------------------------------------------------------------
    def export(self) -> dict[str, Any]:
        """The whole store as plain data (scene, configuration, seed and the full log), and
        ``map``: the semantic-map layer a planner reads (every object's id, class, map pose,
        last-seen time and owner distribution, :func:`map_json`; an import ignores it: it
        follows from the rest)."""
        return {
            "format": EXPORT_FORMAT,
            "schema_version": SCHEMA_VERSION,
            "created": self.created,
            "scene": self.base_scene.to_dict(),
            "config": self.config.to_json(),
            "seed": self.seed,
            "events": [e.to_json() for e in self.events()],
            "map": map_json(self.live()),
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


# ------------------------------------------------------------------------------------------
# Making a store whole or not at all
# ------------------------------------------------------------------------------------------
def map_json(live: LiveState) -> list[dict[str, Any]]:
    """The semantic-map layer of a state: per object its id, class, map pose, last-seen
    time and place (:func:`~actowl.app.status.map_layer`), owner and probabilities."""
    from actowl.app.events import last_seen
    from actowl.app.status import map_layer

    layer = map_layer(live.scene, last_seen(live.kept))
    return [{"id": row["id"], **layer[row["id"]], "owner": row["owner"],
             "probabilities": row["probabilities"]}
            for row in ownership_json(live.learner)["objects"]]  # fmt: skip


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


# ------------------------------------------------------------------------------------------
# One transaction
# ------------------------------------------------------------------------------------------
class _transaction:
    """``BEGIN IMMEDIATE`` … ``COMMIT``; a lock held longer than ``busy`` seconds becomes
    :class:`StoreBusy`, a failed statement or COMMIT is rolled back and becomes a
    :class:`StoreError` naming it (:class:`StoreFull` when the disk cannot take it)."""

    def __init__(self, db: sqlite3.Connection, path: Path, busy: float = BUSY_TIMEOUT_MS / 1000.0):
        self.db, self.path, self.busy = db, path, busy

    def __enter__(self) -> None:
        deadline = time.monotonic() + self.busy
        while True:
            try:
                self.db.execute("BEGIN IMMEDIATE")
                return
            except sqlite3.OperationalError as exc:
                if time.monotonic() > deadline or "locked" not in str(exc):
                    raise _db_error(self.path, exc, self.busy) from None
                time.sleep(0.05)

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if exc_type is None:
            try:
                self.db.execute("COMMIT")
            except sqlite3.Error as err:
                _rollback(self.db)
                raise _db_error(self.path, err, self.busy) from None
        else:
            _rollback(self.db)
            if isinstance(exc, sqlite3.Error):  # a statement of the block: say what it means
                raise _db_error(self.path, exc, self.busy) from None


def _queued_mark(live: LiveState) -> int | None:
    """The batch mark of the answers queued behind ``live``'s rebuild that the next answers
    join (the last event is one of them, committed since the rebuild was last due), or None:
    they start a new one, marked with the seq of their first."""
    last = live.events[-1] if live.events else None
    if (
        last is not None
        and live.pending is not None
        and last.seq > live.pending
        and last.kind == ANSWER
        and last.data.get("queued") is True
        and isinstance(last.data.get("batch"), int)
    ):
        return int(last.data["batch"])
    return None

"""The store file's schema: its versions, and the migrations that bring a file to the newest.

Schema versions live in ``PRAGMA user_version``; :data:`MIGRATIONS` maps each version to the
function that brings a file from it to the next, starting from an empty file (version 0), and
:func:`migrate` runs them, one transaction each. The export (:mod:`actowl.app.export`) carries
the same version.
"""

from __future__ import annotations

import sqlite3
from collections.abc import Callable

from actowl.app.errors import StoreError

#: The schema version this code writes (2: events have ``seen_at``; ``owner_changed``;
#: 3: the learner snapshot and the idempotency keys; 4: answers may carry a ``batch`` mark).
SCHEMA_VERSION = 4
#: The oldest schema a read-only command reads without upgrading the file (every one: a
#: version-1 file's events are read with their commit time as ``seen_at``, as the upgrade
#: would give them).
READABLE_SCHEMA = 1
#: The first bytes of every SQLite file.
SQLITE_HEADER = b"SQLite format 3\x00"
#: The tables every actowl store has (whatever its version).
STORE_TABLES = ("meta", "events")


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
            rollback(db)
            raise
        version += 1
    return start


def rollback(db: sqlite3.Connection) -> None:
    """Roll back the transaction under way, if any: after a failed COMMIT (the disk full, an
    I/O error) SQLite has often rolled it back itself, and a second ROLLBACK would fail with
    "no transaction is active", hiding the cause."""
    if db.in_transaction:
        try:
            db.execute("ROLLBACK")
        except sqlite3.Error:
            pass  # SQLite rolls back what is left when the connection closes

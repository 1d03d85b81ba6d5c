"""The health of a store file (``actowl check``): what it holds and whether it is sound.

:func:`check_store` reads a file without ever writing to it: SQLite's integrity check, the
schema version, whether it can be written, the events per kind, the answers in effect and the
stale ones, the events the replay leaves out (and why), and the state of the learner snapshot
(:mod:`actowl.app.snapshots`).
"""

from __future__ import annotations

import sqlite3
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from actowl.app.errors import StoreError
from actowl.app.events import Event
from actowl.app.schema import READABLE_SCHEMA, SCHEMA_VERSION
from actowl.app.snapshots import digest, snapshot_key, snapshot_learner
from actowl.app.staleness import AGED, IN_EFFECT, MOVED
from actowl.app.store import Store, _connect, _writable, inspect_file
from actowl.engine.snapshot import SnapshotError, is_pickle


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
    elif digest(snap[4]) != snap[3]:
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

"""The learner snapshot of a store: its key, its digest, its row, and its learner read back.

An open store keeps its live learner with its log position as a snapshot, so that opening it
applies only the events after that position. The snapshot is data, never code
(:mod:`actowl.engine.snapshot`: numeric arrays and JSON of one schema; a store file is copied,
mailed and attached to bug reports): the pickles earlier versions wrote are never read. It is
used only under its key, a hash of the code, the configuration, the seed and the scene
(:func:`snapshot_key`), with its digest matching (:func:`digest`) and its learner validating
(:func:`snapshot_learner`); the SQL that writes and reads the row is the store's
(:class:`~actowl.app.store.Store`).
"""

from __future__ import annotations

import hashlib
import json
import platform
from collections.abc import Iterable
from functools import cache
from pathlib import Path
from typing import Any, Protocol

from actowl.app.config import StoreConfig
from actowl.app.staleness import AnswerState
from actowl.engine.learner import Learner
from actowl.engine.snapshot import SnapshotError, dump_learner, load_learner
from actowl.scenes.scene import Scene

#: The layers whose code defines the learner's state (their source is part of the key).
_STATE_LAYERS = ("scenes", "core", "policies", "engine")
#: The modules of the store whose code defines the learner of a log (part of the key too).
_STATE_MODULES = (
    "config.py", "events.py", "edits.py", "validation.py", "staleness.py", "replay.py",
    "snapshots.py", "live.py", "store.py",
)  # fmt: skip


class Keyed(Protocol):
    """What a snapshot's key is made of: a store's scene, configuration and seed."""

    @property
    def base_scene(self) -> Scene: ...

    @property
    def config(self) -> StoreConfig: ...

    @property
    def seed(self) -> int: ...


@cache
def code_fingerprint() -> str:
    """A hash of the source of every module the learner's state depends on."""
    import numpy

    here = Path(__file__).resolve().parent
    root = here.parent
    h = hashlib.sha256()
    for layer in _STATE_LAYERS:
        for f in sorted((root / layer).glob("*.py")):
            h.update(f.name.encode())
            h.update(f.read_bytes())
    for name in _STATE_MODULES:
        h.update((here / name).read_bytes())
    h.update(f"{platform.python_version()} numpy {numpy.__version__}".encode())
    return h.hexdigest()


def snapshot_key(store: Keyed) -> str:
    """The key a snapshot of ``store`` must carry: code, configuration, seed and scene."""
    h = hashlib.sha256(code_fingerprint().encode())
    h.update(json.dumps(store.config.to_json(), sort_keys=True).encode())
    h.update(str(store.seed).encode())
    h.update(json.dumps(store.base_scene.to_dict(), sort_keys=True).encode())
    return h.hexdigest()


def digest(data: bytes) -> str:
    """The digest a snapshot's data is stored with (SHA-256, hex)."""
    return hashlib.sha256(data).hexdigest()


def states_signature(states: Iterable[AnswerState]) -> str:
    """The answers' statuses as text, the part of a snapshot checked against the log."""
    return json.dumps([[s.seq, s.status] for s in states])


def snapshot_row(
    store: Keyed, seq: int, states: Iterable[AnswerState], learner: Any
) -> tuple[int, str, str, str, bytes] | None:
    """(seq, key, states signature, digest, data) of the snapshot of ``learner`` at log
    position ``seq``; None for a learner the format cannot hold (it is rebuilt next time)."""
    try:
        data = dump_learner(learner)
    except Exception:  # SnapshotError, or whatever a learner the format cannot hold raises
        return None
    return seq, snapshot_key(store), states_signature(states), digest(data), data


def snapshot_learner(store: Keyed, data: bytes) -> Learner:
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

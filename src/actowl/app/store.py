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

The learner's state is never stored as the truth: :meth:`Store.learner` rebuilds it
deterministically from scene + log + seed (a :class:`~actowl.engine.learner.Learner` with the same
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
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.scenes.scene import SHARED, Scene, SceneError, scene_from_data

#: The schema version this code writes (2: events have ``seen_at``; ``owner_changed``).
SCHEMA_VERSION = 2
#: Export format name and version (``actowl export``).
EXPORT_FORMAT = "actowl-store"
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


#: version -> function bringing a file from that version to version + 1 (inside a transaction).
MIGRATIONS: dict[int, Callable[[sqlite3.Connection], None]] = {
    0: _migrate_0_to_1,
    1: _migrate_1_to_2,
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
            db.execute("ROLLBACK")
            raise
        version += 1
    return start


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
                "SELECT seq, kind, object_id, data, time, seen_at FROM events WHERE seq > ?"
                " ORDER BY seq",
                (after,),
            ).fetchall()
        except sqlite3.DatabaseError as exc:
            raise _db_error(self.path, exc) from None
        return [Event(int(s), k, o, json.loads(d), t, a or t) for s, k, o, d, t, a in rows]

    def last_seq(self) -> int:
        row = self._db.execute("SELECT MAX(seq) FROM events").fetchone()
        return int(row[0] or 0)

    def append(
        self,
        kind: str,
        object_id: str | None,
        data: Mapping[str, Any],
        seen_at: str | datetime | None = None,
    ) -> Event:
        """Append one event in its own transaction (committed when this returns).

        ``seen_at`` is when it happened (default: now, the commit time).
        """
        if kind not in EVENT_KINDS:
            raise ValueError(f"unknown event kind {kind!r}")
        when = _now()
        seen = when if seen_at is None else format_time(parse_time(seen_at))
        payload = json.dumps(dict(data), ensure_ascii=False)
        with _transaction(self._db, self.path):
            cur = self._db.execute(
                "INSERT INTO events (kind, object_id, data, time, seen_at) VALUES (?, ?, ?, ?, ?)",
                (kind, object_id, payload, when, seen),
            )
            seq = int(cur.lastrowid or 0)
        return Event(seq, kind, object_id, json.loads(payload), when, seen)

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
            seen_at,
        )

    def record_skip(
        self, object_id: str, question: str = "", seen_at: str | datetime | None = None
    ) -> Event:
        self.scene().index_of(object_id)
        return self.append(SKIP, object_id, {"question": question}, seen_at)

    def record_undo(self) -> Event | None:
        """Undo the last answer, skip or owner change not undone yet; None when there is none."""
        target = undoable(self.events())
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
        scene = self.scene()
        if data.get("id") in scene.object_ids:
            raise SceneError([f"objects[{data.get('id')}].id: duplicate id {data.get('id')!r}"])
        scene_from_data({**scene.to_dict(), "objects": [*scene.to_dict()["objects"], data]})
        payload: dict[str, Any] = {"object": data}
        if p_owned is not None and str(data.get("class")) not in self.config.priors:
            if not 0.0 <= float(p_owned) <= 1.0:
                raise StoreError("p_owned must be in [0, 1]")
            payload["p_owned"] = round(float(p_owned), 6)
        return self.append(OBJECT_ADDED, str(data["id"]), payload, seen_at)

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
        """
        scene = self.scene()
        scene.index_of(object_id)
        apply_edits(scene, [Event(0, OBJECT_MOVED, object_id, {"x": x, "y": y, "area": area}, "")])
        data = {"x": float(x), "y": float(y), "area": area}
        return self.append(OBJECT_MOVED, object_id, data, seen_at)

    def remove_object(self, object_id: str, *, seen_at: str | datetime | None = None) -> Event:
        """Log that an object is gone: it leaves the scene, the questions and resolve."""
        scene = self.scene()
        scene.index_of(object_id)
        if len(scene.objects) == 1:
            raise SceneError(["objects: must list at least one object"])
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
        scene = self.scene()
        scene.index_of(object_id)
        if user not in scene.owners:
            raise SceneError([f"seen: {user!r} is not in owners"])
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

        scene = self.scene()
        scene.index_of(object_id)
        word = normalise_owner(scene, owner)
        if responder is not None and responder not in scene.owners:
            raise SceneError([f"responder: {responder!r} is not in owners"])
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
        changes: dict[str, Any] = {}
        if forget_moved is not None:
            changes["forget_moved"] = bool(forget_moved)
        if move_distance is not None:
            changes["move_distance"] = float(move_distance)
        if max_age_days != "keep":
            changes["max_age_days"] = None if max_age_days is None else float(max_age_days)
        config = replace(self.config, **changes)
        with _transaction(self._db, self.path):
            self._db.execute(
                "UPDATE meta SET value = ? WHERE key = 'config'",
                (json.dumps(config.to_json(), ensure_ascii=False),),
            )
        self.config = config
        return config

    def scene(self, events: Iterable[Event] | None = None) -> Scene:
        """The current scene: the stored scene with every logged edit applied."""
        evs = self.events() if events is None else events
        return apply_edits(self.base_scene, evs)

    # -- the learner -------------------------------------------------------------------
    def learner(self, events: list[Event] | None = None, now: str | datetime | None = None) -> Any:
        """Rebuild the learner from scene + log + seed (deterministic).

        ``now`` (default: the clock) matters only with an age limit (``max_age_days``).
        """
        evs = self.events() if events is None else events
        return rebuild_learner(self.base_scene, self.config, self.seed, evs, now=self._now(now))

    def answer_states(
        self, events: list[Event] | None = None, now: str | datetime | None = None
    ) -> list[AnswerState]:
        """What happened to every answer of the log (:func:`answer_states`)."""
        evs = self.events() if events is None else events
        return answer_states(self.base_scene, evs, self.config, self._now(now))

    def _now(self, now: str | datetime | None) -> datetime | None:
        if self.config.max_age_days is None:
            return None
        return datetime.now(UTC) if now is None else parse_time(now)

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
        events: list[tuple[int, str, str | None, str, str, str]] = []
        last = 0
        for j, item in enumerate(data["events"]):
            if not isinstance(item, Mapping) or item.get("kind") not in EVENT_KINDS:
                raise StoreError(f"store export: events[{j}]: not an event")
            seq = int(item.get("seq", last + 1))
            if seq <= last:
                raise StoreError(f"store export: events[{j}]: seq must increase")
            last = seq
            skip = ("seq", "kind", "object", "time", "seen_at")
            rest = {k: v for k, v in item.items() if k not in skip}
            object_id = item.get("object")
            if item["kind"] == OBJECT_ADDED:
                fields = rest.pop("fields", object_id)  # older exports: the dict as "object"
                if not isinstance(fields, Mapping) or "id" not in fields:
                    raise StoreError(f"store export: events[{j}]: the added object is missing")
                rest["object"], object_id = dict(fields), str(fields["id"])
            when = str(item.get("time", ""))
            seen = item.get("seen_at") or when
            if seen:
                parse_time(str(seen))
            events.append(
                (
                    seq,
                    str(item["kind"]),
                    object_id,
                    json.dumps(rest, ensure_ascii=False),
                    when,
                    seen,
                )
            )
        config = StoreConfig.from_json(data["config"])
        store = cls.create(path, scene, config, int(data["seed"]), force=force)
        with _transaction(store._db, store.path):
            store._db.executemany(
                "INSERT INTO events (seq, kind, object_id, data, time, seen_at)"
                " VALUES (?, ?, ?, ?, ?, ?)",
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
def logged_relations(scene: Scene, events: Iterable[Event]) -> dict[str, dict[str, str]]:
    """The scene's ``relations`` with every logged :data:`RELATION_SET` added (later wins)."""
    out = {who: dict(rel) for who, rel in scene.relations.items()}
    for e in events:
        if e.kind == RELATION_SET:
            out.setdefault(str(e.data["who"]), {})[str(e.data["relation"])] = str(e.data["owner"])
    return out


def undone_seqs(events: Iterable[Event]) -> set[int]:
    return {int(e.data["undoes"]) for e in events if e.kind == UNDO}


def undoable(events: list[Event]) -> Event | None:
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
    """

    seq: int
    object_id: str
    word: str | None
    responder: str | None
    status: str
    replace_old: bool = False
    seen_at: str = ""
    why: str = ""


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
    cfg = config or StoreConfig()
    evs = list(events)
    undone = undone_seqs(evs)
    where: dict[str, tuple[float, float, str | None]] = {
        o.id: (o.x, o.y, area_at(scene, o.x, o.y, o.area)) for o in scene.objects
    }
    states: list[AnswerState] = []
    live: dict[str, list[int]] = {}  # object -> indexes into states still in effect
    anchor: dict[str, tuple[float, float, str | None]] = {}  # where it was when last answered

    def close(oid: str, status: str, why: str = "") -> None:
        for j in live.pop(oid, []):
            states[j] = replace(states[j], status=status, why=why)
        anchor.pop(oid, None)

    for e in evs:
        oid = e.object_id
        if _answer_like(e) and oid is not None:
            if e.kind == OWNER_CHANGED:
                word: str | None = str(e.data["owner"])
            elif e.kind == SKIP or e.data.get("effect") == "skip":
                word = None
            else:
                word = str(e.data["owner"])
            state = AnswerState(
                e.seq,
                oid,
                word,
                e.data.get("responder"),
                IN_EFFECT,
                replace_old=e.kind == OWNER_CHANGED,
                seen_at=e.seen,
            )
            if e.seq in undone:
                states.append(replace(state, status=UNDONE))
                continue
            if oid not in where:
                states.append(replace(state, status=REMOVED))
                continue
            if e.kind == OWNER_CHANGED:
                close(oid, SUPERSEDED)
            states.append(state)
            live.setdefault(oid, []).append(len(states) - 1)
            anchor[oid] = where[oid]
        elif e.kind == OBJECT_ADDED and oid is not None:
            o = e.data["object"]
            x, y = float(o["x"]), float(o["y"])
            where[oid] = (x, y, area_at(scene, x, y, o.get("area")))
        elif e.kind == OBJECT_MOVED and oid in where:
            x, y = float(e.data["x"]), float(e.data["y"])
            where[oid] = (x, y, area_at(scene, x, y, e.data.get("area")))
            if cfg.forget_moved and oid in anchor:
                why = moved_since(anchor[oid], where[oid], cfg.move_distance)
                if why:
                    close(oid, MOVED, why)
        elif e.kind == OBJECT_REMOVED and oid in where:
            close(oid, REMOVED)
            del where[oid]
    if cfg.max_age_days is not None and now is not None:
        limit = timedelta(days=cfg.max_age_days)
        for js in live.values():
            for j in js:
                age = now - parse_time(states[j].seen_at)
                if age > limit:
                    states[j] = replace(states[j], status=AGED, why=f"{age.days} days")
    return states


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
) -> Any:
    """A :class:`~actowl.engine.learner.Learner` in the state the log describes.

    Same seed and configuration, the pre-classification with the stored priors (and those
    recorded with added objects), then ``tell``/``skip`` for every answer still in effect
    (:func:`answer_states`), in log order; an owner change is told with ``replace_old``.
    Stale answers are simply not replayed, which is what ``Learner.forget`` would leave.
    """
    current = apply_edits(scene, events)
    learner = Learner(current, config.settings, seed)
    if config.preclassify:
        priors = dict(config.priors)
        for e in events:
            if e.kind == OBJECT_ADDED and "p_owned" in e.data:
                priors.setdefault(str(e.data["object"].get("class")), float(e.data["p_owned"]))
        learner.preclassify(priors)
    for s in answer_states(scene, events, config, now):
        if s.status != IN_EFFECT:
            continue
        if s.word is None:
            learner.skip(s.object_id)
        else:
            learner.tell(s.object_id, s.word, s.responder, replace_old=s.replace_old)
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

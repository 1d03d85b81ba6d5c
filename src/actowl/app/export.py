"""The export format of a store (``actowl export``/``import``): its fields and its strict parse.

An export is the whole store as plain data: the scene, the configuration, the seed and the
full log (:meth:`~actowl.app.store.Store.export`). An import takes only what an export can
hold (:func:`parse_export`): no field an export does not write, no string longer than
:data:`MAX_EXPORT_STRING`, every event valid as it was when first written
(:class:`~actowl.app.validation.LogCheck`) and batch marks as they were committed
(:func:`check_batches`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from actowl.app.config import CONFIG_FIELDS, StoreConfig, check_store_config
from actowl.app.errors import StoreError
from actowl.app.events import ANSWER, EVENT_KINDS, MAX_TEXT, OBJECT_ADDED, Event, parse_time
from actowl.app.schema import SCHEMA_VERSION
from actowl.app.validation import LogCheck
from actowl.scenes.scene import Scene, SceneError, scene_from_data

#: Export format name and version (``actowl export``).
EXPORT_FORMAT = "actowl-store"
#: The longest string an import takes anywhere in an export (a name, a class, a time, a
#: setting, a key; an event's texts keep :data:`MAX_TEXT`).
MAX_EXPORT_STRING = MAX_TEXT
#: The fields of an export (``actowl export``); an import refuses any other, naming it.
EXPORT_FIELDS = ("format", "schema_version", "created", "scene", "config", "seed", "events",
                 "map")  # fmt: skip
#: Fields of an export that follow from the others (an import does not read them).
DERIVED_FIELDS = ("map",)
#: The fields every exported event has, and those of each kind (an import refuses others).
EVENT_FIELDS = ("seq", "kind", "object", "time", "seen_at")
KIND_FIELDS: dict[str, tuple[str, ...]] = {
    "answer": ("text", "responder", "owner", "confidence", "effect", "question", "reason",
               "batch", "queued"),
    "skip": ("question",),
    "undo": ("undoes",),
    "object_added": ("fields", "p_owned", "source"),
    "object_moved": ("x", "y", "area", "source"),
    "object_removed": (),
    "owner_changed": ("owner", "responder", "text"),
    "seen_using": ("user", "source"),
    "relation_set": ("who", "relation", "owner"),
    "profile_set": ("who", "profile", "prior"),
    "object_seen": ("x", "y", "source"),
}  # fmt: skip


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


def _queued_batch(events: Sequence[Event], j: int) -> int:
    """Check the queued batch that starts at ``events[j]``; the index after it."""
    mark = events[j].data["batch"]
    k = j + 1
    while k < len(events) and events[k].kind == ANSWER and events[k].data.get("batch") == mark:
        if events[k].data.get("queued") is not True or events[k].seq != events[k - 1].seq + 1:
            raise StoreError(
                f"store export: events[{k}]: queued batch {mark} joins answers that are not "
                "its own (not queued, or not next in the log)"
            )
        k += 1
    return k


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

    A *queued* batch (every answer also marked ``queued``) is the answers committed while the
    learner was being rebuilt in the background: consecutive seqs, each marked with the seq
    of the first, committed in one or more transactions (their times may differ), possibly
    one answer. When the rebuild ended is not in the log, so an answer after the last one
    may be unmarked.

    Raises
    ------
    StoreError
        Naming the event (``store export: events[3]: ...``).
    """
    j = 0
    while j < len(events):
        first = events[j]
        mark = first.data.get("batch") if first.kind == ANSWER else None
        if (
            first.kind == ANSWER
            and "queued" in first.data
            and (first.data["queued"] is not True or mark is None)
        ):
            raise StoreError(f"store export: events[{j}]: 'queued' must be true, with 'batch'")
        if mark is None:
            j += 1
            continue
        where = f"store export: events[{j}]"
        if mark != first.seq:
            raise StoreError(f"{where}: 'batch' {mark} is not the seq of its batch's first answer")
        if first.data.get("queued") is True:
            j = _queued_batch(events, j)
            continue
        k = j + 1
        while k < len(events) and events[k].kind == ANSWER and events[k].data.get("batch") == mark:
            if (
                events[k].seq != events[k - 1].seq + 1
                or events[k].time != first.time
                or "queued" in events[k].data
            ):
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

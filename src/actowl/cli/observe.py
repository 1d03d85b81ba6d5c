"""``actowl observe``: a robot's detections (a ROS 2 bag or JSON lines) applied to a store."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import typer

from actowl.cli.common import UsageProblem, out, print_json


def _mapping(path: str, option: str, limit: int = 100_000) -> dict[str, str]:
    """A YAML/JSON file mapping names to names (a label map, person ids to owners)."""
    import yaml

    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageProblem(f"{option} {path}: cannot be read ({exc})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise UsageProblem(f"{option} {path}: not YAML or JSON{where}") from None
    if not isinstance(data, dict) or len(data) > limit:
        raise UsageProblem(f"{option} {path}: must be a mapping of at most {limit} names")
    outmap = {}
    for key, value in data.items():
        if not isinstance(value, str | int) or isinstance(value, bool) or not str(value).strip():
            raise UsageProblem(f"{option} {path}: {key!r} must map to a name, not {value!r}")
        outmap[str(key)] = str(value).strip()
    return outmap


def register(app: typer.Typer) -> None:
    from actowl.cli.store import _errors, open_store

    @app.command()
    @_errors
    def observe(
        source: str = typer.Argument(
            ..., help="A ROS 2 bag (folder, .mcap or .db3) or a JSON-lines file ('-': stdin)."
        ),
        db: str = typer.Option(..., "--db", help="The store (SQLite file)."),
        scene: str | None = typer.Option(
            None, "--scene", help="Scene file or bundled scene: starts the store when --db is new."
        ),
        topic: str | None = typer.Option(
            None, "--topic", help="The Detection3DArray topic (default: the bag's only one)."
        ),
        frame: str = typer.Option("map", "--frame", help="The frame every position must be in."),
        labels: str | None = typer.Option(
            None, "--labels", help="YAML/JSON file: detector class id -> class name."
        ),
        people: str | None = typer.Option(
            None, "--people", help="YAML/JSON file: person id -> owner (default: owners' names)."
        ),
        near: float = typer.Option(1.0, "--near", help="Metres a person must be within."),
        dwell: float = typer.Option(10.0, "--dwell", help="Seconds they must stay (observed use)."),
        sigma: float = typer.Option(
            0.1, "--sigma", help="Detections' position noise (m, per axis)."
        ),
        min_score: float = typer.Option(0.5, "--min-score", help="Detections below are ignored."),
        min_hits: int = typer.Option(3, "--min-hits", help="Frames a new object needs."),
        dry_run: bool = typer.Option(
            False, "--dry-run", help="Say what it would do; commit nothing."
        ),
        as_json: bool = typer.Option(False, "--json", help="Print the run's report as JSON."),
    ) -> None:
        """Detections become sightings, moves and new objects; people near things, observed
        use. One run is one transaction: a problem anywhere commits nothing."""
        from actowl.cli.store import language_backend
        from actowl.observe.apply import observe as run
        from actowl.observe.association import Gate
        from actowl.observe.people import Proximity
        from actowl.observe.sources import Labels, ObserveError, open_source
        from actowl.scenes.scene import owner_named

        try:
            gate = Gate(sigma=sigma, min_score=min_score, min_hits=min_hits)
            if people is None:
                id_map = None
            else:
                id_map = _mapping(people, "--people")
            label_map = Labels(None if labels is None else _mapping(labels, "--labels"))
        except ValueError as exc:
            raise UsageProblem(f"observe: {exc}") from None
        backend = language_backend("rules", None)
        store = open_store(db, scene, backend=backend)
        try:
            current = store.live().scene
            if id_map is not None:
                for pid, owner in id_map.items():
                    if owner_named(current, owner) is None:
                        raise UsageProblem(
                            f"--people {people}: {pid!r} maps to {owner!r}, who is not an owner"
                        )

            def owner_of(pid: str) -> str | None:
                name = id_map.get(pid) if id_map is not None else pid
                return None if name is None else owner_named(current, name)

            try:
                proximity = Proximity(near, dwell, owner_of)
            except ValueError as exc:
                raise UsageProblem(f"observe: {exc}") from None
            where = source if topic is None else f"{source} {topic}"
            try:
                items = open_source(source, topic=topic, frame=frame, labels=label_map)
                report = run(store, items, source=where, gate=gate, people=proximity,
                             classify=backend.classify, dry_run=dry_run)  # fmt: skip
            except ObserveError as exc:
                raise UsageProblem(str(exc)) from None
        finally:
            store.close()
        data = report.to_json(where, not dry_run)
        if as_json:
            print_json(data)
            return
        _print(data, dry_run)


def _print(data: dict[str, Any], dry_run: bool) -> None:
    verb = "would log" if dry_run else "logged"
    out.print(
        f"{data['frames']} frames, {data['detections']} detections ({data['ignored']} below "
        f"--min-score, {data['blips']} blips ignored): {data['seen']} objects seen where they "
        f"are, {len(data['moved'])} moved, {len(data['added'])} new, {len(data['used'])} seen "
        f"in use.",
        highlight=False,
        soft_wrap=True,
    )
    for m in data["moved"]:
        out.print(f"  moved: {m['id']} to ({m['x']:g}, {m['y']:g})", highlight=False)
    for a in data["added"]:
        out.print(f"  new: {a['id']} ({a['class']}) at ({a['x']:g}, {a['y']:g})", highlight=False)
    for u in data["used"]:
        out.print(f"  {u['owner']} was seen using {u['object']}", highlight=False)
    if data["people_not_owners"]:
        out.print(f"  people who are no owner: {', '.join(data['people_not_owners'])}",
                  highlight=False)  # fmt: skip
    span = data["events"]
    if span:
        out.print(f"{verb} events {span[0]}-{span[1]}.", highlight=False)
    elif not dry_run:
        out.print("Nothing to log.", highlight=False)

"""The scenes bundled with the package (the paper's experiments and an example)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def bundled_scenes() -> dict[str, Path]:
    """Name → path of every bundled scene file."""
    root = resources.files("actowl") / "data" / "scenes"
    out = {}
    for entry in sorted(root.iterdir(), key=lambda e: e.name):
        if entry.name.endswith((".yaml", ".yml", ".json")):
            out[entry.name.rsplit(".", 1)[0]] = Path(str(entry))
    return out


def bundled_scene_path(name: str) -> Path | None:
    """The path of a bundled scene by name (``exp1-small-house``), or None."""
    return bundled_scenes().get(name)

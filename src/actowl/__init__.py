"""actowl — active ownership learning: who owns which object, learned by asking few questions."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from actowl.scenes.scene import SHARED, Scene, SceneError, load_scene

__all__ = ["SHARED", "Scene", "SceneError", "load_scene"]
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    """The scene names on first use, so that ``import actowl`` loads nothing heavy (PEP 562)."""
    if name in __all__:
        from actowl.scenes import scene

        return getattr(scene, name)
    raise AttributeError(f"module 'actowl' has no attribute {name!r}")

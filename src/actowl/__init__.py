"""actowl — active ownership learning: who owns which object, learned by asking few questions."""

from actowl.scenes.scene import SHARED, Scene, SceneError, load_scene

__all__ = ["SHARED", "Scene", "SceneError", "load_scene"]
__version__ = "0.1.0"

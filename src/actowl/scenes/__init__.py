"""Scenes: the file format and its validation, the bundled scenes, the generator."""

from actowl.scenes.bundled import bundled_scene_path, bundled_scenes

__all__ = ["bundled_scene_path", "bundled_scenes"]

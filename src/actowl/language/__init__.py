"""Language layer: owned/shared commonsense, question generation, answer understanding."""

from actowl.language.base import UNKNOWN, Interpretation, LanguageBackend, SceneContext

__all__ = ["UNKNOWN", "Interpretation", "LanguageBackend", "SceneContext"]

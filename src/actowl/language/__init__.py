"""Language layer: owned/shared commonsense, question generation, answer understanding."""

from actowl.language.base import UNKNOWN, Interpretation, LanguageBackend, SceneContext
from actowl.language.registry import BACKENDS, get_backend

__all__ = [
    "BACKENDS",
    "UNKNOWN",
    "Interpretation",
    "LanguageBackend",
    "SceneContext",
    "get_backend",
]

"""Language backends by name: ``get_backend("rules")`` or ``get_backend("openai", model=...)``.

The ``rules`` backend is offline and deterministic (the default). The ``openai`` backend talks
to an OpenAI-compatible server; it is imported only when asked for, so the ``openai`` package
and its settings are never needed for the default.
"""

from __future__ import annotations

from typing import Any

from actowl.language.base import LanguageBackend

#: The names :func:`get_backend` accepts.
BACKENDS: tuple[str, ...] = ("rules", "openai")


def get_backend(name: str, **options: Any) -> LanguageBackend:
    """Make the language backend called ``name``.

    Parameters
    ----------
    name : str
        ``"rules"`` or ``"openai"`` (case-insensitive).
    **options
        Keyword options of the backend. ``openai`` takes ``model``, ``base_url``, ``api_key``,
        ``cache_dir``, ``timeout``, ``fallback``. ``rules`` takes ``table`` (a path to, or the
        data of, a commonsense table) and ``embeddings`` (``auto``, ``on``, ``off``: how
        classes the table does not know are placed); options given as ``None`` are ignored.

    Raises
    ------
    ValueError
        With a one-line message, for an unknown name or an option the backend does not take.
    """
    key = str(name).strip().lower()
    if key == "rules":
        from actowl.language.rules import RulesBackend

        given = {k: v for k, v in options.items() if v is not None}
        extra = sorted(set(given) - {"table", "embeddings"})
        if extra:
            raise ValueError(f"the rules backend takes no option {', '.join(extra)}")
        return RulesBackend(**given)
    if key == "openai":
        from actowl.language.openai_backend import OpenAIBackend

        return OpenAIBackend(**options)
    raise ValueError(f"unknown language backend {name!r} (expected one of {', '.join(BACKENDS)})")

"""The learner's command-line options, made from the one definition of the settings.

:func:`learner_options` adds one option per :class:`~actowl.engine.settings.Settings` field
(those whose rule has ``cli=True``), plus ``--preset``, to a typer command, and hands the
command a validated ``settings`` argument. ``simulate``, ``ask``, ``serve``, ``experiment``
and ``benchmark`` all take their learner options from here, so an option added to the
settings appears, with the same name, help and checks, on every command that builds a
learner. ``--help`` lists them under their own heading (:data:`RESEARCH_PANEL`), after the
command's everyday options; ``--preset`` stays with the everyday ones.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Iterable
from dataclasses import fields
from functools import wraps
from typing import Any, TypeVar

import typer

from actowl.cli.common import UsageProblem
from actowl.engine.settings import (
    PRESET_HELP,
    PRESETS,
    Rule,
    Settings,
    from_preset,
    option_name,
)

F = TypeVar("F", bound=Callable[..., Any])
_PREFIX = "setting__"
#: The ``--help`` heading of the learner's options (one per setting): the method's knobs.
RESEARCH_PANEL = "Research options"


def _listed(rule: Rule) -> tuple[str, ...] | None:
    """The values ``--help`` lists for a setting.

    A list read at run time (the selectors: installed plugins add theirs) is shown as the
    values known without reading it, then "a plugin's name": reading the plugins means
    reading every installed package's metadata, which would slow every ``--help``. A name
    that is none of them is refused with the whole list (:meth:`Rule.check`).
    """
    if callable(rule.choices):
        return (*rule.known, "a plugin's name")
    return rule.allowed()


def _option(name: str, rule: Rule, default: Any) -> inspect.Parameter:
    shown = "" if default is None else f" [default: {default}]"
    allowed = _listed(rule)
    what = f"{rule.help}" + (f" ({' | '.join(allowed)})" if allowed and len(allowed) > 1 else "")
    annotation: Any = {int: int | None, float: float | None, bool: bool | None}.get(
        rule.kind, str | None
    )
    return inspect.Parameter(
        _PREFIX + name,
        inspect.Parameter.KEYWORD_ONLY,
        default=typer.Option(
            None,
            option_name(name),
            help=what + shown,
            show_default=False,
            rich_help_panel=RESEARCH_PANEL,
        ),
        annotation=annotation,
    )


def learner_options(
    *,
    include: Iterable[str] | None = None,
    exclude: Iterable[str] = (),
    presets: bool = True,
    default_preset: str = "paper",
) -> Callable[[F], F]:
    """Give a command the learner's options and a ``settings`` keyword argument.

    Parameters
    ----------
    include, exclude : iterable of str
        Which settings to offer (default: every one with ``cli=True``).
    presets : bool
        Offer ``--preset`` (the named starting point the other options change).
    default_preset : str
        The preset when ``--preset`` is not given.

    The wrapped command receives ``settings`` (a validated :class:`Settings`) and
    ``settings_given`` (the names of the options the user gave, preset included as
    ``"preset"``), so it can refuse options that cannot act (for example on an existing
    store, whose settings are fixed).
    """
    wanted = set(include) if include is not None else None
    skip = set(exclude)
    chosen = [
        f
        for f in fields(Settings)
        if f.metadata["rule"].cli and f.name not in skip and (wanted is None or f.name in wanted)
    ]
    base = PRESETS[default_preset]

    def decorate(func: F) -> F:
        sig = inspect.signature(func)
        params = [
            p for p in sig.parameters.values() if p.name not in ("settings", "settings_given")
        ]
        extra = [_option(f.name, f.metadata["rule"], getattr(base, f.name)) for f in chosen]
        if presets:
            names = " | ".join(PRESET_HELP)
            extra.insert(
                0,
                inspect.Parameter(
                    _PREFIX + "preset",
                    inspect.Parameter.KEYWORD_ONLY,
                    default=typer.Option(
                        None,
                        "--preset",
                        help=f"Named settings the other options change: {names} "
                        f"[default: {default_preset}]",
                        show_default=False,
                    ),
                    annotation=str | None,
                ),
            )

        @wraps(func)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            given = {}
            preset = kwargs.pop(_PREFIX + "preset", None)
            for f in chosen:
                value = kwargs.pop(_PREFIX + f.name, None)
                if value is not None:
                    given[f.name] = value
            try:
                settings = from_preset(preset, given, default=default_preset)
            except ValueError as exc:
                raise UsageProblem(str(exc)) from None
            kwargs["settings"] = settings
            if "settings_given" in sig.parameters:
                kwargs["settings_given"] = tuple(given) + (("preset",) if preset else ())
            return func(*args, **kwargs)

        wrapper.__signature__ = sig.replace(parameters=params + extra)  # type: ignore[attr-defined]
        return wrapper  # type: ignore[return-value]

    return decorate

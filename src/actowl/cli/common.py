"""What every ``actowl`` command shares: the typer app, the consoles and the one error format.

Every user mistake — a bad scene, an unknown option value, an answer naming an unknown
object — is reported as one line per problem on stderr (``actowl: error: ...``) with exit
status 2, never a traceback. JSON goes to stdout; progress and logs go to stderr.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Any, NoReturn, TypeVar

import typer
from rich.console import Console

from actowl.scenes.scene import Scene, SceneError, load_scene

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Learn who owns which object by asking few, well-chosen questions.",
    pretty_exceptions_enable=False,
)
err = Console(stderr=True)
out = Console()

F = TypeVar("F", bound=Callable[..., Any])


class UsageProblem(Exception):
    """A user mistake outside the scene (option values, files): exit 2 with this message."""


def fail(problems: list[str] | str, code: int = 2) -> NoReturn:
    for line in [problems] if isinstance(problems, str) else problems:
        sys.stderr.write(f"actowl: error: {line}\n")
    sys.stderr.flush()
    raise typer.Exit(code)


def user_errors(func: F) -> F:
    """Turn user mistakes into one-line messages and exit status 2."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except SceneError as exc:
            fail(exc.problems)
        except UsageProblem as exc:
            fail(str(exc))
        except (ValueError, FileNotFoundError) as exc:
            fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
        except KeyboardInterrupt:
            fail("interrupted", code=130)

    return wrapper  # type: ignore[return-value]


def choice(value: str | None, allowed: tuple[str, ...], option: str) -> str | None:
    if value is not None and value not in allowed:
        raise UsageProblem(f"{option}: {value!r} is not one of {', '.join(allowed)}")
    return value


def print_json(data: Any) -> None:
    sys.stdout.write(json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    sys.stdout.flush()


def resolve_scene(path: str) -> Scene:
    """A scene file, or the name of a bundled scene (``actowl scenes`` lists them)."""
    from actowl.scenes.bundled import bundled_scene_path

    p = Path(path)
    if not p.exists():
        bundled = bundled_scene_path(path)
        if bundled is not None:
            p = bundled
    return load_scene(p)


def backend(name: str, **options: Any) -> Any:
    from actowl.language.registry import get_backend

    return get_backend(name, **options)

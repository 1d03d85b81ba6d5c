"""What every ``actowl`` command shares: the typer app, the consoles and the one error format.

Every user mistake — a bad scene, an unknown option value, an answer naming an unknown
object — is reported as one line per problem on stderr (``actowl: error: ...``) with exit
status 2, never a traceback. JSON goes to stdout; progress and logs go to stderr.
"""

from __future__ import annotations

import json
import re
import sys
from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, TypeVar

import typer
from rich.console import Console
from typer.core import TyperArgument, TyperGroup, TyperOption

if TYPE_CHECKING:
    from actowl.scenes.scene import Scene


class Group(TyperGroup):
    """typer's command group, whose own ``--help`` flag is False when it is not given.

    typer (>= 0.20) passes every parameter's value through a pydantic adapter unless it is
    already a bool. A group's ``--help`` that is not given would be None and make typer build
    one, loading pydantic for ``actowl simulate --help`` (benchmarks/bench_startup.py times
    it); a flag not given is False, and then nothing is built.
    """

    def get_help_option(self, ctx: Any) -> Any:
        option = super().get_help_option(ctx)
        if option is not None:
            option.default = False
        return option

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        command = super().get_command(ctx, cmd_name)
        if command is not None:
            plain_types(command, ctx)
        return command

    def format_help(self, ctx: Any, formatter: Any) -> None:
        plain_types(self, ctx)
        super().format_help(ctx, formatter)


#: How ``--help`` names the kind of value an option takes (typer's own names are Python's).
_KINDS = {"str": "TEXT", "int": "INTEGER", "float": "FLOAT", "bool": "BOOLEAN", "path": "PATH"}


def plain_label(label: str | None) -> str | None:
    """The kind of value for ``--help`` in click's words: ``<int range>`` → ``INTEGER``.

    typer (>= 0.20) labels every parameter with its Python type in angle brackets (``<str>``,
    ``<float range>``, ``<list[str]>``); these read as click's ``TEXT``, ``FLOAT``, ``TEXT``
    (the range itself is printed beside it). Other labels are kept as they are.
    """
    found = re.fullmatch(r"<(.*)>(\.\.\.)?", label or "")
    if label is None or found is None:
        return label
    inner = re.sub(r"^list\[(.*)\]$", r"\1", found.group(1))
    if "|" in inner:  # a choice: the values themselves
        return f"[{inner}]{found.group(2) or ''}"
    words = [_KINDS.get(w.lower(), w.upper()) for w in inner.split() if w != "range"]
    return " ".join(words) + (found.group(2) or "")


class _PlainOption(TyperOption):
    """An option whose ``--help`` names its value as click does, and a flag's not at all."""

    def display_type_rich(self, ctx: Any) -> str | None:
        if self.is_flag or self.count:
            return None
        return plain_label(super().display_type_rich(ctx))


class _PlainArgument(TyperArgument):
    """An argument whose ``--help`` names its value as click does."""

    def display_type_rich(self, ctx: Any) -> str | None:
        return plain_label(super().display_type_rich(ctx))


def plain_types(command: Any, ctx: Any) -> None:
    """Give ``command``'s parameters (its ``--help`` included) click's value names in help.

    typer builds every parameter itself, so they are re-classed here, once, when a command
    is looked up or its help printed. typer before 0.20 prints click's names already (its
    parameters have no ``display_type``), and nothing is changed.
    """
    if not hasattr(TyperOption, "display_type"):
        return
    for param in command.get_params(ctx):
        if type(param) is TyperOption:
            param.__class__ = _PlainOption
        elif type(param) is TyperArgument:
            param.__class__ = _PlainArgument


app = typer.Typer(
    cls=Group,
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
        except UsageProblem as exc:
            fail(str(exc))
        except (ValueError, FileNotFoundError) as exc:
            from actowl.scenes.scene import SceneError  # one kind of ValueError

            if isinstance(exc, SceneError):
                fail(exc.problems)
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
    """A scene file, or the name of a bundled scene (``actowl scenes`` lists them).

    A name that is neither is refused with the nearest bundled names as suggestions.
    """
    from actowl.scenes.bundled import bundled_scene_path, bundled_scenes
    from actowl.scenes.scene import load_scene

    p = Path(path)
    if not p.exists():
        bundled = bundled_scene_path(path)
        if bundled is None:
            hint = did_you_mean(p.stem if p.suffix in (".yaml", ".yml", ".json") else path,
                                list(bundled_scenes()))  # fmt: skip
            raise UsageProblem(
                f"{path}: no such file, nor a bundled scene ({hint or 'actowl scenes lists them'})"
            )
        p = bundled
    return load_scene(p)


def did_you_mean(word: str, choices: list[str], limit: int = 3) -> str:
    """\"did you mean a or b?\" for the ``choices`` nearest to ``word`` (empty when none is
    near: normalised Levenshtein similarity below 70 %)."""
    from rapidfuzz import fuzz, process

    found = process.extract(word, choices, scorer=fuzz.ratio, limit=limit, score_cutoff=70)
    names = [name for name, _, _ in found]
    if not names:
        return ""
    return "did you mean " + (names[0] if len(names) == 1 else ", ".join(names[:-1])
                              + " or " + names[-1]) + "?"  # fmt: skip


def _click_exceptions() -> Any:
    """The exception classes of the click that typer runs on (typer >= 0.20 vendors its own)."""
    try:
        from typer._click import exceptions
    except ImportError:  # typer on the click package
        from click import exceptions  # type: ignore[no-redef]
    return exceptions


def run_app(args: list[str] | None = None) -> int:
    """Run the ``actowl`` application with one error format for every mistake.

    click's own usage errors (an option out of range, a missing argument, an unknown
    option) are printed as ``actowl: error: ...`` on one line, with the command's ``--help``
    to read, and exit status 2, instead of typer's boxed panel.
    """
    click = _click_exceptions()
    try:
        result = app(args=args, standalone_mode=False)
    except click.NoArgsIsHelpError as exc:
        sys.stdout.write(exc.ctx.get_help() + "\n" if exc.ctx is not None else "")
        return 0
    except click.UsageError as exc:
        where = exc.ctx.command_path if exc.ctx is not None else "actowl"
        message = " ".join(exc.format_message().split()).rstrip(".")
        sys.stderr.write(f"actowl: error: {message} (see {where} --help)\n")
        return 2
    except click.ClickException as exc:
        sys.stderr.write(f"actowl: error: {' '.join(exc.format_message().split())}\n")
        return exc.exit_code
    except typer.Abort:
        sys.stderr.write("actowl: error: interrupted\n")
        return 130
    return result if isinstance(result, int) else 0


def backend(name: str, **options: Any) -> Any:
    from actowl.language.registry import get_backend

    return get_backend(name, **options)

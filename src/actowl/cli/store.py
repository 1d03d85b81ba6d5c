"""The commands built on the persistent store: ask, resolve, serve, export, import, plot, and
``edit`` (add, move, remove an object; "this is now Jiro's"; the staleness policy).

They are registered on the ``actowl`` application by :func:`register`.
"""

from __future__ import annotations

import errno
import ipaddress
import json
import os
import socket
import sys
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from functools import wraps
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer
from rich.console import Console

from actowl.cli.common import (
    Group,
    UsageProblem,
    fail,
    print_json,
    resolve_scene,
    user_errors,
)
from actowl.cli.common import backend as _backend
from actowl.cli.options import learner_options
from actowl.engine.settings import PRESETS, Settings, option_name

if TYPE_CHECKING:
    from rich.table import Table

    from actowl.app.store import Store
    from actowl.scenes.scene import Scene

out = Console()
#: The settings of a store that ``ask`` or ``serve`` starts (the benchmark's best).
STORE_PRESET = "recommended"
STOP_WORDS = ("stop", "quit", "exit")
#: Exit status of ``resolve`` when it chooses no object (as grep's "no match"; 2 is a mistake).
RESOLVE_NO_OBJECT = 1
LLM_TIMEOUT_HELP = (
    "Seconds one LLM call may take in all (connect, read, retries; default 20), then the "
    "rules answer. Only with --backend openai."
)


def language_backend(name: str, llm_timeout: float | None) -> Any:
    """The language backend ``--backend`` names, with ``--llm-timeout`` as its deadline."""
    if llm_timeout is None:
        return _backend(name)
    if name.strip().lower() != "openai":
        raise UsageProblem(f"--llm-timeout applies to --backend openai only, not --backend {name}")
    if not 0.0 < llm_timeout <= 3600.0:
        raise UsageProblem("--llm-timeout must be more than 0 and at most 3600 seconds")
    return _backend(name, deadline=llm_timeout)


def _usage(message: str) -> Exception:
    return UsageProblem(message)


def _errors(func: Callable[..., Any]) -> Callable[..., Any]:
    """Store problems are user mistakes too: one line, exit status 2."""

    @wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except ValueError as exc:
            from actowl.app.errors import StoreError  # one kind of ValueError

            if isinstance(exc, StoreError):
                fail(str(exc))
            raise

    return user_errors(wrapper)


def open_store(
    db: str,
    scene_path: str | None,
    *,
    seed: int | None = None,
    backend: Any = None,
    create: bool = True,
    settings: Settings | None = None,
    settings_given: tuple[str, ...] = (),
) -> Store:
    """Open ``db``; create it from ``scene_path`` when it does not exist (and ``create``).

    When the store exists, a given scene must be the stored one and a given seed the stored
    seed, and no learner option may be given (a store keeps the settings it was made with).
    """
    from actowl.app.config import StoreConfig
    from actowl.app.store import Store

    path = Path(db)
    if path.exists():
        store = Store.open(path)
        if scene_path is not None:
            given = resolve_scene(scene_path)
            if given.to_dict() != store.base_scene.to_dict():
                store.close()
                raise _usage(
                    f"{db} holds the scene {store.base_scene.name!r}, which differs from "
                    f"{scene_path}; omit the scene to continue, or use another --db"
                )
        if seed is not None and seed != store.seed:
            store.close()
            raise _usage(f"{db} was created with --seed {store.seed}, not {seed}")
        if settings_given:
            store.close()
            flag = "--preset" if settings_given[0] == "preset" else option_name(settings_given[0])
            raise _usage(
                f"{flag} applies only to a new store: {db} keeps the settings it was made with "
                "(actowl export shows them)"
            )
        return store
    if not create:
        raise _usage(f"{db}: no such store")
    if scene_path is None:
        raise _usage(f"{db} does not exist yet: give the scene file to start it")
    from actowl.experiments.simulation import class_priors

    scene = resolve_scene(scene_path)
    config = StoreConfig(
        settings=settings or PRESETS[STORE_PRESET],
        priors=class_priors(scene, backend),
        backend=getattr(backend, "name", "rules"),
    )
    return Store.create(path, scene, config, seed or 0)


def stored_beliefs(db: str) -> tuple[Scene, dict[str, Any]]:
    """:func:`current_beliefs` of an existing store, opened read-only and closed again."""
    scene, beliefs, _ = stored_readout(db)
    return scene, beliefs


def stored_readout(db: str) -> tuple[Scene, dict[str, Any], dict[str, Any]]:
    """:func:`current_beliefs` of an existing store and its conformal owner sets
    (:func:`~actowl.app.replay.conformal_json`), opened read-only and closed again."""
    if not Path(db).exists():
        raise _usage(f"{db}: no such store")
    from actowl.app.store import Store

    store = Store.open(db, readonly=True)
    try:
        return current_readout(store)
    finally:
        store.close()


def current_beliefs(store: Store) -> tuple[Scene, dict[str, Any]]:
    """The current scene and ownership beliefs (the live learner: the snapshot and the
    events after it)."""
    scene, beliefs, _ = current_readout(store)
    return scene, beliefs


def current_readout(store: Store) -> tuple[Scene, dict[str, Any], dict[str, Any]]:
    """:func:`current_beliefs` and the conformal owner sets of the live learner."""
    from actowl.app.edits import with_logged_relations
    from actowl.app.replay import ownership_json

    live = store.live()
    data = ownership_json(live.learner)
    scene = with_logged_relations(live.scene, live.kept)
    conformal = {
        **data["conformal"],
        "sets": {o["id"]: o["conformal_set"] for o in data["objects"]},
    }
    return scene, {o["id"]: o["probabilities"] for o in data["objects"]}, conformal


def ownership_table(
    scene: Scene, beliefs: Mapping[str, Any], title: str, confidence: float = 0.9
) -> Table:
    """Every object: its most probable owner when that is likely, "not sure yet" otherwise,
    P(owned by someone), and the smallest set of owners holding 90 %."""
    from rich.table import Table

    from actowl.app.status import owner_set, p_owned, ranked, verdict

    table = Table(title=title)
    for col in ("object", "class", "colour", "belief", "P(owned)", "owners (90 %)"):
        table.add_column(col, justify="right" if col == "P(owned)" else "left")
    for obj in scene.objects:
        probs = _probabilities(beliefs[obj.id])
        label, top = ranked(probs)[0]
        # the most probable label when likely, else "not sure yet": P(owned) has its column
        words = f"{label} ({top:.2f})" if verdict(probs) == label else "not sure yet"
        sure = top >= confidence
        table.add_row(
            obj.id,
            obj.class_,
            obj.color or "",
            f"[bold]{words}[/bold]" if sure else words,
            f"{p_owned(probs):.2f}",
            ", ".join(owner_set(probs)),
        )
    return table


def _probabilities(belief: Any) -> dict[str, float]:
    """The owner probabilities of a :class:`~actowl.engine.learner.Belief` or of a mapping."""
    return dict(belief.probabilities if hasattr(belief, "probabilities") else belief)


# ------------------------------------------------------------------------------------------
# Reading answers: a terminal, or one line per answer from a pipe
# ------------------------------------------------------------------------------------------
class LineReader:
    """Reads one answer per line; None at end of input."""

    def __init__(self, interactive: bool):
        self.interactive = interactive

    def read(self, prompt: str) -> str | None:
        if self.interactive:
            try:
                return input(prompt)
            except EOFError:
                return None
        out.print(prompt, end="", markup=False, highlight=False)
        line = sys.stdin.readline()
        if not line:
            out.print()
            return None
        text = line.rstrip("\r\n")
        out.print(text, markup=False, highlight=False)
        return text


def ask_responder(scene: Scene, reader: LineReader) -> str | None:
    """ "Who is answering?" until an owner is named (as ``--as`` takes names:
    :func:`person_named`); None at end of input.

    Without a terminal a name that is not an owner is refused (exit 2).
    """
    from actowl.scenes.scene import owner_named

    listed = ", ".join(scene.owners)
    while True:
        line = reader.read(f"Who is answering? ({listed}): ")
        if line is None:
            return None
        name = line.strip()
        who = owner_named(scene, name)
        if who is not None:
            return who
        if not reader.interactive:
            raise _usage(f"responder {name!r} is not one of {listed}")
        out.print(f"Please give one of: {listed}")


HELP_TEXT = (
    'Answer in your own words ("it\'s mine", "Taro\'s", "we all use it", "no idea"), or type:\n'
    "  skip   don't ask about this object now\n"
    "  undo   take back the last answer or skip\n"
    '  table  every object: its owner when likely, "not sure yet" otherwise\n'
    "  help   this list\n"
    "  stop   end the session (every answer is saved; run the same command to resume)"
)


def left_to_ask(session: Any) -> list[str]:
    """The objects left to ask about (:meth:`~actowl.app.session.Session.left_to_ask`, the
    one definition the banner, every line of ``ask`` and ``status`` show)."""
    return list(session.left_to_ask())


def banner(session: Any, responder: str) -> str:
    """Who is answering, how many objects are left, and the commands."""
    scene = session.scene
    left = len(left_to_ask(session))
    asked = set(session.learner.candidates())
    shared = len([o for o in session.learner.pseudo_shared if o not in asked])
    note = f" ({shared} look shared to everyone and are not asked about)" if shared else ""
    return (
        f"Answering as {responder}. {left} of {len(scene.objects)} objects are left to ask "
        f"about{note}.\nAnswer in your own words, or type skip, undo, table, help or stop."
    )


def changes_line(
    scene: Scene,
    before: Mapping[str, Any],
    after: Mapping[str, Any],
    limit: int = 3,
    min_change: float = 0.1,
) -> str:
    """What an answer changed, in one line: the objects whose verdict changed (an owner became
    likely, or stopped being) or whose top probability moved by ``min_change`` or more, the
    largest changes first."""
    from actowl.app.status import belief_words, ranked, verdict

    changed: list[tuple[float, str, str]] = []
    for obj in scene.objects:
        if obj.id not in before or obj.id not in after:
            continue
        old, new = _probabilities(before[obj.id]), _probabilities(after[obj.id])
        label, p = ranked(new)[0]
        delta = abs(p - old.get(label, 0.0))
        if verdict(old) != verdict(new) or delta >= min_change:
            changed.append((delta, obj.id, belief_words(new)))
    if not changed:
        return "Nothing else changed much."
    changed.sort(key=lambda c: (-c[0], c[1]))
    shown = "; ".join(f"{oid} {words}" for _, oid, words in changed[:limit])
    more = f"; {len(changed) - limit} more (type table)" if len(changed) > limit else ""
    return f"Changed: {shown}{more}."


def _owner_words(owner: str, responder: str | None) -> str:
    from actowl.scenes.scene import SHARED

    if owner == SHARED:
        return "shared by everyone"
    if owner == responder:
        return f"{owner}'s (yours)"
    return f"{owner}'s"


def _not_understood(outcome: Any, scene: Scene, responder: str | None) -> str:
    """Why an answer taught nothing, without the language layer's internal reasons."""
    import re

    owners = list(scene.owners)
    listed = ", ".join(owners[:-1]) + f" or {owners[-1]}" if len(owners) > 1 else owners[0]
    relation = re.search(r"relation '([^']+)'", outcome.reason or "")
    if relation is not None:
        who = f"your {relation.group(1)}" if responder else f"the {relation.group(1)}"
        return (
            f"Sorry, I don't know who {who} is. Who owns it: {listed}, or is it shared? "
            "(Or skip, undo, stop.)"
        )
    return (
        f"Sorry, I did not understand that. Who owns it: {listed}, or is it shared? "
        "(Or skip, undo, help, stop.)"
    )


def run_ask(session: Any, responder: str | None, reader: LineReader) -> str:
    """The interactive loop; returns why it stopped (``done``, ``stop`` or ``eof``).

    Starts with a banner; after each answer one line says what was understood and one line
    what changed (``table`` prints every object).
    """
    from actowl.app.session import Pending

    if responder is None:
        responder = ask_responder(session.scene, reader)
        if responder is None:
            out.print("No answers given; stopping.")
            return "eof"
    out.print(banner(session, responder), highlight=False, soft_wrap=True)
    # with the settings' kinds the question is chosen for the person at the terminal
    kinds = session.learner.config.kinds != "whose" and responder is not None
    while True:
        q: Pending | None = (
            session.question(None, (responder,), responder=responder)
            if kinds
            else session.question(responder=responder)
        )
        if q is None:
            out.print(session.status().message + " Done.", highlight=False, soft_wrap=True)
            return "done"
        about = ", ".join(q.objects) if q.kind == "which-mine" else q.object_id
        out.print(f"[bold]{about}[/bold]: {q.text}", highlight=False, soft_wrap=True)
        line = reader.read("> ")
        if line is None:
            out.print("End of input; stopping. Every answer so far is saved.")
            return "eof"
        cmd = line.strip().lower()
        if not cmd:
            continue
        if cmd in STOP_WORDS:
            out.print("Stopped. Every answer so far is saved; run the same command to resume.")
            return "stop"
        if cmd == "help":
            out.print(HELP_TEXT, markup=False, highlight=False)
            continue
        if cmd == "table":
            out.print(ownership_table(session.scene, session.ownership(), "Ownership",
                                      session.confidence))  # fmt: skip
            continue
        before = session.ownership()
        left = left_to_ask(session)
        if cmd == "skip":
            session.skip(q.object_id)
            out.print(f"Skipped {q.object_id}{_skip_note(session, q.object_id)}. "
                      f"{_left_words(session, left, q.object_id)}", highlight=False)  # fmt: skip
            continue
        if cmd == "undo":
            event = session.undo()
            if event is None:
                out.print("Nothing to undo.")
            else:
                out.print(f"Undid {_undone_words(session, event)}.", highlight=False,
                          soft_wrap=True)  # fmt: skip
                _print_changes(session, before, left, event.object_id)
            continue
        told = session.tell_profile(line)
        if told is not None:  # "Taro is a student": a profile, then the same question again
            who, fields, _ = told
            said = ", ".join(f"{k.replace('_', ' ')} {v if isinstance(v, str) else v[0]}"
                             for k, v in fields.items())  # fmt: skip
            out.print(f"Noted: {who}'s {said}.", highlight=False, soft_wrap=True)
            _print_changes(session, before, left, q.object_id)
            continue
        if q.kind != "whose":
            _reply_line(session, q, line, responder, before, left)
            continue
        outcome = session.answer(q.object_id, line, responder)
        while getattr(outcome, "clarification", None) is not None:
            # "Who is your dad: taro, hanako or jiro?" (recorded as a relation for next time)
            reply, ended = _follow_up(reader, out, outcome.clarification.text)
            if ended is not None:
                return ended
            if reply.strip().lower() == "skip":
                break
            outcome = session.clarify(reply) or outcome
        while getattr(outcome, "confirmation", None) is not None:
            # "So it's Mei's?": nothing is stored before a yes
            reply, ended = _follow_up(reader, out, outcome.confirmation.text)
            if ended is not None:
                return ended
            confirmed = session.confirm(reply)
            if confirmed is None:
                out.print("Not stored; I will ask about it again.", highlight=False)
                break
            outcome = confirmed
        if getattr(outcome, "suggest", None) is not None:
            out.print(f"{outcome.suggest} may know: the next question for {outcome.suggest} "
                      f"(actowl ask --responder {outcome.suggest}) is about {q.object_id}.",
                      highlight=False, soft_wrap=True)  # fmt: skip
        if getattr(outcome, "confirmation", None) is not None:
            continue
        if outcome.effect == "skip":
            note = _skip_note(session, q.object_id)
            out.print(f"Understood: you don't know. Skipping this object{note}. "
                      f"{_left_words(session, left, q.object_id)}", highlight=False,
                      soft_wrap=True)  # fmt: skip
        elif outcome.effect == "none":
            out.print(_not_understood(outcome, session.scene, responder), highlight=False,
                      soft_wrap=True)  # fmt: skip
        else:
            words = _owner_words(outcome.owner, responder)
            out.print(f"Understood: {q.object_id} is {words}.", highlight=False, soft_wrap=True)
            _print_changes(session, before, left, q.object_id)


#: What to say to a question of each kind when a reply was not understood.
REPLY_HINTS = {
    "confirm-owner": "Please answer yes or no",
    "same-owner": "Please answer same or different",
    "which-mine": 'Please name the ones that are yours ("1 and 3", "the cup", "all", "none")',
}


def _follow_up(reader: Any, out: Any, prompt: str) -> tuple[str, str | None]:
    """Read the reply to a follow-up question (a clarification, a confirmation): (reply,
    None), or ("", "eof" / "stop") when the input ended or the person stopped (said so)."""
    reply = reader.read(prompt + " ")
    if reply is None:
        out.print("End of input; stopping. Every answer so far is saved.")
        return "", "eof"
    if reply.strip().lower() in STOP_WORDS:
        out.print("Stopped. Every answer so far is saved; run the same command to resume.")
        return "", "stop"
    return reply, None


def _reply_line(
    session: Any, q: Any, line: str, responder: str | None, before: Any, left: Sequence[str]
) -> None:
    """Read the reply to a question of another kind than "whose" and say what it did."""
    outcome = session.reply(q.kind, list(q.objects), owner=q.owner, responder=responder,
                            text=line, reference=q.reference)  # fmt: skip
    if outcome.effect == "none":
        out.print(f"Sorry, I did not understand that. {REPLY_HINTS[q.kind]} (or skip, undo, "
                  "help, stop).", highlight=False, soft_wrap=True)  # fmt: skip
        return
    if outcome.effect == "skip":
        out.print(f"Understood: you don't know. {_left_words(session, left)}", highlight=False,
                  soft_wrap=True)  # fmt: skip
        return
    whose = _owner_words(q.owner, responder)
    said = []
    if outcome.named:
        said.append(f"{', '.join(outcome.named)} {'is' if len(outcome.named) == 1 else 'are'} "
                    f"{whose}")  # fmt: skip
    if outcome.denied:
        said.append(f"{', '.join(outcome.denied)} {'is' if len(outcome.denied) == 1 else 'are'} "
                    f"not {whose}")  # fmt: skip
    out.print(f"Understood: {'; '.join(said)}.", highlight=False, soft_wrap=True)
    _print_changes(session, before, left, q.object_id)


def _left_words(session: Any, before: Sequence[str] | None = None, acted: str | None = None) -> str:
    """ "7 objects left to ask about." — and, given what was left ``before`` an answer, skip
    or undo about ``acted``, the other objects that came in or went out (an answer moved
    them across the confidence), so that the count is never a surprise."""
    left = left_to_ask(session)
    text = f"{len(left)} object{'s' if len(left) != 1 else ''} left to ask about"
    if before is None:
        return text + "."
    came = [o for o in left if o not in before and o != acted]
    went = [o for o in before if o not in left and o != acted]
    notes = []
    if came:
        notes.append(f"less sure now: {', '.join(came)}")
    if went and left:
        notes.append(f"known well enough now: {', '.join(went)}")
    return text + (f" ({'; '.join(notes)})." if notes else ".")


def _skip_note(session: Any, object_id: str) -> str:
    """When a skipped object is asked again, as the learner's cool-down says."""
    if object_id in session.skipped_once():
        n = session.learner.config.skip_cooldown
        return f" (asked again after {n} more question{'s' if n != 1 else ''})"
    return " (not asked again)"


def _undone_words(session: Any, event: Any) -> str:
    """What an undo took back: "the skip of cup-3", 'the answer about cup-1 ("mine")'."""
    from actowl.app.events import ANSWER, REPLY, SKIP

    target = session.undone(event)
    oid = event.object_id
    if target is None:
        return f"the last event about {oid}"
    if target.kind == SKIP:
        return f"the skip of {oid}"
    if target.kind == REPLY:
        objects = ", ".join(target.data.get("objects", [oid]))
        return f'the reply about {objects} ("{target.data.get("text", "")}")'

    if target.kind == ANSWER:
        return f'the answer about {oid} ("{target.data.get("text", "")}")'
    return f"the owner change of {oid}"


def _print_changes(
    session: Any, before: Mapping[str, Any], left: Sequence[str], acted: str | None
) -> None:
    line = changes_line(session.scene, before, session.ownership())
    out.print(f"{line} {_left_words(session, left, acted)}", highlight=False, soft_wrap=True)


def _print_resolution(scene: Scene, result: Any) -> None:
    """What ``resolve`` prints without ``--json``."""
    if result.object is not None:
        obj = scene.object(result.object)
        owner = (
            ""
            if result.owner_probability is None
            else f"; {result.reference.owner}'s with probability {result.owner_probability:.3f}"
        )
        out.print(
            f"{result.object} ({obj.class_}): share among the candidates "
            f"{result.probability:.3f}{owner}",
            highlight=False,
            soft_wrap=True,
        )
    if result.alternatives:
        label = "runner-up" if result.object is not None else "candidates"
        items = ", ".join(f"{c.object_id} {c.probability:.3f}" for c in result.alternatives)
        out.print(f"{label} (share among the candidates): {items}", highlight=False,
                  soft_wrap=True)  # fmt: skip
    if result.reference.owner_unresolved is not None:
        out.print(f"owner not resolved: {result.reference.owner_unresolved}", highlight=False)
    if result.clarification is not None:
        out.print(f"clarification: {result.clarification}", highlight=False, soft_wrap=True)


# ------------------------------------------------------------------------------------------
# Commands
# ------------------------------------------------------------------------------------------
def register(app: typer.Typer) -> None:
    """Add the store commands to the ``actowl`` application."""
    register_edit(app)

    @app.command()
    @_errors
    @learner_options(default_preset=STORE_PRESET)
    def ask(
        scene: str | None = typer.Argument(
            None, help="Scene file or bundled scene name (needed only to start a new store)."
        ),
        db: str = typer.Option(..., "--db", help="The store (SQLite file); created if absent."),
        as_: str | None = typer.Option(None, "--as", help="Who is answering (an owner)."),
        confidence: float = typer.Option(
            0.9, min=0.0, max=1.0, help="Stop when every owned object's owner is this sure."
        ),
        seed: int | None = typer.Option(None, help="Seed of a new store (default 0)."),
        backend: str = typer.Option("rules", help="Language backend (rules | openai)."),
        llm_timeout: float | None = typer.Option(None, "--llm-timeout", help=LLM_TIMEOUT_HELP),
        max_age_days: float | None = typer.Option(
            None,
            "--max-age-days",
            help="Treat answers older than this as stale and ask again (stored; 0 turns it off).",
        ),
        settings: Settings = None,  # type: ignore[assignment]
        settings_given: tuple[str, ...] = (),
    ) -> None:
        """Ask the best next question, read free-text answers, and learn who owns what.

        Type skip, undo or stop at any question. Without a terminal it reads one answer per
        line from stdin (end of input stops cleanly). An object that moved to another area
        since it was answered is asked about again.
        """
        from actowl.app.session import Session

        if confidence <= 0.0:
            raise _usage("--confidence must be greater than 0")
        if max_age_days is not None and max_age_days < 0:
            raise _usage("--max-age-days must be >= 0 (0 turns the age limit off)")
        from actowl.app.status import answers_in_effect

        lang = language_backend(backend, llm_timeout)
        reader = LineReader(sys.stdin.isatty())
        responder: str | None = None
        if not Path(db).exists():
            # A new store: who answers is asked before the file is made, so that a session
            # that ends there (end of input, a name that is no owner) leaves nothing behind.
            if scene is None:
                raise _usage(f"{db} does not exist yet: give the scene file to start it")
            given = resolve_scene(scene)
            responder = person_named(given, as_, "--as") if as_ is not None else None
            if responder is None:
                responder = ask_responder(given, reader)
                if responder is None:
                    out.print(f"No answers given; stopping ({db} was not created).")
                    return
        store = open_store(
            db, scene, seed=seed, backend=lang, settings=settings, settings_given=settings_given
        )
        try:
            if max_age_days is not None:
                store.set_policy(max_age_days=max_age_days or None)
            session = Session(store, lang, confidence)
            if responder is None and as_ is not None:
                responder = person_named(session.scene, as_, "--as")
            in_effect = answers_in_effect(session.answer_states)
            if store.events():
                out.print(
                    f"Resuming {db}: {in_effect} answer{'s' if in_effect != 1 else ''} in effect.",
                    soft_wrap=True,
                    highlight=False,
                )
            run_ask(session, responder, reader)
        finally:
            store.close()

    @app.command()
    @_errors
    def status(
        db: str = typer.Option(..., "--db", help="The store."),
        confidence: float = typer.Option(
            0.9, min=0.0, max=1.0, help="An owner at least this probable counts as known."
        ),
        as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    ) -> None:
        """What a store believes now: who owns what, how sure, what is left to ask, and for
        each object the smallest set of owners holding 90 %."""
        from actowl.app.events import last_seen
        from actowl.app.replay import conformal_json
        from actowl.app.session import Session
        from actowl.app.status import answered_objects, answers_in_effect, store_status

        if confidence <= 0.0:
            raise _usage("--confidence must be greater than 0")
        from actowl.app.store import Store

        store = Store.open(db, readonly=True)  # only read: an older version is not upgraded
        try:
            session = Session(store, _backend("rules"), confidence)
            scene = session.scene
            beliefs = session.ownership()
            answered = answered_objects(session.answer_states)
            left = left_to_ask(session)
            data = store_status(
                scene,
                {o: _probabilities(b) for o, b in beliefs.items()},
                answered=answered,
                left_to_ask=left,
                confidence=confidence,
                answers=answers_in_effect(session.answer_states),
                seen=last_seen(session.store.live().kept),
                conformal=conformal_json(session.learner),
            )
        finally:
            store.close()
        data["store"] = db
        if as_json:
            print_json(data)
            return
        sure = data["objects_sure"]
        n = len(data["objects"])
        out.print(
            f"{db}: {scene.name}, {data['answers_in_effect']} answer(s) in effect; "
            f"{sure} of {n} objects known with probability ≥ {confidence:g}.",
            highlight=False,
            soft_wrap=True,
        )
        out.print(ownership_table(scene, beliefs, "Ownership", confidence))
        if left:
            out.print(
                f"Left to ask ({len(left)}): {', '.join(left)}", highlight=False, soft_wrap=True
            )
        else:
            out.print("Nothing is left to ask.", highlight=False)

    @app.command()
    @_errors
    def resolve(
        instruction: str = typer.Argument(..., help='The instruction, e.g. "bring me my cup".'),
        db: str = typer.Option(..., "--db", help="The store."),
        speaker: str | None = typer.Option(None, help="Who gives the instruction."),
        confidence: float = typer.Option(
            0.9, min=0.0, max=1.0, help="Below this best probability, ask which one is meant."
        ),
        answer: list[str] | None = typer.Option(
            None, "--answer", help="Answer(s) to the clarification question, in order."
        ),
        as_json: bool = typer.Option(False, "--json"),
    ) -> None:
        """Which object an instruction means, its probability and the runner-up.

        Exit status 0 when an object is chosen, 1 when none is (the clarification question is
        printed, the JSON too), 2 for a mistake.
        """
        from actowl.app.replay import conformal_of
        from actowl.app.resolve import clarify, resolve_instruction
        from actowl.app.status import pose_of

        if not instruction.strip():
            raise _usage('the instruction is empty: say what to fetch, e.g. "bring me my cup"')
        scene, beliefs, conformal = stored_readout(db)
        if speaker is not None:
            speaker = person_named(scene, speaker, "--speaker")
        result = resolve_instruction(scene, beliefs, speaker, instruction, threshold=confidence)
        for reply in answer or []:
            if result.clarification is None:
                break
            result = clarify(scene, beliefs, speaker, result, reply, threshold=confidence)
        if as_json:
            print_json({**result.to_json(), "pose": pose_of(scene, result.object),
                        **conformal_of(result.object, conformal)})  # fmt: skip
        else:
            _print_resolution(scene, result)
        if result.object is None:
            raise typer.Exit(RESOLVE_NO_OBJECT)

    @app.command()
    @_errors
    @learner_options(default_preset=STORE_PRESET)
    def serve(
        db: str = typer.Option(..., "--db", help="The store."),
        scene: str | None = typer.Option(None, help="Start a new store from this scene file."),
        host: str = typer.Option("127.0.0.1", help="Address to listen on."),
        port: int = typer.Option(8000, min=0, max=65535),
        token: str | None = typer.Option(
            None,
            help="Require this bearer token (default: $ACTOWL_TOKEN). Every user of the "
            "machine can read a command line: prefer --token-file or the variable.",
        ),
        token_file: str | None = typer.Option(
            None,
            "--token-file",
            help="Read the token from this file (its whole text, without the line end). "
            "Users other than its owner and group must not be able to read or write it.",
        ),
        max_connections: int = typer.Option(
            256,
            "--max-connections",
            min=1,
            help="Open connections at most (more get 503); lowered to fit the open-file limit.",
        ),
        read_timeout: float = typer.Option(
            10.0,
            "--read-timeout",
            min=0.1,
            help="Seconds a client has to send a request's headers, and then its body.",
        ),
        confidence: float = typer.Option(0.9, min=0.0, max=1.0),
        seed: int | None = typer.Option(None, help="Seed of a new store (default 0)."),
        backend: str = typer.Option("rules", help="Language backend (rules | openai)."),
        llm_timeout: float | None = typer.Option(None, "--llm-timeout", help=LLM_TIMEOUT_HELP),
        allowed_host: list[str] | None = typer.Option(
            None,
            "--allowed-host",
            help="Also answer requests whose Host header names this (loopback names always).",
        ),
        settings: Settings = None,  # type: ignore[assignment]
        settings_given: tuple[str, ...] = (),
    ) -> None:
        """Serve the HTTP API and the map page for a store."""
        from actowl.app.server import check_token, connection_cap

        if token is not None and token_file is not None:
            raise _usage("--token and --token-file: give one of them")
        on_the_line = token is not None
        source = "--token / ACTOWL_TOKEN"
        if token_file is not None:
            token, source = read_token_file(token_file), "--token-file"
        elif token is None:
            token = os.environ.get("ACTOWL_TOKEN") or None  # an empty variable is unset
        try:
            token = check_token(token)
        except ValueError as exc:
            raise _usage(f"{source}: {exc}") from None
        for name in allowed_host or []:
            if not name.strip() or any(c.isspace() or c in "/@" for c in name.strip()):
                raise _usage(f"--allowed-host: {name!r} is not a host name")
        if not is_loopback(host) and not token:
            raise _usage(
                f"refusing to listen on {host} without a token: anyone on the network could "
                "change the store. Give --token T (or set ACTOWL_TOKEN), or use --host 127.0.0.1"
            )
        lang = language_backend(backend, llm_timeout)
        try:
            import uvicorn

            from actowl.app.server import create_app, limit_log_floods, serve_config
        except ImportError as exc:
            raise _usage(
                f"the server needs the 'server' extra (pip install 'actowl[server]'): {exc}"
            ) from None
        # The address is taken before a store is made or anything announced, and uvicorn
        # serves on this very socket: a port in use is one error line, with no race.
        sock = listen_socket(host, port)
        try:
            open_store(
                db, scene, seed=seed, backend=lang, settings=settings, settings_given=settings_given
            ).close()
            hosts = list(allowed_host or [])
            if host.strip() not in ("0.0.0.0", "::", ""):
                hosts.append(host.strip())
            app_ = create_app(
                db,
                token=token,
                backend=lang,
                confidence=confidence,
                allowed_hosts=hosts,
                read_timeout=read_timeout,
            )
            where = address(host, sock.getsockname()[1])  # the port chosen, for --port 0
            if on_the_line:  # said once it serves: a mistake is still one line
                sys.stderr.write(
                    "actowl: warning: --token is visible to every user of this machine (the "
                    "process list shows the command line); use --token-file FILE or "
                    "ACTOWL_TOKEN\n"
                )
            cap = connection_cap(max_connections)
            if cap < max_connections:
                sys.stderr.write(
                    f"actowl: warning: at most {cap} open connections, not {max_connections}: "
                    "the process may open only so many files (ulimit -n)\n"
                )
            sys.stderr.write(f"actowl: serving {db} on http://{where}/\n")
            # SIGTERM and Ctrl-C stop it within a second, even with a request waiting on the
            # LLM; slow or idle clients are cut off, and floods of log lines are cut short
            limit_log_floods()
            config = serve_config(
                app_,
                max_connections=max_connections,
                read_timeout=read_timeout,
                timeout_graceful_shutdown=1,
            )
            server = uvicorn.Server(config)
            server.run(sockets=[sock])
        finally:
            sock.close()
        if not server.started:  # as uvicorn.run: a server that never started exits with 3
            raise typer.Exit(3)

    @app.command()
    @_errors
    def check(
        db: str = typer.Option(..., "--db", help="The store."),
        as_json: bool = typer.Option(False, "--json", help="Print the report as JSON."),
    ) -> None:
        """A store's health and what it holds, read without writing to the file.

        Exit status 0 when it is healthy, 1 when it has problems (each named), 2 when the
        file is missing or is not an actowl store.
        """
        from actowl.app.health import check_store

        report = check_store(db)
        if as_json:
            print_json(report)
        else:
            verdict = "healthy" if report["healthy"] else "PROBLEMS"
            out.print(f"{db}: {verdict}", highlight=False)
            for key in ("schema_version", "integrity", "writable", "scene", "objects", "owners",
                        "events", "answers_in_effect", "stale", "snapshot"):  # fmt: skip
                if key in report:
                    value = report[key]
                    if isinstance(value, dict):
                        value = ", ".join(f"{k} {v}" for k, v in value.items())
                    elif isinstance(value, list):
                        value = ", ".join(map(str, value))
                    out.print(f"  {key.replace('_', ' ')}: {value}", highlight=False)
            for line in report["notes"]:
                out.print(f"  note: {line}", highlight=False, soft_wrap=True)
            for line in report["problems"]:
                out.print(f"  problem: {line}", highlight=False, soft_wrap=True)
        if not report["healthy"]:
            raise typer.Exit(1)

    @app.command("export")
    @_errors
    def export_(
        db: str = typer.Option(..., "--db", help="The store."),
        out_: str = typer.Option(..., "--out", help="JSON file to write ('-' for stdout)."),
    ) -> None:
        """Write the store (scene, configuration, seed, the whole log) as JSON.

        The store is only read (an older version is not upgraded); the file is written whole
        or not at all (an existing one stays as it was when the write fails)."""
        from actowl.app.store import Store
        from actowl.files import WriteError, write_text

        store = Store.open(db, readonly=True)
        try:
            data = store.export()
        finally:
            store.close()
        if out_ == "-":
            print_json(data)
            return
        try:
            write_text(out_, json.dumps(data, indent=2, ensure_ascii=False) + "\n")
        except WriteError as exc:
            raise _usage(str(exc)) from None
        sys.stderr.write(f"actowl: wrote {len(data['events'])} event(s) to {out_}\n")

    @app.command("import")
    @_errors
    def import_(
        file: str = typer.Argument(..., help="A JSON file written by actowl export."),
        db: str = typer.Option(..., "--db", help="The store to create."),
        force: bool = typer.Option(False, "--force", help="Replace an existing store."),
    ) -> None:
        """Make a store from an export (refuses to overwrite one unless --force).

        The store is built beside --db and put in its place only when whole: a failure (a
        refused export, a full disk) leaves no file, or the old store as it was."""
        try:
            data = json.loads(Path(file).read_text("utf-8"))
        except FileNotFoundError:
            raise _usage(f"{file}: no such file") from None
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise _usage(f"{file}: not a JSON store export ({exc})") from None
        from actowl.app.store import Store

        store = Store.import_data(db, data, force=force)
        n = store.last_seq()
        store.close()
        sys.stderr.write(f"actowl: imported {len(data['events'])} event(s) into {db} ({n})\n")

    @app.command()
    @_errors
    def plot(
        db: str = typer.Option(..., "--db", help="The store."),
        out_: str = typer.Option("map.png", "--out", help="Image file (PNG, PDF or SVG)."),
        highlight: str | None = typer.Option(None, help="Ring this object."),
    ) -> None:
        """Draw the map (areas, furniture, objects coloured by their most probable owner)."""
        from actowl.app.mapplot import plot_map
        from actowl.files import WriteError

        scene, beliefs = stored_beliefs(db)
        if highlight is not None:
            known_object(scene, highlight, "--highlight")
        try:
            plot_map(scene, beliefs, out_, highlight=highlight)
        except WriteError as exc:
            raise _usage(str(exc)) from None
        except OSError as exc:
            raise _usage(f"{out_}: cannot write ({exc.strerror or exc})") from None
        sys.stderr.write(f"actowl: wrote {out_}\n")


def person_named(scene: Scene, name: str, where: str) -> str:
    """The owner a person's name on the command line stands for
    (:func:`~actowl.scenes.scene.owner_named`: any case, or an alias of the scene); refused
    naming the option ``where`` otherwise."""
    from actowl.scenes.scene import owner_named

    who = owner_named(scene, name)
    if who is None:
        raise _usage(f"{where}: {name!r} is not one of {', '.join(scene.owners)}")
    return who


def _at(value: str | None) -> Any:
    from actowl.app.events import parse_time

    return None if value is None else parse_time(value)


def known_object(scene: Scene, object_id: str, where: str) -> str:
    """``object_id`` when the scene has it; refused naming ``where`` (the option or command)
    and the nearest ids otherwise."""
    from actowl.cli.common import did_you_mean

    if object_id in scene.object_ids:
        return object_id
    hint = did_you_mean(object_id, list(scene.object_ids))
    raise _usage(f"{where}: unknown object {object_id!r}" + (f" ({hint})" if hint else ""))


def check_position(scene: Scene, x: float, y: float, area: str | None, where: str) -> None:
    """Refuse a position outside every area of a scene that has areas, or outside the area
    it is said to be in."""
    if not scene.areas:
        return
    if area is not None:
        named = {a.name: a for a in scene.areas}
        if area in named and not named[area].contains(x, y):
            box = ", ".join(f"{v:g}" for v in named[area].box)
            raise _usage(f"{where}: ({x:g}, {y:g}) is not inside the area {area} (box {box})")
        return
    if not any(a.contains(x, y) for a in scene.areas):
        names = ", ".join(a.name for a in scene.areas)
        raise _usage(
            f"{where}: ({x:g}, {y:g}) is outside every area of the scene ({names}); "
            "give a point inside one of them"
        )


def _stale_note(session: Any, object_id: str) -> str:
    st = session.stale().get(object_id)
    if st is None or st.word in (None, "unknown"):
        return ""
    return f" Its earlier answers are stale ({st.status}: {st.why}); it will be asked again."


def register_edit(app: typer.Typer) -> None:
    """``actowl edit add|move|remove|owner|policy``: scene edits and ownership changes."""
    edit = typer.Typer(
        cls=Group,
        help="Change the stored scene: objects added, moved or removed, and new owners.",
        no_args_is_help=True,
    )
    app.add_typer(edit, name="edit")
    at_help = "When it happened (ISO 8601, e.g. 2025-03-01T09:30Z; default now)."

    def session_for(db: str, backend: Any = "rules") -> Any:
        from actowl.app.session import Session

        store = open_store(db, None, create=False)
        lang = _backend(backend) if isinstance(backend, str) else backend
        return Session(store, lang)

    @contextmanager
    def editing(db: str, object_id: str, command: str) -> Iterator[Any]:
        """The session of an edit of a known object; the store is closed afterwards."""
        session = session_for(db)
        try:
            known_object(session.scene, object_id, command)
            yield session
        finally:
            session.store.close()

    def report(session: Any, event: Any, as_json: bool, message: str) -> None:
        if as_json:
            print_json(event.to_json())
        else:
            out.print(f"Event {event.seq}: {message}", highlight=False, soft_wrap=True)

    @edit.command("add")
    @_errors
    def edit_add(
        object_id: str = typer.Argument(..., help="The new object's id (unique)."),
        db: str = typer.Option(..., "--db", help="The store."),
        class_: str = typer.Option(..., "--class", help="Its class, e.g. Cup."),
        x: float = typer.Option(..., help="Position x (metres)."),
        y: float = typer.Option(..., help="Position y (metres)."),
        color: str | None = typer.Option(None, help="red blue yellow green black white"),
        size: str | None = typer.Option(None, help="large medium small"),
        shape: str | None = typer.Option(None, help="round square triangle"),
        area: str | None = typer.Option(None, help="The area it is in (fixes i_n)."),
        at: str | None = typer.Option(None, "--at", help=at_help),
        backend: str = typer.Option("rules", help="Language backend for a new class."),
        llm_timeout: float | None = typer.Option(None, "--llm-timeout", help=LLM_TIMEOUT_HELP),
        as_json: bool = typer.Option(False, "--json", help="Print the logged event."),
    ) -> None:
        """A new object appeared: it becomes a candidate for questions."""
        obj = {"id": object_id, "class": class_, "x": x, "y": y}
        for key, value in (("color", color), ("size", size), ("shape", shape), ("area", area)):
            if value is not None:
                obj[key] = value
        session = session_for(db, language_backend(backend, llm_timeout))
        try:
            check_position(session.scene, x, y, area, "edit add")
            event = session.add_object(obj, _at(at))
            report(session, event, as_json, f"added {object_id} ({class_}).")
        finally:
            session.store.close()

    @edit.command("move")
    @_errors
    def edit_move(
        object_id: str = typer.Argument(..., help="The object."),
        db: str = typer.Option(..., "--db", help="The store."),
        x: float = typer.Option(..., help="New position x (metres)."),
        y: float = typer.Option(..., help="New position y (metres)."),
        area: str | None = typer.Option(None, help="The area it is in now."),
        at: str | None = typer.Option(None, "--at", help=at_help),
        as_json: bool = typer.Option(False, "--json", help="Print the logged event."),
    ) -> None:
        """An object moved. A move to another area (or far) makes its answers stale."""
        with editing(db, object_id, "edit move") as session:
            check_position(session.scene, x, y, area, "edit move")
            event = session.move_object(object_id, x, y, area, _at(at))
            where = f" to {area}" if area else ""
            note = _stale_note(session, object_id)
            report(session, event, as_json, f"moved {object_id}{where} ({x:g}, {y:g}).{note}")

    @edit.command("remove")
    @_errors
    def edit_remove(
        object_id: str = typer.Argument(..., help="The object that is gone."),
        db: str = typer.Option(..., "--db", help="The store."),
        at: str | None = typer.Option(None, "--at", help=at_help),
        as_json: bool = typer.Option(False, "--json", help="Print the logged event."),
    ) -> None:
        """An object is gone: out of the questions, the ownership table and resolve."""
        with editing(db, object_id, "edit remove") as session:
            event = session.remove_object(object_id, _at(at))
            report(session, event, as_json, f"removed {object_id}.")

    @edit.command("owner")
    @_errors
    def edit_owner(
        object_id: str = typer.Argument(..., help="The object."),
        owner: str = typer.Argument(..., help="Its owner now: a name, 'shared' or a group."),
        db: str = typer.Option(..., "--db", help="The store."),
        by: str | None = typer.Option(None, "--by", help="Who says so (an owner)."),
        at: str | None = typer.Option(None, "--at", help=at_help),
        as_json: bool = typer.Option(False, "--json", help="Print the logged event."),
    ) -> None:
        """\"This is now Jiro's\": supersedes every earlier answer about the object."""
        word = owner.strip()
        if word.lower().endswith("'s"):
            word = word[:-2]
        with editing(db, object_id, "edit owner") as session:
            event = session.change_owner(object_id, word, by, owner, _at(at))
            report(session, event, as_json, f"{object_id} is now {event.data['owner']}'s.")

    @edit.command("seen")
    @_errors
    def edit_seen(
        object_id: str = typer.Argument(..., help="The object."),
        user: str = typer.Argument(..., help="Who was seen using it (an owner)."),
        db: str = typer.Option(..., "--db", help="The store."),
        at: str | None = typer.Option(None, "--at", help=at_help),
        as_json: bool = typer.Option(False, "--json", help="Print the logged event."),
    ) -> None:
        """Someone was seen using an object: weak evidence, never stronger than an answer."""
        with editing(db, object_id, "edit seen") as session:
            session.sync()
            event = session.store.record_use(object_id, user, seen_at=_at(at))
            session.sync()
            report(session, event, as_json, f"{user} was seen using {object_id}.")

    @edit.command("policy")
    @_errors
    def edit_policy(
        db: str = typer.Option(..., "--db", help="The store."),
        max_age_days: float | None = typer.Option(
            None, "--max-age-days", help="Answers older than this are stale (0: no limit)."
        ),
        move_distance: float | None = typer.Option(
            None, "--move-distance", help="Metres a move within an area may be (default 1.5)."
        ),
        forget_moved: bool | None = typer.Option(
            None, "--forget-moved/--keep-moved", help="Whether moves make answers stale."
        ),
    ) -> None:
        """Show or change when answers go stale (the log itself is never changed)."""
        if max_age_days is not None and max_age_days < 0:
            raise _usage("--max-age-days must be >= 0 (0 turns the age limit off)")
        if move_distance is not None and move_distance < 0:
            raise _usage("--move-distance must be >= 0")
        store = open_store(db, None, create=False)
        try:
            cfg = store.set_policy(
                forget_moved=forget_moved,
                move_distance=move_distance,
                max_age_days="keep" if max_age_days is None else (max_age_days or None),
            )
        finally:
            store.close()
        age = "none" if cfg.max_age_days is None else f"{cfg.max_age_days:g} days"
        moves = f"forget after a move to another area or > {cfg.move_distance:g} m"
        out.print(
            f"moves: {moves if cfg.forget_moved else 'keep answers'}; max age: {age}",
            highlight=False,
        )


def address(host: str, port: int) -> str:
    """``host:port``, with an IPv6 address in brackets."""
    name = host.strip().strip("[]")
    return f"[{name}]:{port}" if ":" in name else f"{name}:{port}"


def listen_socket(host: str, port: int) -> socket.socket:
    """A TCP socket bound to ``host:port`` for ``actowl serve``, bound as uvicorn binds its own.

    An address that cannot be taken (the port in use, a privileged port, an unknown host) is
    a :class:`UsageProblem` naming ``host:port`` and the cause.
    """
    from actowl.app.server import ACCEPT_BURST

    name = host.strip().strip("[]")
    sock = socket.socket(socket.AF_INET6 if ":" in name else socket.AF_INET, socket.SOCK_STREAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((name, port))
        # Listening before "serving ... on" is printed: a client that connects at once waits
        # in the queue instead of being refused while the server starts.
        sock.listen(ACCEPT_BURST)
    except OSError as exc:
        sock.close()
        cause = exc.strerror or str(exc) or type(exc).__name__
        if exc.errno == errno.EADDRINUSE:
            cause += " (another program listens there: stop it, or choose another --port)"
        raise UsageProblem(f"cannot listen on {address(host, port)}: {cause}") from None
    return sock


#: Longest token file read (a token is a line; anything longer is not one).
TOKEN_FILE_MAX = 4096


def read_token_file(path: str) -> str:
    """The token in ``path``: its text without the surrounding line end and spaces.

    Refused, as a usage error: a file that is missing or unreadable, empty, longer than
    :data:`TOKEN_FILE_MAX` bytes, not UTF-8, or that users other than its owner and group
    may read or write (``chmod o-rwx``; the token is a password). Spaces inside the token
    are refused by ``check_token`` after this."""
    import stat

    p = Path(path)
    try:
        mode = p.stat().st_mode
        if not stat.S_ISREG(mode):
            raise _usage(f"--token-file: {path} is not a file")
        if mode & stat.S_IRWXO:
            raise _usage(
                f"--token-file: {path} can be read or written by other users; chmod o-rwx {path}"
            )
        with p.open("rb") as f:
            data = f.read(TOKEN_FILE_MAX + 1)
    except FileNotFoundError:
        raise _usage(f"--token-file: {path}: no such file") from None
    except OSError as exc:
        raise _usage(f"--token-file: {path}: cannot read ({exc.strerror})") from None
    if len(data) > TOKEN_FILE_MAX:
        raise _usage(f"--token-file: {path} is longer than {TOKEN_FILE_MAX} bytes")
    try:
        text = data.decode("utf-8").strip()
    except UnicodeDecodeError:
        raise _usage(f"--token-file: {path} is not UTF-8 text") from None
    if not text:
        raise _usage(f"--token-file: {path} is empty")
    return text


def is_loopback(host: str) -> bool:
    """True for localhost and loopback addresses."""
    if host.strip().lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False

"""The ``actowl`` command line (docs/interface.md §2-4 and the commands built on them).

Every user mistake — a bad scene, an unknown option value, an answer naming an unknown
object — is reported as one line per problem on stderr with exit status 2, never a traceback.
JSON goes to stdout; progress and logs go to stderr.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from actowl.cli.common import (
    UsageProblem,
    app,
    choice,
    err,
    out,
    print_json,
    resolve_scene,
    user_errors,
)
from actowl.cli.options import learner_options
from actowl.cli.store import LLM_TIMEOUT_HELP, language_backend
from actowl.engine.settings import Settings

if TYPE_CHECKING:
    from actowl.scenes.scene import Scene


# -- the application's own options ----------------------------------------------------------
def package_version() -> str:
    """The installed package's version (its metadata), else the source's ``__version__``."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("actowl")
    except PackageNotFoundError:  # run from a source tree that is not installed
        from actowl import __version__

        return __version__


def _print_version(value: bool) -> None:
    if value:
        sys.stdout.write(f"actowl {package_version()}\n")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(
        False,
        "--version",
        is_eager=True,
        callback=_print_version,
        help="Print the version (actowl X.Y.Z) and exit.",
    ),
) -> None:
    from actowl.engine.heap import keep_freed_memory

    keep_freed_memory()  # the application's choice, made once per process (engine/heap.py)


# -- simulate -------------------------------------------------------------------------------
@app.command()
@user_errors
@learner_options()
def simulate(
    scene: str = typer.Argument(..., help="Scene file (YAML/JSON) or a bundled scene name."),
    method: str = typer.Option("actowl", help="actowl | ig-min | random | no-llm | llm-only"),
    trials: int = typer.Option(20, min=1, help="Number of trials."),
    seed: int = typer.Option(0, help="Master seed; each trial gets its own child seed."),
    max_questions: int | None = typer.Option(None, min=0, help="Stop after this many questions."),
    confidence: float | None = typer.Option(
        None,
        min=0.0,
        max=1.0,
        help="Stop when every remaining candidate's most probable owner has this probability.",
    ),
    reask_budget: float | None = typer.Option(
        None, min=0.0, help="Extra questions allowed for re-asks, as a fraction of the candidates."
    ),
    free_text: bool = typer.Option(
        True,
        "--free-text/--structured",
        help="The simulated user answers in words, understood by the language backend (default), "
        "or with structured owner names.",
    ),
    typo_rate: float = typer.Option(0.0, min=0.0, max=1.0, help="Simulated user: typo rate."),
    wrong_answer_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help="Simulated user: wrong-owner rate."
    ),
    unknown_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help='Simulated user: "I don\'t know" rate.'
    ),
    pronoun_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help='Simulated user: rate of "Ask Taro, it\'s theirs.".'
    ),
    alias_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help="Simulated user: rate of naming an owner by a scene alias."
    ),
    japanese_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help="Simulated user: rate of answers in Japanese."
    ),
    story_rate: float = typer.Option(
        0.0,
        min=0.0,
        max=1.0,
        help="Simulated user: rate of stories (\"It's Jiro's, no wait, Taro's.\", hand-overs).",
    ),
    foreign_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help="Simulated user: rate of answers in de/fr/es/zh/ko."
    ),
    defer_rate: float = typer.Option(
        0.0, min=0.0, max=1.0, help='Simulated user: rate of deferrals ("Ask Taro.").'
    ),
    confirm: bool = typer.Option(
        False, "--confirm", help="Ask \"So it's X's?\" of doubtful understandings, as ask does."
    ),
    backend: str = typer.Option("rules", help="Language backend (rules | openai)."),
    llm_timeout: float | None = typer.Option(None, "--llm-timeout", help=LLM_TIMEOUT_HELP),
    as_json: bool = typer.Option(False, "--json", help="Print exactly one JSON object on stdout."),
    settings: Settings = None,  # type: ignore[assignment]
) -> None:
    """Simulate question sessions with a user who answers from the ground truth."""
    from actowl.experiments.simulation import METHODS, UserModel
    from actowl.experiments.simulation import simulate as run

    choice(method, METHODS, "--method")
    sc = resolve_scene(scene)
    lang = language_backend(backend, llm_timeout)
    config = settings
    ablation = settings.ablation
    user = UserModel(
        free_text=free_text,
        typo_rate=typo_rate,
        wrong_answer_rate=wrong_answer_rate,
        unknown_rate=unknown_rate,
        pronoun_rate=pronoun_rate,
        alias_rate=alias_rate,
        japanese_rate=japanese_rate,
        story_rate=story_rate,
        foreign_rate=foreign_rate,
        defer_rate=defer_rate,
        confirm=confirm,
    )
    if alias_rate and not sc.aliases:
        raise UsageProblem(f"--alias-rate: scene {sc.name!r} declares no aliases to speak")
    styles = {"--pronoun-rate": pronoun_rate, "--alias-rate": alias_rate,
              "--japanese-rate": japanese_rate, "--story-rate": story_rate,
              "--foreign-rate": foreign_rate, "--defer-rate": defer_rate,
              "--confirm": float(confirm)}  # fmt: skip
    given = [name for name, rate in styles.items() if rate]
    if not free_text and given:
        raise UsageProblem(
            f"{', '.join(given)} shape(s) free-text answers; cannot act with --structured"
        )
    from actowl.cli.experiment import task_progress

    with task_progress(err) as bar:
        task = bar.add_task(f"{sc.name} / {method}", total=trials)
        summary, _ = run(
            sc,
            method,
            trials,
            seed,
            config,
            max_questions=max_questions,
            user=user,
            backend=lang,
            progress=lambda k: bar.advance(task, k),
            confidence=confidence,
            reask_budget=reask_budget,
        )
    if ablation is not None:
        summary["ablation"] = ablation
    if as_json:
        print_json(summary)
        return
    from rich.table import Table

    table = Table(
        title=f"{sc.name} — {method}{' / ' + ablation if ablation else ''}, {trials} trials, seed {seed}"
    )
    for col in ("step", "ARI mean", "ARI std", "accuracy", "asked"):
        table.add_column(col, justify="right")
    for row in summary["steps"]:
        table.add_row(
            str(row["step"]),
            f"{row['ari_mean']:.3f}",
            f"{row['ari_std']:.3f}",
            f"{row['accuracy_mean']:.3f}",
            str(row["asked"]),
        )
    out.print(table)


# -- ownership ------------------------------------------------------------------------------
def load_answers(path: str, scene: Scene, backend: Any) -> list[tuple[str, str]]:
    """Read an answers file (docs/interface.md §3): structured or free-text items, validated."""
    from actowl.scenes.scene import SceneError, normalise_owner, read_data_file

    data = read_data_file(path)
    if data is None:
        return []
    if not isinstance(data, list):
        raise SceneError([f"{path}: must hold a list of answers"])
    problems: list[str] = []
    out_: list[tuple[str, str]] = []
    ids = set(scene.object_ids)
    for j, item in enumerate(data):
        where = f"answers[#{j}]"
        if not isinstance(item, dict):
            problems.append(f"{where}: must be a mapping with 'object' and 'answer' or 'text'")
            continue
        oid = item.get("object")
        where = f"answers[{oid}]" if isinstance(oid, str) else where
        extra = set(item) - {"object", "answer", "text", "responder"}
        if extra:
            problems.append(f"{where}: unknown field(s) {', '.join(sorted(extra))}")
        if not isinstance(oid, str) or oid not in ids:
            problems.append(f"{where}.object: unknown object {oid!r}")
            continue
        if "answer" in item:
            try:
                out_.append((oid, normalise_owner(scene, str(item["answer"]))))
            except SceneError:
                problems.append(
                    f"{where}.answer: {item['answer']!r} is not an owner of this scene (nor 'shared')"
                )
        elif "text" in item:
            responder = item.get("responder")
            if responder is not None and responder not in scene.owners:
                problems.append(f"{where}.responder: {responder!r} is not in owners")
                continue
            groups = {"groups": tuple(scene.group_labels)} if scene.group_labels else {}
            result = backend.understand(
                "", str(item["text"]), responder, scene.owners, scene.relations, **groups
            )
            if result.owner != "unknown":
                out_.append((oid, result.owner))
        else:
            problems.append(f"{where}: needs 'answer' (an owner or shared) or 'text'")
    if problems:
        raise SceneError(problems)
    return out_


@app.command()
@user_errors
@learner_options()
def ownership(
    scene: str = typer.Argument(..., help="Scene file or bundled scene name."),
    answers: str | None = typer.Option(None, help="YAML/JSON list of answers."),
    seed: int = typer.Option(0),
    preclassify: bool = typer.Option(
        True,
        "--preclassify/--no-preclassify",
        help="Apply the shared/owned pre-classification (as the actowl method).",
    ),
    backend: str = typer.Option("rules", help="Language backend (rules | openai)."),
    llm_timeout: float | None = typer.Option(None, "--llm-timeout", help=LLM_TIMEOUT_HELP),
    as_json: bool = typer.Option(False, "--json"),
    settings: Settings = None,  # type: ignore[assignment]
) -> None:
    """What the model believes about every object's owner, given some answers."""
    from actowl.engine.learner import Learner
    from actowl.experiments.simulation import class_priors

    sc = resolve_scene(scene)
    lang = language_backend(backend, llm_timeout)
    items = load_answers(answers, sc, lang) if answers else []
    learner = Learner(sc, settings, seed)
    if preclassify:
        learner.preclassify(class_priors(sc, lang))
    if sc.profiles:
        from actowl.language.profiles import apply_profiles

        apply_profiles(learner, lang)
    for oid, word in items:
        learner.tell(oid, word)
    beliefs = learner.ownership()
    data = {
        "scene": sc.name,
        "objects": [
            {
                "id": oid,
                "owner": b.owner,
                "confidence": round(b.confidence, 6),
                "probabilities": {w: round(p, 6) for w, p in b.probabilities.items()},
            }
            for oid, b in beliefs.items()
        ],
    }
    if as_json:
        print_json(data)
        return
    from rich.table import Table

    table = Table(title=f"{sc.name}: ownership after {len(items)} answer(s)")
    table.add_column("object")
    table.add_column("class")
    table.add_column("owner")
    table.add_column("confidence", justify="right")
    from actowl.app.status import verdict

    for obj in sc.objects:
        b = beliefs[obj.id]
        table.add_row(obj.id, obj.class_, verdict(b.probabilities), f"{b.confidence:.2f}")
    out.print(table)


@app.command()
@user_errors
def interpret(
    scene: str = typer.Argument(..., help="Scene file or bundled scene name (owners, relations)."),
    text: str | None = typer.Argument(None, help="The answer to interpret."),
    responder: str | None = typer.Option(None, help="Who is answering (an owner)."),
    question: str = typer.Option(
        "", help="The question that was asked (context for LLM backends)."
    ),
    batch: bool = typer.Option(
        False, "--batch", help='Read JSON lines {"text": ..., "responder": ...} from stdin.'
    ),
    backend: str = typer.Option("rules", help="Language backend (rules | openai)."),
    llm_timeout: float | None = typer.Option(None, "--llm-timeout", help=LLM_TIMEOUT_HELP),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """How an answer is understood: an owner, shared, or unknown."""
    sc = resolve_scene(scene)
    lang = language_backend(backend, llm_timeout)

    def check_responder(who: Any, where: str) -> str | None:
        if who is None:
            return None
        if not isinstance(who, str) or who not in sc.owners:
            raise UsageProblem(
                f"{where}responder: {who!r} is not in owners ({', '.join(sc.owners)})"
            )
        return who

    def check_text(answer: str, where: str) -> str:
        if not answer.strip():
            raise UsageProblem(f"{where}the answer text is empty: give what was answered")
        return answer

    def one(answer: str, who: str | None, q: str) -> dict[str, Any]:
        groups: dict[str, Any] = {"groups": tuple(sc.group_labels)} if sc.group_labels else {}
        if sc.aliases:
            groups["aliases"] = sc.aliases
        result = lang.understand(q, answer, who, sc.owners, sc.relations, **groups)
        return result.to_json()

    if not batch:
        if text is None:
            raise UsageProblem("give the answer text, or --batch to read JSON lines from stdin")
        check_text(text, "")
        who = check_responder(responder, "--")
        result = one(text, who, question)
        if who is None and result["owner"] == "unknown":
            # An answer that is understood once someone answers it ("mine", "my dad's")
            # cannot be interpreted without --responder: say so instead of "unknown".
            if any(one(text, o, question)["owner"] != "unknown" for o in sc.owners):
                raise UsageProblem(
                    f"{text!r} speaks of whoever answers: give --responder ({', '.join(sc.owners)})"
                )
        if as_json:
            sys.stdout.write(json.dumps(result, ensure_ascii=False) + "\n")
        else:
            out.print(f"{result['owner']} (confidence {result['confidence']:.2f})")
        return
    if text is not None:
        raise UsageProblem("--batch reads answers from stdin; do not also give TEXT")
    for number, line in enumerate(sys.stdin, start=1):
        if not line.strip():
            continue
        try:
            item = json.loads(line)
        except json.JSONDecodeError as exc:
            raise UsageProblem(f"stdin line {number}: not valid JSON ({exc.msg})") from None
        if not isinstance(item, dict) or not isinstance(item.get("text"), str):
            raise UsageProblem(f'stdin line {number}: expected {{"text": ..., "responder": ...}}')
        check_text(item["text"], f"stdin line {number}: ")
        who = check_responder(item.get("responder", responder), f"stdin line {number}: ")
        result = one(item["text"], who, str(item.get("question", question)))
        sys.stdout.write(json.dumps(result, ensure_ascii=False) + "\n")
        sys.stdout.flush()


@app.command()
@user_errors
def generate(
    out_path: Path = typer.Argument(
        ..., metavar="OUT", help="Scene file to write (.yaml or .json)."
    ),
    kind: str = typer.Option("household", help="household | laboratory"),
    owners: int = typer.Option(3, min=1, help="Number of owners."),
    objects: int = typer.Option(12, min=1, help="Number of objects."),
    seed: int = typer.Option(0, help="Seed of the generator."),
    color_strength: float = typer.Option(
        0.8, min=0.0, max=1.0, help="Probability that an owned object has its owner's colour."
    ),
    inconsistency: float = typer.Option(
        0.1, min=0.0, max=1.0, help="Fraction of owned objects placed outside their owner's area."
    ),
    shared_fraction: float = typer.Option(
        0.25, min=0.0, max=1.0, help="Fraction of shared objects."
    ),
    name: str | None = typer.Option(None, help="Scene name (default from the parameters)."),
    group_fraction: float = typer.Option(
        0.0, min=0.0, max=1.0, help="Fraction of owned objects owned by a pair of owners."
    ),
    profiles: str = typer.Option(
        "none",
        help="Owner profiles: none | informative | uninformative | misleading (docs/profiles.md).",
    ),
    profile_break: float | None = typer.Option(
        None,
        min=0.0,
        max=1.0,
        help="With --profiles: share of owned objects whose class breaks the pattern "
        "(default 0.2).",
    ),
    embeddings: str | None = typer.Option(
        None, help="Give objects embeddings: owner (they carry the owner) | noise."
    ),
    embedding_dim: int | None = typer.Option(
        None, help="Dimension of the embeddings (default 64; needs --embeddings)."
    ),
    embedding_signal: float | None = typer.Option(
        None,
        help="Spread of the owners' styles against unit noise (default 0.5; needs "
        "--embeddings owner).",
    ),
) -> None:
    """Write a procedurally generated household or laboratory scene."""
    from actowl.scenes.generate import (
        PROFILE_BREAK,
        PROFILE_KINDS,
        generate_scene,
        profile_roles,
        write_scene,
    )

    choice(kind, ("household", "laboratory"), "--kind")
    choice(profiles, PROFILE_KINDS, "--profiles")
    if profile_break is not None and profiles == "none":
        raise UsageProblem(
            "--profile-break: needs --profiles informative, uninformative or misleading"
        )
    if profiles != "none" and owners > len(profile_roles()):
        raise UsageProblem(
            f"--profiles: at most {len(profile_roles())} --owners (one role of the profile "
            f"table each), not {owners}"
        )
    data = generate_scene(
        kind,
        owners=owners,
        objects=objects,
        seed=seed,
        color_strength=color_strength,
        inconsistency=inconsistency,
        shared_fraction=shared_fraction,
        name=name,
        group_fraction=group_fraction,
        profiles=profiles,
        profile_break=PROFILE_BREAK if profile_break is None else profile_break,
        embeddings=embeddings,
        embedding_dim=embedding_dim,
        embedding_signal=embedding_signal,
    )
    path = write_scene(data, out_path)
    err.print(f"wrote {path} ({owners} owners, {objects} objects)", highlight=False)


@app.command()
@user_errors
def scenes() -> None:
    """List the bundled scenes."""
    from actowl.scenes.bundled import bundled_scenes
    from actowl.scenes.scene import load_scene

    for name, path in bundled_scenes().items():
        sc = load_scene(path)
        out.print(
            f"{name}\t{len(sc.owners)} owners, {len(sc.objects)} objects, {len(sc.classes)} classes"
        )


def _register_commands() -> None:
    """Commands that live beside their concept: the experiments, the store and its interfaces."""
    from actowl.cli.benchmark import register as register_benchmark
    from actowl.cli.experiment import register as register_experiment
    from actowl.cli.observe import register as register_observe
    from actowl.cli.store import register as register_store

    register_experiment(app)
    register_store(app)
    register_benchmark(app)
    register_observe(app)


_register_commands()


def main() -> None:
    """Entry point of the ``actowl`` console script."""
    from actowl.cli.common import run_app

    sys.exit(run_app())


if __name__ == "__main__":
    main()

"""The ``actowl experiment`` command (registered on the main typer app)."""

from __future__ import annotations

import os
import shlex
import signal
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

import typer

from actowl.cli.common import err, fail, user_errors
from actowl.cli.options import learner_options
from actowl.engine.settings import Settings, option_name


def _command_line(
    names: list[str],
    *,
    trials: int | None,
    out: Path,
    seed: int,
    workers: int,
    backend: str,
    scheduler: str | None,
    particles: int,
    methods: str | None,
    max_questions: int | None,
    timing: bool,
    settings: Settings | None = None,
) -> str:
    parts = ["actowl", "experiment", *names]
    if trials is not None:
        parts += ["--trials", str(trials)]
    parts += ["--out", str(out)]
    if seed != 0:
        parts += ["--seed", str(seed)]
    parts += ["--workers", str(workers)]
    if backend != "loky":
        parts += ["--backend", backend]
    if scheduler:
        parts += ["--scheduler", scheduler]
    if particles != 100:
        parts += ["--particles", str(particles)]
    if methods:
        parts += ["--methods", methods]
    for name, value in (settings.changed() if settings else {}).items():
        if name != "particles":
            parts += [option_name(name), str(value)]
    if max_questions is not None:
        parts += ["--max-questions", str(max_questions)]
    if not timing:
        parts.append("--no-timing")
    return shlex.join(parts)


@dataclass
class _Count:
    completed: float = 0.0
    total: float | None = None


class _NoBar:
    """The progress bar's interface (its tasks counted), showing nothing: ``console`` is not
    a terminal."""

    def __init__(self) -> None:
        self.tasks: list[_Count] = []

    def __enter__(self) -> _NoBar:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def add_task(self, description: str, total: float | None = None, **fields: Any) -> int:
        self.tasks.append(_Count(total=total))
        return len(self.tasks) - 1

    def advance(self, task: int, advance: float = 1) -> None:
        self.tasks[task].completed += advance

    def update(
        self,
        task: int,
        *,
        advance: float | None = None,
        completed: float | None = None,
        total: float | None = None,
        **fields: Any,
    ) -> None:
        count = self.tasks[task]
        if total is not None:
            count.total = total
        if completed is not None:
            count.completed = completed
        if advance is not None:
            count.completed += advance


def task_progress(console: Any) -> Any:
    """The progress bar of a long run on ``console``, only when it is a terminal.

    Off a terminal nothing is drawn, not even the newline that rich's disabled bar printed
    when it stopped (before rich 14.3), which put an empty line before an error message.
    """
    if not console.is_terminal:
        return _NoBar()
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    )


class ProgressLines:
    """A progress line on any stream (a log, a pipe, CI): ``k/n trials, elapsed, left``.

    Written when the share done crosses the next tenth, and at most every ``every`` seconds
    otherwise; off when the rich progress bar is shown instead (a terminal).
    """

    def __init__(self, stream: Any, enabled: bool, every: float = 30.0):
        self.stream, self.enabled, self.every = stream, enabled, every
        self.total = self.done = 0
        self.t0 = self.last = 0.0

    def start(self, total: int) -> None:
        import time

        self.total, self.done = total, 0
        self.t0 = self.last = time.perf_counter()
        if self.enabled:
            self.stream.write(f"actowl: {total} trials to run\n")
            self.stream.flush()

    def advance(self, what: str) -> None:
        import time

        self.done += 1
        if not self.enabled or not self.total:
            return
        now = time.perf_counter()
        tenth = self.done * 10 // self.total > (self.done - 1) * 10 // self.total
        if not tenth and now - self.last < self.every:
            return
        self.last = now
        elapsed = now - self.t0
        left = elapsed / self.done * (self.total - self.done)
        self.stream.write(
            f"actowl: {self.done}/{self.total} trials ({what}), {elapsed:.0f} s elapsed, "
            f"about {left:.0f} s left\n"
        )
        self.stream.flush()


class Stop:
    """SIGINT and SIGTERM while a run command works: both take the path Ctrl-C takes.

    The first of them raises KeyboardInterrupt in the command's process, wherever it is; the
    executor (:func:`actowl.experiments.harness.execute`) then stops the run, terminates its
    worker processes and returns the finished trials, which the command writes, marked
    incomplete. Later signals are ignored, so that nothing cuts that short. After
    :meth:`settle` (every trial done) signals are ignored too: the complete results are being
    written. Worker processes are left to their own handlers (the default actions): a process
    forked from this one gets the previous handler back and the signal again.

    ``status`` is the exit status of a stopped run, 128 + the signal's number as a shell
    reports a process a signal ended: 130 for SIGINT (Ctrl-C), 143 for SIGTERM.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.signum: int | None = None
        self.armed = True
        self._pid = os.getpid()
        self._previous: dict[int, Any] = {}

    @property
    def status(self) -> int:
        return 128 + (self.signum if self.signum is not None else signal.SIGINT)

    def settle(self) -> None:
        """Every trial is done (call it with the last one): a signal no longer stops anything."""
        self.armed = False

    def install(self) -> None:
        self._previous = {s: signal.signal(s, self._handle) for s in self.SIGNALS}

    def restore(self) -> None:
        for s, handler in self._previous.items():
            signal.signal(s, handler)

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if os.getpid() != self._pid:  # a forked process: as if this handler were not there
            self.restore()
            os.kill(os.getpid(), signum)
            return
        if self.armed:
            self.armed = False
            self.signum = signum
            raise KeyboardInterrupt


@contextmanager
def stopping(stop: Stop) -> Iterator[Stop]:
    """``stop``'s handlers for the block (the previous ones back after it).

    A stop that interrupts the block outside the executor's run (while a cluster starts, say)
    ends the command with ``actowl: error: interrupted`` and :attr:`Stop.status`.
    """
    stop.install()
    try:
        yield stop
    except KeyboardInterrupt:
        stop.armed = False
        fail("interrupted", code=stop.status)
    finally:
        stop.restore()


def check_run_options(
    *,
    workers: int,
    trials: int | None,
    particles: int,
    backend: str,
    scheduler: str | None,
    out: Path,
) -> None:
    """The checks every parallel run command makes: a one-line error and exit 2 for each."""

    if workers < 1:
        fail("--workers must be at least 1")
    if trials is not None and trials < 1:
        fail("--trials must be at least 1")
    if particles < 1:
        fail("--particles must be at least 1")
    if backend not in ("loky", "dask"):
        fail(f"--backend: {backend!r} is not one of loky, dask")
    if scheduler and backend != "dask":
        fail("--scheduler needs --backend dask")
    if out.exists() and not out.is_dir():
        fail(f"--out: {out} exists and is not a directory")


def register(app: typer.Typer) -> None:
    """Add the ``experiment`` command to ``app``."""

    @app.command()
    @user_errors
    @learner_options(exclude=("ablation",))
    def experiment(
        names: list[str] = typer.Argument(..., help="exp1 | exp2 | exp3 | all (several allowed)."),
        trials: int | None = typer.Option(
            None, help="Trials per experiment (default: the paper's 20, 20, 10)."
        ),
        out: Path = typer.Option(Path("results"), help="Directory for the report and data."),
        seed: int = typer.Option(0, help="Master seed; trial seeds are spawned from it."),
        workers: int = typer.Option(1, help="Parallel worker processes."),
        backend: str = typer.Option("loky", help="loky (local processes) | dask"),
        scheduler: str | None = typer.Option(
            None, help="Dask scheduler address (tcp://host:8786); default: a LocalCluster."
        ),
        methods: str | None = typer.Option(
            None,
            help="Comma-separated: actowl, ig-min, random, no-llm, llm-only, color-only, "
            "position-only, attribute-only (default: all).",
        ),
        max_questions: int | None = typer.Option(
            None, help="Stop every trial after this many questions."
        ),
        timing: bool = typer.Option(
            True, "--timing/--no-timing", help="Record wall-clock times (off: deterministic files)."
        ),
        settings: Settings = None,  # type: ignore[assignment]
    ) -> None:
        """Reproduce the paper's experiments: figures, tables and report.md in --out.

        The learner options apply to the model-based methods (ActOwL, No-LLM and the
        ablations; IG-min and Random are selectors themselves, LLM-only builds no learner).
        """
        from actowl.experiments.harness import (
            dask_client,
            parse_experiments,
            parse_variants,
            run_experiments,
        )
        from actowl.experiments.report import JSON_LIMIT, write_outputs

        keys = parse_experiments(names)
        variants = parse_variants(methods)
        particles = settings.particles
        check_run_options(
            workers=workers,
            trials=trials,
            particles=particles,
            backend=backend,
            scheduler=scheduler,
            out=out,
        )
        if max_questions is not None and max_questions < 0:
            fail("--max-questions must be at least 0")
        command = _command_line(
            names,
            trials=trials,
            out=out,
            seed=seed,
            workers=workers,
            backend=backend,
            scheduler=scheduler,
            particles=particles,
            methods=methods,
            max_questions=max_questions,
            timing=timing,
            settings=settings,
        )
        progress = task_progress(err)
        lines = ProgressLines(sys.stderr, enabled=not err.is_terminal)
        state: dict[str, Any] = {}
        stop = Stop()

        def on_start(n: int) -> None:
            state["task"] = progress.add_task("trials", total=n)
            lines.start(n)

        def on_done(rec: dict[str, Any]) -> None:
            what = f"{rec['experiment']} {rec['variant']}"
            progress.update(state["task"], advance=1, description=what)
            lines.advance(what)
            if lines.done == lines.total:
                stop.settle()

        with stopping(stop):
            with dask_client(backend, scheduler, workers) as client, progress:
                doc = run_experiments(
                    keys,
                    seed=seed,
                    trials=trials,
                    variants=variants,
                    particles=particles,
                    max_questions=max_questions,
                    settings=settings,
                    workers=workers,
                    backend=backend,
                    scheduler=scheduler,
                    client=client,
                    on_start=on_start,
                    on_done=on_done,
                )
            if backend == "dask" and "execution" in doc:
                doc["execution"]["backend"] = "dask"
            written = write_outputs(doc, out, command=command, timing=timing, json_limit=JSON_LIMIT)
        if "json" not in written:
            sys.stderr.write(
                f"actowl: results.json would exceed {JSON_LIMIT} bytes; wrote results.csv only\n"
            )
        report = written["report"]
        if not doc["complete"]:
            fin = sum(e["finished"] for e in doc["experiments"].values())
            total = sum(e["expected"] for e in doc["experiments"].values())
            sys.stderr.write(
                f"actowl: interrupted: kept {fin} of {total} finished trials; "
                f"partial report: {report}\n"
            )
            raise typer.Exit(stop.status)
        ex = doc.get("execution", {})
        secs, cpu = ex.get("total_seconds"), ex.get("cpu_seconds")
        took = f" ({secs:.1f} s wall" if secs is not None else ""
        took += (f", {cpu:.1f} CPU-s)" if cpu is not None else ")") if took else ""
        sys.stdout.write(f"report: {report}{took}\n")

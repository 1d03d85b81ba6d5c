"""``actowl benchmark``: the generated suite (:mod:`actowl.experiments.benchmark`) as a command."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from actowl.cli.common import err, fail, user_errors
from actowl.cli.options import learner_options
from actowl.engine.settings import Settings
from actowl.experiments.variants import TAU, VARIANTS


# -- the command ----------------------------------------------------------------------------
def register(app: Any) -> None:
    """Add the ``benchmark`` command to the typer ``app``."""
    import typer

    @app.command()
    @user_errors
    @learner_options(include=("particles",), presets=False)
    def benchmark(
        out: Path = typer.Option(Path("benchmark"), help="Directory for the report and data."),
        quick: bool = typer.Option(False, "--quick", help="A tiny subset (2 scenes, 1 trial)."),
        seed: int = typer.Option(0, help="Master seed; trial seeds are spawned from it."),
        variants: str | None = typer.Option(
            None, help=f"Comma-separated, among {', '.join(VARIANTS)} (default: all available)."
        ),
        trials: int | None = typer.Option(
            None, help="Trials per scene (default: 3, 2 for the large scenes)."
        ),
        tau: float = typer.Option(TAU, help="τ of the confidence stop."),
        workers: int | None = typer.Option(None, help="Worker processes (default: every CPU)."),
        backend: str = typer.Option("loky", help="loky (local processes) | dask"),
        scheduler: str | None = typer.Option(
            None, help="Dask scheduler address (tcp://host:8786); default: a LocalCluster."
        ),
        timing: bool = typer.Option(
            True, "--timing/--no-timing", help="Record wall-clock times (off: deterministic files)."
        ),
        profiles: bool = typer.Option(
            True,
            "--profiles/--no-profiles",
            help="Also run the households whose owners have profiles, with and without them "
            "(docs/profiles.md).",
        ),
        settings: Settings = None,  # type: ignore[assignment]
    ) -> None:
        """Benchmark the paper's method against the project's variants on generated scenes.

        Each variant is a set of learner settings (--variants); --particles applies to every
        variant.
        """
        import shlex
        import sys

        from actowl.cli.experiment import Stop, check_run_options, stopping, task_progress
        from actowl.experiments.benchmark import parse_variants, run_benchmark
        from actowl.experiments.benchmark_report import write_outputs
        from actowl.experiments.harness import cpu_count, dask_client

        particles = settings.particles
        n_workers = cpu_count() if workers is None else workers
        check_run_options(
            workers=n_workers,
            trials=trials,
            particles=particles,
            backend=backend,
            scheduler=scheduler,
            out=out,
        )
        if not 0.0 < tau <= 1.0:
            fail("--tau must be in (0, 1]")
        names = parse_variants(variants)
        parts = ["actowl", "benchmark", "--out", str(out)]
        if quick:
            parts.append("--quick")
        for flag, value, default in (
            ("--seed", seed, 0),
            ("--variants", variants, None),
            ("--trials", trials, None),
            ("--particles", particles, 100),
            ("--tau", tau, TAU),
            ("--backend", backend, "loky"),
            ("--scheduler", scheduler, None),
        ):
            if value != default:
                parts += [flag, str(value)]
        if not timing:
            parts.append("--no-timing")
        if not profiles:
            parts.append("--no-profiles")
        progress = task_progress(err)
        state: dict[str, Any] = {}
        stop = Stop()

        def on_start(n: int) -> None:
            state["task"] = progress.add_task("benchmark", total=n)

        def on_done(rec: dict[str, Any]) -> None:
            progress.update(
                state["task"], advance=1, description=f"{rec['scene']} {rec['variant']}"
            )
            done = int(progress.tasks[0].completed)
            total = int(progress.tasks[0].total or 1)
            if not err.is_terminal:  # a log: one line per 5 % of the tasks
                if done == total or done % max(total // 20, 1) == 0:
                    sys.stderr.write(f"actowl: benchmark: {done}/{total} tasks\n")
                    sys.stderr.flush()
            if done == total:
                stop.settle()

        with stopping(stop):  # SIGINT and SIGTERM alike: the finished tasks are kept
            with dask_client(backend, scheduler, n_workers) as client, progress:
                doc = run_benchmark(
                    quick=quick,
                    seed=seed,
                    variants=names,
                    trials=trials,
                    particles=particles,
                    tau=tau,
                    workers=n_workers,
                    backend=backend,
                    scheduler=scheduler,
                    client=client,
                    on_start=on_start,
                    on_done=on_done,
                    profiles=profiles,
                )
            written = write_outputs(doc, out, command=shlex.join(parts), timing=timing)
        report = written["report"]
        if not doc["complete"]:
            sys.stderr.write(
                f"actowl: interrupted: kept {doc['finished']} of {doc['expected']} finished "
                f"trials; partial report: {report}\n"
            )
            raise typer.Exit(stop.status)
        secs = doc.get("execution", {}).get("total_seconds")
        took = f" ({secs:.1f} s)" if secs is not None else ""
        sys.stdout.write(f"report: {report}{took}\n")

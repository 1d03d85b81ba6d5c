"""Start-up cost of the command line and the library, and which heavy packages each path loads.

Every command runs in a fresh process, the commands taking turns ``--repeat`` times (so that a
change of the machine's load touches them alike); the script prints the median wall time and
the median CPU time (user + system of the child, which a busy machine inflates less than the
wall time) against the target of issue #14 (``import actowl`` ≤ 0.2 s, ``actowl --help`` ≤
0.3 s; every other ``--help`` is held to the same 0.3 s), the same medians of what the command
line is built on (Python itself, typer, typer's rich help, the pydantic adapter typer builds
for a subcommand's parameters) and of reading the installed selector plugins, then the heavy
packages each path imported.

The children may write bytecode caches (``PYTHONDONTWRITEBYTECODE`` is dropped from their
environment, as after a normal install), so that the source is not compiled in every run.
``TYPER_USE_RICH=0`` in the environment times click's plain help instead of typer's rich one.

    python benchmarks/bench_startup.py [--repeat 15]
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _startup_probe():
    """The test suite's probe of heavy imports (tests/test_startup.py), loaded from its file,
    so the script reports a package as loaded exactly when the test does."""
    spec = importlib.util.spec_from_file_location(
        "startup_probe", ROOT / "tests" / "test_startup.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.heavy_loaded


#: The ``actowl`` console script beside this Python (as installed by pip), else ``-m``.
_SCRIPT = Path(sys.executable).with_name("actowl")
ACTOWL = [str(_SCRIPT)] if _SCRIPT.exists() else [sys.executable, "-m", "actowl.cli"]

#: name -> (command, target seconds)
CASES: dict[str, tuple[list[str], float]] = {
    "import actowl": ([sys.executable, "-c", "import actowl"], 0.2),
    "actowl --help": ([*ACTOWL, "--help"], 0.3),
    "actowl simulate --help": ([*ACTOWL, "simulate", "--help"], 0.3),
    "actowl experiment --help": ([*ACTOWL, "experiment", "--help"], 0.3),
    "actowl benchmark --help": ([*ACTOWL, "benchmark", "--help"], 0.3),
    "actowl ask --help": ([*ACTOWL, "ask", "--help"], 0.3),
    "actowl edit add --help": ([*ACTOWL, "edit", "add", "--help"], 0.3),
}

#: What the command line is built on, timed alike: the floor under the figures above.
FLOOR: dict[str, list[str]] = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "import typer": [sys.executable, "-c", "import typer"],
    "import typer.rich_utils": [sys.executable, "-c", "import typer.rich_utils"],
    "pydantic TypeAdapter(bool)": [
        sys.executable,
        "-c",
        "from pydantic import TypeAdapter; TypeAdapter(bool)",
    ],
    "read the installed plugins": [
        sys.executable,
        "-c",
        "from importlib import metadata; metadata.entry_points(group='actowl.selectors')",
    ],
}

#: Which heavy packages a path loads: each snippet prints the top-level packages it imported.
_RUN = (
    "import contextlib, io\nimport actowl.cli.main\nfrom actowl.cli.common import run_app\n"
    "with contextlib.redirect_stdout(io.StringIO()):\n    run_app({args!r})"
)
PROBES = {
    "import actowl": "import actowl",
    "import actowl.cli.main": "import actowl.cli.main",
    "actowl --help": _RUN.format(args=["--help"]),
    "actowl simulate --help": _RUN.format(args=["simulate", "--help"]),
    "actowl benchmark --help": _RUN.format(args=["benchmark", "--help"]),
    "simulate (library)": "import actowl.experiments.simulation",
    "learner": "import actowl.engine.learner",
}


#: The children's environment: this one, bytecode caches allowed.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run_once(cmd: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of one run of ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=ENV)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    commands = {name: cmd for name, (cmd, _) in CASES.items()} | FLOOR
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in commands}
    for cmd in commands.values():  # warm the file cache and the .pyc files
        run_once(cmd)
    for _ in range(args.repeat):
        for name, cmd in commands.items():
            runs[name].append(run_once(cmd))
    env_note = (
        f"{os.cpu_count()} CPUs, load average {load_before:.2f} before, "
        f"{os.getloadavg()[0]:.2f} after"
    )
    print(f"# start-up, median of {args.repeat} runs ({env_note})")
    print(f"{'command':28s} {'wall s':>8s} {'CPU s':>8s} {'target':>7s}  within (wall, CPU)")
    for name, (_, target) in CASES.items():
        wall = statistics.median(w for w, _ in runs[name])
        cpu = statistics.median(c for _, c in runs[name])
        verdict = ", ".join("yes" if t <= target else "NO" for t in (wall, cpu))
        print(f"{name:28s} {wall:8.3f} {cpu:8.3f} {target:7.2f}  {verdict}")
    print("\n# what the command line is built on, and reading the installed plugins")
    for name in FLOOR:
        wall = statistics.median(w for w, _ in runs[name])
        cpu = statistics.median(c for _, c in runs[name])
        print(f"{name:28s} {wall:8.3f} {cpu:8.3f}")
    print("\n# heavy packages loaded")
    heavy_loaded = _startup_probe()
    for name, snippet in PROBES.items():
        print(f"{name:28s} {', '.join(heavy_loaded(snippet)) or '-'}")


if __name__ == "__main__":
    main()

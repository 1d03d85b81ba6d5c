"""Mutation testing of the method's code: does the test suite notice when a formula changes?

Run:  python benchmarks/mutation.py [--jobs 2] [--only NAME ...] [--package app ...] [--list]
                                     [--timeout 300] [--out docs/results/mutation/output.txt]

Each mutant in ``benchmarks/mutants.toml`` names a file under ``src/actowl/``, a snippet that
must occur in it exactly once, its replacement and the reason the change is wrong. For every
mutant the script copies the repository's ``src/`` to a temporary folder, applies the
mutation there, and runs a subset of the tests (``-x -q``, with a time limit; the tests are
copied too, so that the repository may change meanwhile) against the copy: ``PYTHONPATH`` puts the copy first and a small pytest plugin checks that
``actowl.__file__`` is inside it before any test runs. A mutant is *killed* when a test
fails, *survived* when all pass, *timeout* when the limit is hit (counted as killed: the
change made the code hang). A snippet that is missing or occurs more than once makes the
script refuse to run (the list must be updated after a refactor), never skip silently.
Before the mutants the unmutated copy must pass the same tests (every test file any of
the selected mutants runs).

``--package NAME`` (repeatable) runs only the mutants of that package, the first folder under
``src/actowl/`` (``scenes``, ``core``, ``policies``, ``engine``, ``language``, ``app``, ...);
``--only NAME`` picks mutants by name (both given: the mutants that match both).

Prints one row per mutant, then the kill rate per module, per package and overall. The
repository is never modified.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MUTANTS = Path(__file__).resolve().parent / "mutants.toml"
#: The tests each mutant runs, fastest first so that a kill comes early with -x.
DEFAULT_TESTS = (
    "tests/test_model.py",
    "tests/test_paper_guards.py",
    "tests/test_filter.py",
    "tests/test_filter_reduce.py",
    "tests/test_readout.py",
    "tests/test_selection.py",
    "tests/test_calibration.py",
    "tests/test_learner.py",
    "tests/test_relevance.py",
    "tests/test_predictive.py",
)
#: Tests closest to each file run first.
FIRST = {
    "core/model.py": ("tests/test_model.py",),
    "core/filter.py": ("tests/test_filter.py", "tests/test_paper_guards.py"),
    "core/reduce.py": ("tests/test_filter_reduce.py",),
    "core/predictive.py": (
        "tests/test_readout.py",
        "tests/test_selection.py",
        "tests/test_predictive.py",
    ),
    "policies/selection.py": ("tests/test_selection.py",),
    "policies/relevance.py": ("tests/test_relevance.py",),
    "policies/calibration.py": ("tests/test_calibration.py",),
    "engine/learner.py": ("tests/test_paper_guards.py", "tests/test_learner.py"),
    "engine/settings.py": ("tests/test_paper_guards.py",),
    "scenes/scene.py": ("tests/test_mutation_kills_scenes.py", "tests/test_bundled_scenes.py"),
    "scenes/generate.py": ("tests/test_mutation_kills_scenes.py", "tests/test_generate.py"),
    "language/rules.py": ("tests/test_mutation_kills_language.py", "tests/test_language_rules.py"),
    "language/openai_backend.py": (
        "tests/test_mutation_kills_language.py",
        "tests/test_openai_backend.py",
    ),
    "language/prompts.py": (
        "tests/test_mutation_kills_language.py",
        "tests/test_openai_backend.py",
    ),
    "language/registry.py": (
        "tests/test_mutation_kills_language.py",
        "tests/test_language_rules.py",
    ),
    "app/store.py": ("tests/test_mutation_kills_app.py", "tests/test_store.py"),
    "app/server.py": ("tests/test_mutation_kills_app.py", "tests/test_server.py"),
    "app/session.py": ("tests/test_mutation_kills_app.py", "tests/test_store_live.py"),
    "cli/common.py": ("tests/test_mutation_kills_cli.py", "tests/test_first_hour.py"),
    "cli/options.py": ("tests/test_mutation_kills_cli.py", "tests/test_cli.py"),
    "cli/experiment.py": ("tests/test_mutation_kills_cli.py", "tests/test_signals.py"),
    "cli/store.py": ("tests/test_mutation_kills_cli.py", "tests/test_cli_edges.py"),
    "cli/main.py": ("tests/test_mutation_kills_cli.py", "tests/test_cli_edges.py"),
    "experiments/metrics.py": ("tests/test_mutation_kills_experiments.py", "tests/test_metrics.py"),
    "experiments/harness.py": (
        "tests/test_mutation_kills_experiments.py",
        "tests/test_experiments.py",
    ),
    "experiments/simulation.py": (
        "tests/test_mutation_kills_experiments.py",
        "tests/test_experiments.py",
    ),
    "experiments/report.py": (
        "tests/test_mutation_kills_experiments.py",
        "tests/test_experiments.py",
    ),
    "experiments/benchmark.py": (
        "tests/test_mutation_kills_experiments.py",
        "tests/test_benchmark.py",
    ),
    "experiments/benchmark_report.py": (
        "tests/test_mutation_kills_experiments.py",
        "tests/test_benchmark.py",
    ),
    "experiments/user.py": ("tests/test_mutation_kills_experiments.py", "tests/test_user.py"),
}
#: The packages (first folder under src/actowl/) in the order of the layers, for the report.
LAYERS = ("scenes", "core", "policies", "engine", "language", "experiments", "app", "cli")
GUARD = """
import os
from pathlib import Path


def pytest_sessionstart(session):
    import actowl

    expected = Path(os.environ["ACTOWL_MUTATION_SRC"]).resolve()
    got = Path(actowl.__file__).resolve()
    if expected not in got.parents:
        raise SystemExit(f"mutation: error: imported {got}, not the mutated copy under {expected}")
"""


@dataclass(frozen=True)
class Mutant:
    name: str
    file: str
    find: str
    replace: str
    reason: str
    tests: tuple[str, ...] = DEFAULT_TESTS

    @property
    def module(self) -> str:
        return self.file.removesuffix(".py").replace("/", ".")

    @property
    def package(self) -> str:
        """The first folder under ``src/actowl/`` (``app`` for ``app/store.py``)."""
        return self.file.split("/", 1)[0]


@dataclass(frozen=True)
class Outcome:
    mutant: Mutant
    status: str  # killed | survived | timeout
    seconds: float
    detail: str


def load_mutants(path: Path = MUTANTS) -> list[Mutant]:
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    out = []
    for row in data["mutant"]:
        first = FIRST.get(row["file"], ())
        default = (*first, *(t for t in DEFAULT_TESTS if t not in first))
        tests = tuple(row.pop("tests", default))
        out.append(Mutant(tests=tests, **row))
    names = [m.name for m in out]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise SystemExit(f"mutation: error: mutant names used twice: {', '.join(dupes)}")
    return out


def stale(mutants: list[Mutant], src: Path) -> list[str]:
    """One message per mutant whose snippet does not occur exactly once (or is a no-op)."""
    problems = []
    for m in mutants:
        path = src / "actowl" / m.file
        if not path.exists():
            problems.append(f"mutant {m.name}: {m.file} does not exist under src/actowl/")
            continue
        n = path.read_text(encoding="utf-8").count(m.find)
        if n != 1:
            problems.append(
                f"mutant {m.name}: its snippet occurs {n} times in src/actowl/{m.file} "
                f"(expected exactly once): {m.find.strip()[:70]!r}"
            )
        elif m.find == m.replace:
            problems.append(f"mutant {m.name}: the replacement equals the snippet")
        missing = [t for t in m.tests if not (src.parent / t.split("::")[0]).exists()]
        if missing:
            problems.append(f"mutant {m.name}: no such test file {missing[0]}")
    return problems


def _copy(work: Path) -> Path:
    """Copy src/, tests/, examples/ (tests observe its bag) and pyproject.toml (the pytest
    settings) into ``work``."""
    skip = shutil.ignore_patterns("__pycache__", "*.egg-info", ".pytest_cache")
    src = work / "src"
    shutil.copytree(ROOT / "src", src, ignore=skip)
    shutil.copytree(ROOT / "tests", work / "tests", ignore=skip)
    shutil.copytree(ROOT / "examples", work / "examples", ignore=skip)
    shutil.copy2(ROOT / "pyproject.toml", work / "pyproject.toml")
    (work / "_mutation_guard.py").write_text(GUARD, encoding="utf-8")
    return src


def _run_tests(work: Path, src: Path, tests: tuple[str, ...], timeout: float) -> tuple[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(src), str(work)])
    env["ACTOWL_MUTATION_SRC"] = str(src)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    cmd = [
        sys.executable,
        "-m",
        "pytest",
        "-x",
        "-q",
        "-p",
        "no:cacheprovider",
        "-p",
        "_mutation_guard",
        *tests,
    ]
    try:
        proc = subprocess.run(
            cmd, cwd=work, env=env, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired:
        return "timeout", f"no result within {timeout:g} s"
    text = proc.stdout + proc.stderr
    wrong_copy = re.search(r"SystemExit: (mutation: error: .*)", text)
    if wrong_copy:
        raise SystemExit(wrong_copy.group(1))
    if proc.returncode == 0:
        return "survived", "all passed"
    failed = re.findall(r"^(?:FAILED|ERROR) (\S+)", text, re.M)
    return "killed", (failed[0] if failed else f"pytest exit {proc.returncode}")


def run_mutant(m: Mutant, timeout: float) -> Outcome:
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="actowl-mutant-") as tmp:
        work = Path(tmp)
        src = _copy(work)
        path = src / "actowl" / m.file
        text = path.read_text(encoding="utf-8")
        assert text.count(m.find) == 1, m.name  # checked before any mutant runs
        path.write_text(text.replace(m.find, m.replace), encoding="utf-8")
        status, detail = _run_tests(work, src, m.tests, timeout)
    return Outcome(m, status, time.perf_counter() - t0, detail)


def baseline(tests: tuple[str, ...], timeout: float) -> None:
    with tempfile.TemporaryDirectory(prefix="actowl-mutant-") as tmp:
        work = Path(tmp)
        src = _copy(work)
        status, detail = _run_tests(work, src, tests, timeout)
    if status != "survived":
        raise SystemExit(
            f"mutation: error: the unmutated code fails the tests ({detail}); fix that first"
        )


def table(outcomes: list[Outcome]) -> list[str]:
    lines = [
        "| mutant | module | status | seconds | killed by / reason |",
        "|---|---|---|---|---|",
    ]
    for o in outcomes:
        why = o.detail if o.status == "killed" else o.mutant.reason
        lines.append(
            f"| {o.mutant.name} | {o.mutant.module} | {o.status} | {o.seconds:.1f} | {why} |"
        )
    modules = sorted({o.mutant.module for o in outcomes})
    lines += ["", *_rates("module", modules, outcomes, lambda m: m.module)]
    lines += ["", *_rates("package", packages_of(outcomes), outcomes, lambda m: m.package)]
    return lines


def packages_of(outcomes: list[Outcome]) -> list[str]:
    """The packages of the mutants run, in the order of the layers (others after, by name)."""
    found = {o.mutant.package for o in outcomes}
    rank = {p: i for i, p in enumerate(LAYERS)}
    return sorted(found, key=lambda p: (rank.get(p, len(LAYERS)), p))


def _rates(
    label: str, groups: list[str], outcomes: list[Outcome], key: Callable[[Mutant], str]
) -> list[str]:
    """The kill rate of each group of mutants (a timeout counts as killed), then overall."""
    lines = [f"| {label} | mutants | killed | survived | timeout | kill rate |"]
    lines.append("|---|---|---|---|---|---|")
    for group in [*groups, "all"]:
        rows = [o for o in outcomes if group == "all" or key(o.mutant) == group]
        k = sum(o.status == "killed" for o in rows)
        s = sum(o.status == "survived" for o in rows)
        t = sum(o.status == "timeout" for o in rows)
        rate = 100.0 * (k + t) / len(rows)
        lines.append(f"| {group} | {len(rows)} | {k} | {s} | {t} | {rate:.1f} % |")
    return lines


def known_packages(src: Path) -> list[str]:
    """The packages under ``src/actowl/`` (folders holding Python files)."""
    root = src / "actowl"
    return sorted(p.name for p in root.iterdir() if p.is_dir() and any(p.glob("*.py")))


def tests_of(mutants: list[Mutant]) -> tuple[str, ...]:
    """Every test file the mutants run, each once, in the order first met."""
    return tuple(dict.fromkeys(t for m in mutants for t in m.tests))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--only", action="append", metavar="NAME", help="run only this mutant")
    ap.add_argument(
        "--package",
        action="append",
        metavar="NAME",
        help="run only the mutants of this package (the first folder under src/actowl/)",
    )
    ap.add_argument("--jobs", type=int, default=1, help="mutants run at once (default 1)")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant")
    ap.add_argument("--out", type=Path, help="also write the tables to this file")
    ap.add_argument("--mutants", type=Path, default=MUTANTS, help="the mutant list (TOML)")
    args = ap.parse_args(argv)
    if args.jobs < 1:
        ap.error("--jobs must be at least 1")
    mutants = load_mutants(args.mutants)
    if args.only:
        known = {m.name for m in mutants}
        unknown = [n for n in args.only if n not in known]
        if unknown:
            ap.error(f"unknown mutant(s): {', '.join(unknown)} (see --list)")
        mutants = [m for m in mutants if m.name in args.only]
    if args.package:
        known_pkgs = known_packages(ROOT / "src")
        unknown = [p for p in args.package if p not in known_pkgs]
        if unknown:
            ap.error(
                f"unknown package(s): {', '.join(unknown)} (expected some of "
                f"{', '.join(known_pkgs)})"
            )
        mutants = [m for m in mutants if m.package in args.package]
        if not mutants:
            ap.error(f"no mutant in package(s) {', '.join(args.package)}")
    problems = stale(mutants, ROOT / "src")
    if problems:
        for p in problems:
            print(f"mutation: error: {p}", file=sys.stderr)
        print(
            "mutation: error: stale mutants; update benchmarks/mutants.toml to the code",
            file=sys.stderr,
        )
        return 2
    if args.list:
        for m in mutants:
            print(f"{m.name:32s} {m.module:26s} {m.reason}")
        return 0
    t0 = time.perf_counter()
    baseline(tests_of(mutants), args.timeout)
    t_base = time.perf_counter() - t0
    print(f"baseline: the unmutated copy passes ({t_base:.1f} s)", flush=True)
    outcomes: list[Outcome] = []
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_mutant, m, args.timeout) for m in mutants]
        for fut in futures:
            o = fut.result()
            outcomes.append(o)
            print(f"  {o.mutant.name}: {o.status} ({o.seconds:.1f} s)", flush=True)
    lines = table(outcomes)
    lines.append("")
    lines.append(
        f"{len(outcomes)} mutants, --jobs {args.jobs}: {time.perf_counter() - t0:.0f} s "
        f"wall time (baseline {t_base:.0f} s)"
    )
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

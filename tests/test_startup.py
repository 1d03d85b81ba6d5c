"""Start-up: the command line and its ``--help`` load none of the heavy libraries.

Each check runs in a fresh interpreter and reads ``sys.modules`` (no timing here; the times
are measured by ``benchmarks/bench_startup.py``).
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: The project's heavy dependencies: none of them is needed to build the CLI or print help.
HEAVY = (
    "numpy",
    "scipy",
    "sklearn",
    "matplotlib",
    "pydantic",
    "openai",
    "fastapi",
    "joblib",
    "yaml",
    "rapidfuzz",
)


def heavy_loaded(code: str, heavy: tuple[str, ...] = HEAVY) -> list[str]:
    """The packages of ``heavy`` that a fresh interpreter has imported after running ``code``."""
    probe = (
        f"{code}\nimport json, sys\n"
        f"print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({heavy!r}))))"
    )
    res = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    return list(json.loads(res.stdout.splitlines()[-1]))


def test_the_probe_sees_a_heavy_import():
    assert {"numpy", "pydantic"} <= set(heavy_loaded("import actowl.engine.learner"))


@pytest.mark.parametrize(
    "module",
    [
        "actowl",
        "actowl.cli.main",
        "actowl.engine.settings",
        "actowl.core.spec",
        "actowl.policies.spec",
        "actowl.experiments.variants",
    ],
)
def test_the_cli_and_the_settings_import_nothing_heavy(module):
    assert heavy_loaded(f"import {module}") == []


def test_top_level_help_loads_nothing_heavy():
    code = (
        "import contextlib, io\nimport actowl.cli.main\nfrom actowl.cli.common import run_app\n"
        "buf = io.StringIO()\nwith contextlib.redirect_stdout(buf):\n"
        "    assert run_app(['--help']) == 0\nassert 'simulate' in buf.getvalue()"
    )
    assert heavy_loaded(code) == []


def test_every_subcommand_help_loads_nothing_heavy():
    """``--help`` of every command and every ``edit`` subcommand, in one interpreter."""
    code = """
import contextlib, io
import typer
import actowl.cli.main
from actowl.cli.common import app, run_app

group = typer.main.get_command(app)
paths = []
for name, cmd in group.commands.items():
    subs = getattr(cmd, "commands", None)
    paths += [[name, sub] for sub in subs] if subs else [[name]]
assert len(paths) > 15 and ["edit", "add"] in paths and ["simulate"] in paths, paths
for path in paths:
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert run_app([*path, "--help"]) == 0, path
    assert "Usage:" in buf.getvalue() and "--help" in buf.getvalue(), path
"""
    assert heavy_loaded(code) == []


def test_the_names_have_one_definition():
    """The heavy modules use the numpy-free definitions themselves, not copies."""
    from actowl.core import features, model, spec
    from actowl.experiments import benchmark, variants
    from actowl.policies import calibration, selection
    from actowl.policies import spec as policy_spec

    assert model.Hyperparameters is spec.Hyperparameters
    assert features.ABLATIONS is spec.ABLATIONS
    assert selection.SELECTORS is policy_spec.SELECTORS
    assert tuple(selection._BUILTINS) == policy_spec.SELECTORS  # the order listed
    assert calibration.CALIBRATIONS is policy_spec.CALIBRATIONS
    assert calibration.DEVIATION_PRIOR is policy_spec.DEVIATION_PRIOR
    assert calibration.check_prior is policy_spec.check_prior
    assert benchmark.VARIANTS is variants.VARIANTS and benchmark.TAU == variants.TAU


def test_selector_help_lists_the_built_ins_and_plugins_without_reading_them():
    from typer.testing import CliRunner

    from actowl.cli.main import app
    from actowl.policies.spec import SELECTORS

    res = CliRunner().invoke(app, ["simulate", "--help"])
    assert res.exit_code == 0
    text = " ".join(res.output.replace("│", " ").split())  # the panel's lines joined
    assert f"question selector ({' | '.join(SELECTORS)} | a plugin's name)" in text


@pytest.mark.parametrize("module", ["actowl", "actowl.cli"])
def test_python_dash_m_runs_the_command(module):
    """``python -m actowl`` and ``python -m actowl.cli`` are the ``actowl`` command."""
    res = subprocess.run(
        [sys.executable, "-m", module, "scenes"], capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0, res.stderr
    assert "exp3-laboratory" in res.stdout

"""The main install's user-facing paths import no dev-only package (tests/main_install_probe.py).

CI runs the probe as a script in a venv with only the README's first install; here it runs
in the test suite's venv, where the dev-only packages are installed, so an import of one of
them on those paths (a crash on the main install) shows up in ``sys.modules``.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import main_install_probe

PROBE = Path(__file__).resolve().parent / "main_install_probe.py"


def test_the_probe_sees_a_dev_only_import(monkeypatch, capsys):
    import scipy  # noqa: F401  (a dev-only package, imported as a path of the library might)

    monkeypatch.setattr(main_install_probe, "run", lambda args, stdin="": "{}")
    monkeypatch.setattr(main_install_probe, "serve_in_process", lambda db: None)
    monkeypatch.setattr(main_install_probe, "serve_process", lambda db: None)
    monkeypatch.setattr(main_install_probe.json, "loads", lambda text: _FAKE)
    try:
        main_install_probe.probe(skip_experiment=True)
    except main_install_probe.ProbeFailure as exc:
        assert "scipy" in str(exc)
    else:
        raise AssertionError("the probe did not see scipy in sys.modules")


_FAKE = {
    "scene": "main-install-probe",
    "objects": [{"id": "cup-2", "owner": "美咲"}, {"id": "mat-1", "owner": "zoë"}],
}


def test_user_facing_commands_import_no_dev_only_package():
    res = subprocess.run([sys.executable, str(PROBE)], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    assert res.stdout.rstrip().endswith("main-install probe: 10 commands, no dev-only import")
    for command in (
        "simulate",
        "ownership",
        "ask",
        "status",
        "edit",
        "resolve",
        "serve",
        "experiment",
    ):
        assert f"ok: actowl {command}" in res.stdout

"""Every mutant of benchmarks/mutants.toml still names code that exists: a change that moves
or rewrites a mutated line must update its mutant (``mutation.py --list`` refuses stale ones),
or the mutation run would silently test less than it claims."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_mutant_names_code_that_exists() -> None:
    r = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "mutation.py"), "--list"],
        capture_output=True, text=True, timeout=120, cwd=ROOT,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "stale" not in r.stderr
    assert len(r.stdout.splitlines()) >= 250

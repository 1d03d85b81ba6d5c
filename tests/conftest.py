import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene


@pytest.fixture(scope="session")
def example_scene():
    return load_scene(bundled_scene_path("example-small-house"))


def pytest_sessionfinish(session, exitstatus):
    """Under CI (``CI`` set, as CI sets it) a skipped test fails the run: CI cannot be green
    with a part untested (the page tests skip without Debian's chromium, for instance)."""
    if not os.environ.get("CI") or exitstatus != 0:
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter is not None else []
    if skipped:
        reporter.ensure_newline()
        for report in skipped:
            reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
            reporter.write_line(f"ci: skipped, which CI does not allow: {report.nodeid}: {reason}")
        session.exitstatus = pytest.ExitCode.TESTS_FAILED

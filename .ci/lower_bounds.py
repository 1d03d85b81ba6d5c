"""Print a pip constraints file that pins every direct dependency of pyproject.toml, the
optional ones included, to its declared lower bound (``name>=X`` becomes ``name==X``).

CI installs the project with it (``pip install -c FILE -e ".[dev]"``) and runs the test
suite, so the minimum versions that pyproject.toml declares are versions that work. A
dependency without a lower bound, or with another operator, is an error: every direct
dependency must declare its minimum.
"""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
REQUIREMENT = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)(\[[^\]]*\])?\s*>=\s*([0-9][0-9A-Za-z.]*)$")


def lower_bounds(pyproject: Path = ROOT / "pyproject.toml") -> dict[str, str]:
    project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
    name = project["name"]
    requirements = list(project.get("dependencies", []))
    for extra in project.get("optional-dependencies", {}).values():
        requirements.extend(extra)
    pins: dict[str, str] = {}
    for requirement in requirements:
        if requirement.startswith(f"{name}["):  # the project's own extras
            continue
        match = REQUIREMENT.match(requirement.strip())
        if match is None:
            raise SystemExit(f"lower_bounds: error: {requirement!r} has no single '>=' lower bound")
        package, version = match.group(1).lower(), match.group(3)
        if pins.setdefault(package, version) != version:
            raise SystemExit(f"lower_bounds: error: {package} is declared with two lower bounds")
    return pins


if __name__ == "__main__":
    for package, version in sorted(lower_bounds().items()):
        sys.stdout.write(f"{package}=={version}\n")

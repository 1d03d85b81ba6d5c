"""Print the README's Nth setup command (1: the main job, 2: the test suite).

The README starts with two fenced one-line commands; CI runs them as written, so a missing
install step in the README fails CI instead of hiding behind an earlier step's venv.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def readme_commands(text: str) -> list[str]:
    """The commands of the fenced blocks before the README's first ``---`` rule."""
    head = text.split("\n---\n", 1)[0]
    blocks = re.findall(r"^```[a-z]*\n(.*?)^```", head, re.S | re.M)
    return [" ".join(block.split()) for block in blocks]


if __name__ == "__main__":
    commands = readme_commands(README.read_text(encoding="utf-8"))
    n = int(sys.argv[1])
    if len(commands) != 2 or not 1 <= n <= 2:
        raise SystemExit(
            f"readme_command: error: README.md must start with two commands, has {len(commands)}"
        )
    print(commands[n - 1])

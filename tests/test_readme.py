"""The README's "From Python" snippet, read from README.md and run as written, in a fresh
process in an empty folder (as .ci/quickstart.sh runs the Quick start): it needs no file of its
own and prints the question, how the answer was understood, every object's belief and the
asked object's probabilities."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SHARED, load_scene

README = Path(__file__).resolve().parent.parent / "README.md"
NOT_SURE = "not sure yet"


def readme_snippet() -> str:
    """The code block after "From Python:" in README.md."""
    text = README.read_text(encoding="utf-8")
    block = re.search(r"^From Python:\s*\n```python\n(.*?)^```", text, re.S | re.M)
    assert block is not None, "README.md has no ```python block after 'From Python:'"
    return block.group(1)


def test_the_snippet_names_a_bundled_scene_and_no_file():
    code = readme_snippet()
    names = re.findall(r'bundled_scene_path\("([^"]+)"\)', code)
    assert len(names) == 1 and bundled_scene_path(names[0]) is not None, names
    # the only load_scene call that runs is the bundled one (a path appears in a comment only)
    calls = [line.split("#")[0] for line in code.splitlines() if "load_scene(" in line]
    assert calls == [calls[0]] and "bundled_scene_path(" in calls[0], calls


def test_the_readme_python_snippet_runs_and_prints_what_it_says(tmp_path):
    code = readme_snippet()
    (name,) = re.findall(r'bundled_scene_path\("([^"]+)"\)', code)
    path = bundled_scene_path(name)
    assert path is not None
    scene = load_scene(path)
    res = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=300
    )
    assert res.returncode == 0, res.stderr
    lines = res.stdout.splitlines()
    ids = [o.id for o in scene.objects]
    words = [*scene.owners, SHARED]
    assert len(lines) == 2 + len(ids) + 1, res.stdout

    # the question, in words, about the object that was asked
    question, understood = lines[0], lines[1]
    asked, arrow, owner = understood.split()
    assert arrow == "->" and asked in ids
    obj = scene.objects[ids.index(asked)]
    assert question.endswith("?") and obj.class_.lower() in question.lower(), question
    # "it's my brother's", said by hanako: the brother the scene declares for her
    assert owner == scene.relations["hanako"]["brother"] == "jiro"

    # every object once, in scene order: a label (an owner, shared or "not sure yet") and the
    # probability of the most probable label; a label is named only above one half
    table = [line.split() for line in lines[2 : 2 + len(ids)]]
    assert [row[0] for row in table] == ids
    confidence = {}
    for row in table:
        label, p = " ".join(row[1:-1]), float(row[-1])
        assert label in (*words, NOT_SURE), row
        assert 1 / len(words) <= p <= 1.0, row  # a maximum of len(words) probabilities
        assert (p <= 0.5) if label == NOT_SURE else (p >= 0.5), row
        confidence[row[0]] = (label, p)
    assert confidence[asked][0] == owner and confidence[asked][1] > 0.9
    # the answer taught the model about others too: some object not asked got a named owner
    assert any(label in scene.owners for oid, (label, _) in confidence.items() if oid != asked)

    # the asked object's probabilities: one per owner and shared, summing to 1 (rounded to 3
    # decimals), the largest being the answer and the confidence in the table
    probabilities = ast.literal_eval(lines[-1])
    assert list(probabilities) == words
    assert abs(sum(probabilities.values()) - 1.0) <= 0.5e-3 * len(words)
    assert max(probabilities, key=probabilities.get) == owner
    assert abs(probabilities[owner] - confidence[asked][1]) <= 0.01

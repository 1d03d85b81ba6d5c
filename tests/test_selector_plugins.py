"""Selectors from the registry and from installed packages (entry points, group actowl.selectors)."""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from actowl.engine.learner import Learner, LearnerConfig
from actowl.policies import selection
from actowl.policies.selection import (
    SELECTORS,
    SelectorError,
    available_selectors,
    get_selector,
    register_selector,
)
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

ACTOWL = Path(sys.executable).with_name("actowl")

PLUGIN = '''
import os

import numpy as np


class FirstCandidate:
    """Always the first candidate in scene order; logs every call."""

    def query(self, rng, context, return_utilities=False):
        with open(os.environ["ACTOWL_PLUGIN_LOG"], "a") as f:
            f.write(f"{context.n_candidates} {int(context.candidates[0])}\\n")
        utilities = -np.arange(context.n_candidates, dtype=float)
        return (0, utilities) if return_utilities else 0


class Fails:
    def query(self, rng, context, return_utilities=False):
        raise RuntimeError("the plugin's own bug")
'''


def install(tmp: Path, entry_points: dict[str, str], module: str = PLUGIN) -> Path:
    """A package 'installed' the way pip leaves one: a module and its .dist-info."""
    (tmp / "actowl_test_plugin.py").write_text(module)
    (tmp / "actowl_test_broken.py").write_text("raise ImportError('no such dependency')\n")
    info = tmp / "actowl_test_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: actowl-test-plugin\nVersion: 0.1\n"
    )
    lines = "".join(f"{name} = {value}\n" for name, value in entry_points.items())
    (info / "entry_points.txt").write_text(f"[actowl.selectors]\n{lines}")
    return tmp


def run_actowl(tmp: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(tmp), "ACTOWL_PLUGIN_LOG": str(tmp / "calls.log")}
    return subprocess.run(
        [str(ACTOWL), *args], capture_output=True, text=True, env=env, timeout=300
    )


def test_an_installed_package_adds_a_selector_to_the_cli(tmp_path):
    install(tmp_path, {"first-candidate": "actowl_test_plugin:FirstCandidate"})
    res = run_actowl(
        tmp_path,
        "simulate",
        "exp1-small-house",
        "--trials",
        "1",
        "--selector",
        "first-candidate",
        "--json",
    )
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout)
    calls = [
        tuple(map(int, line.split()))
        for line in (tmp_path / "calls.log").read_text().split("\n")
        if line
    ]
    asked = max(step["asked"] for step in summary["steps"])
    assert asked > 0 and len(calls) == asked  # one query per question
    sizes = [n for n, _ in calls]
    firsts = [first for _, first in calls]
    assert sizes == list(range(sizes[0], sizes[0] - len(sizes), -1))  # one candidate fewer each
    assert firsts == sorted(firsts) and len(set(firsts)) == len(firsts)  # asked in scene order


def test_without_the_package_the_name_is_refused_listing_the_choices(tmp_path):
    res = run_actowl(tmp_path, "simulate", "exp1-small-house", "--selector", "first-candidate")
    assert res.returncode == 2
    assert res.stderr.startswith("actowl: error: --selector: 'first-candidate' is not one of")
    assert "exact-ig" in res.stderr and len(res.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("broken", "actowl_test_broken:Anything", "failed to load: ImportError: no such"),
        ("missing-attr", "actowl_test_plugin:Nothing", "failed to load: AttributeError"),
        ("fails", "actowl_test_plugin:Fails", "failed: RuntimeError: the plugin's own bug"),
    ],
)
def test_a_broken_plugin_is_one_line_naming_it(tmp_path, name, value, message):
    install(tmp_path, {name: value})
    res = run_actowl(
        tmp_path, "simulate", "exp1-small-house", "--trials", "1", "--selector", name, "--json"
    )
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    assert lines[0].startswith(f"actowl: error: selector plugin '{name}'")
    assert message in lines[0]


@pytest.fixture
def fresh_registry(monkeypatch):
    """An empty user registry and no cached entry points, restored afterwards."""
    monkeypatch.setattr(selection, "_registered", {})
    monkeypatch.setattr(selection, "_entry_points", None)
    return monkeypatch


def test_a_plugin_shadowing_a_built_in_is_refused(tmp_path, fresh_registry):
    install(tmp_path, {"hybrid": "actowl_test_plugin:FirstCandidate"})
    fresh_registry.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    with pytest.raises(SelectorError, match=r"plugin 'hybrid' .*built-in"):
        available_selectors()


def test_entry_points_are_listed_but_imported_only_when_used(tmp_path, fresh_registry):
    install(tmp_path, {"first-candidate": "actowl_test_plugin:FirstCandidate"})
    fresh_registry.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    fresh_registry.delitem(sys.modules, "actowl_test_plugin", raising=False)
    assert available_selectors() == (*SELECTORS, "first-candidate")
    assert "actowl_test_plugin" not in sys.modules
    assert get_selector("paper-ig") is get_selector("paper-ig")
    assert "actowl_test_plugin" not in sys.modules
    plugin = get_selector("first-candidate")
    assert "actowl_test_plugin" in sys.modules and get_selector("first-candidate") is plugin


class Last:
    """The last candidate, utilities rising with the position."""

    def __init__(self) -> None:
        self.calls = 0

    def query(self, rng, context, return_utilities=False):
        self.calls += 1
        A = context.n_candidates
        return (A - 1, np.arange(A, dtype=float)) if return_utilities else A - 1


def test_a_registered_selector_drives_the_learner(fresh_registry):
    last = Last()
    register_selector("last", last)
    assert available_selectors()[-1] == "last"
    scene = load_scene(bundled_scene_path("exp1-small-house"))
    learner = Learner(scene, LearnerConfig(selector="last"), seed=0)
    q = learner.ask()
    assert q is not None and last.calls == 1
    ids = learner.candidates()
    assert q.object_id == ids[-1] and q.utility == len(ids) - 1 and q.tied == 1


def test_duplicate_and_malformed_registrations_are_refused(fresh_registry):
    with pytest.raises(SelectorError, match="'exact-ig' is already registered"):
        register_selector("exact-ig", Last())
    register_selector("last", Last)  # a class: its no-argument instance
    assert isinstance(get_selector("last"), Last)
    with pytest.raises(SelectorError, match="'last' is already registered"):
        register_selector("last", Last())
    with pytest.raises(SelectorError, match="no query"):
        register_selector("nothing", object())
    with pytest.raises(SelectorError, match="non-empty word"):
        register_selector("two words", Last())


def test_unknown_name_lists_every_available_one(fresh_registry):
    register_selector("last", Last())
    with pytest.raises(SelectorError) as err:
        get_selector("best")
    assert str(err.value) == (
        f"unknown selector 'best' (expected one of {', '.join((*SELECTORS, 'last'))})"
    )
    with pytest.raises(ValueError, match=r"'best' is not one of .*hybrid, last$"):
        LearnerConfig(selector="best")  # the settings list the registered names too


@pytest.mark.parametrize(
    ("result", "message"),
    [
        (7, "must return \\(index, utilities\\)"),
        ((99, np.zeros(3)), "chose 99, not a candidate position"),
        ((0.5, np.zeros(3)), "chose 0.5"),
        ((0, np.zeros(2)), "utilities of shape \\(2,\\)"),
        ((0, np.array([0.0, np.nan, 1.0])), "no NaN"),
    ],
)
def test_what_a_selector_returns_is_checked(fresh_registry, result, message):
    class Bad:
        def query(self, rng, context, return_utilities=False):
            return result

    register_selector("bad", Bad())
    ctx = selection.SelectionContext(np.arange(3), np.full((2, 3, 2), 0.5), np.full(2, 0.5))
    with pytest.raises(SelectorError, match=message):
        selection.choose(np.random.default_rng(0), "bad", ctx)

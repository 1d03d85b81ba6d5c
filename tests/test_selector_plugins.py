"""Selectors from the registry and from installed packages (entry points, group actowl.selectors)."""

from __future__ import annotations

import dataclasses
import importlib
import importlib.util
import json
import os
import re
import shutil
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
    with pytest.raises(ValueError, match=r"'best' is not one of .*hybrid, epig, last$"):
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


# -- the example package (examples/selector-plugin) and the how-to (docs/selectors.md) --------
ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "selector-plugin"
SELECTORS_DOC = ROOT / "docs" / "selectors.md"
EXAMPLE_NAME = "least-confident"
EXAMPLE_MODULE = "actowl_least_confident"


@pytest.fixture(scope="module")
def example_site(tmp_path_factory) -> Path:
    """examples/selector-plugin installed by pip into a folder of its own, offline: no index,
    no build isolation (the build uses the setuptools installed beside pip), no dependencies.
    The source is copied first, so that the build writes nothing into the checkout."""
    tmp = tmp_path_factory.mktemp("example-plugin")
    src = tmp / "src"
    shutil.copytree(EXAMPLE, src, ignore=shutil.ignore_patterns("build", "*.egg-info"))
    site = tmp / "site"
    res = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-index", "--no-build-isolation",
         "--no-deps", "--no-cache-dir", "--disable-pip-version-check", "--quiet",
         "--target", str(site), str(src)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert res.returncode == 0, (
        "pip could not build the example offline; the build needs setuptools >= 70.1 (or "
        f"setuptools and wheel) in this environment:\n{res.stdout}\n{res.stderr}"
    )
    return site


def example_module(folder: Path):
    """The example module in ``folder``, loaded from its file (not put in sys.modules)."""
    spec = importlib.util.spec_from_file_location(
        f"{EXAMPLE_MODULE}_under_test", folder / f"{EXAMPLE_MODULE}.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_example_installs_with_its_entry_point(example_site):
    assert (example_site / f"{EXAMPLE_MODULE}.py").is_file()
    (info,) = example_site.glob("actowl_least_confident-*.dist-info")
    entry_points = (info / "entry_points.txt").read_text().split()
    assert entry_points == [
        "[actowl.selectors]",
        EXAMPLE_NAME,
        "=",
        f"{EXAMPLE_MODULE}:LeastConfident",
    ]


def test_the_installed_example_runs_from_the_command_line(example_site, fresh_registry):
    scene_name = "exp2-small-house"  # large enough for every selector to ask differently
    res = run_actowl(
        example_site, "simulate", scene_name, "--selector", EXAMPLE_NAME, "--trials", "1", "--json"
    )
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout)
    assert summary["scene"] == scene_name and summary["trials"] == 1
    asked = [step["asked"] for step in summary["steps"]]
    assert asked[-1] > 0 and asked == sorted(asked)  # questions were asked, one per step

    # the same trial in this process, with the example's class registered under another name:
    # the command line asked exactly what that class chooses, and that is not what the
    # default selector (paper-ig) chooses
    from actowl.engine.settings import Settings
    from actowl.experiments.simulation import UserModel, simulate
    from actowl.language.registry import get_backend

    register_selector("least-confident-here", example_module(example_site).LeastConfident)
    scene = load_scene(bundled_scene_path(scene_name))

    def steps(selector: str) -> list[dict]:
        got, _ = simulate(
            scene, "actowl", 1, 0, Settings(selector=selector),
            user=UserModel(free_text=True), backend=get_backend("rules"),
        )  # fmt: skip
        return json.loads(json.dumps(got["steps"]))

    assert summary["steps"] == steps("least-confident-here")
    assert summary["steps"] != steps("paper-ig")


def test_a_store_records_the_plugin_selector_and_needs_it_installed(example_site, tmp_path):
    db = tmp_path / "home.sqlite"
    env = {**os.environ, "PYTHONPATH": str(example_site)}
    ask = subprocess.run(
        [str(ACTOWL), "ask", "example-small-house", "--db", str(db), "--as", "hanako",
         "--selector", EXAMPLE_NAME],
        input="it's mine\nstop\n", capture_output=True, text=True, env=env, timeout=300,
    )  # fmt: skip
    assert ask.returncode == 0, ask.stderr
    assert "Understood:" in ask.stdout  # a question was asked and its answer taken
    out = tmp_path / "home.json"
    export = subprocess.run(
        [str(ACTOWL), "export", "--db", str(db), "--out", str(out)],
        capture_output=True, text=True, env=env, timeout=300,
    )  # fmt: skip
    assert export.returncode == 0, export.stderr
    saved = json.loads(out.read_text())
    assert saved["config"]["settings"]["selector"] == EXAMPLE_NAME
    (event,) = saved["events"]
    assert event["kind"] == "answer" and event["owner"] == "hanako"
    # without the package the store cannot be opened: one line naming the selector
    env.pop("PYTHONPATH")
    status = subprocess.run(
        [str(ACTOWL), "status", "--db", str(db)], capture_output=True, text=True, env=env,
        timeout=300,
    )  # fmt: skip
    assert status.returncode == 2
    assert len(status.stderr.strip().splitlines()) == 1
    assert f"'{EXAMPLE_NAME}' is not one of" in status.stderr


def test_the_example_takes_the_least_confident_candidate_and_breaks_ties_with_rng():
    selector = example_module(EXAMPLE).LeastConfident()  # the source, no install needed
    # two particles, four candidates, three answer words; the mixture's top answer has
    # probability 0.7, 0.5, 1 and 0.4: candidate 3 is the least predictable, 2 the most
    pred = np.array(
        [
            [[0.8, 0.1, 0.1], [0.5, 0.5, 0.0], [1.0, 0.0, 0.0], [0.2, 0.3, 0.5]],
            [[0.6, 0.2, 0.2], [0.5, 0.5, 0.0], [1.0, 0.0, 0.0], [0.6, 0.1, 0.3]],
        ]
    )
    weights = np.array([0.5, 0.5])
    ctx = selection.SelectionContext(np.array([10, 11, 12, 13]), pred, weights)
    index, utilities = selector.query(np.random.default_rng(0), ctx, return_utilities=True)
    np.testing.assert_allclose(utilities, [0.3, 0.5, 0.0, 0.6])
    assert index == 3
    pred[:, 3] = [[0.5, 0.5, 0.0], [0.5, 0.5, 0.0]]  # now tied with candidate 1
    ctx = selection.SelectionContext(np.array([10, 11, 12, 13]), pred, weights)
    chosen = {int(selector.query(np.random.default_rng(seed), ctx)) for seed in range(40)}
    assert chosen == {1, 3}  # both, as the generator draws; never the first by position
    same = [int(selector.query(np.random.default_rng(7), ctx)) for _ in range(3)]
    assert len(set(same)) == 1  # the same generator state, the same choice
    # one row per kind (by_kind = True): the same utilities as one row per candidate
    kinds = np.array([0, 1, 2, 1])
    by_kind = selection.SelectionContext(ctx.candidates, pred[:, :3], weights, kinds=kinds)
    _, u_kind = selector.query(np.random.default_rng(0), by_kind, return_utilities=True)
    _, u_rows = selector.query(np.random.default_rng(0), by_kind.expanded(), True)
    np.testing.assert_array_equal(u_kind, u_rows)


def documented_names(text: str) -> set[str]:
    """The names a Markdown text writes as code: `name` (also `name : ...` and `name()`)."""
    return {m.group(1) for m in re.finditer(r"`([A-Za-z_][A-Za-z0-9_]*)", text)}


@pytest.mark.parametrize("cls", [selection.SelectionContext, selection.LookaheadModel])
def test_every_field_a_selector_reads_is_documented(cls):
    text = SELECTORS_DOC.read_text(encoding="utf-8")
    missing = [f.name for f in dataclasses.fields(cls) if f.name not in documented_names(text)]
    assert not missing, f"docs/selectors.md does not name {cls.__name__}.{missing}"
    helpers = ("n_candidates", "per_candidate", "expanded", "lookahead")
    if cls is selection.SelectionContext:
        assert set(helpers) <= documented_names(text)


def test_the_how_to_quotes_the_example_and_the_group():
    text = SELECTORS_DOC.read_text(encoding="utf-8")
    pyproject = (EXAMPLE / "pyproject.toml").read_text(encoding="utf-8")
    line = f'{EXAMPLE_NAME} = "{EXAMPLE_MODULE}:LeastConfident"'
    assert line in pyproject and line in text
    assert f'[project.entry-points."{selection.ENTRY_POINT_GROUP}"]' in text
    assert f"--selector {EXAMPLE_NAME}" in text

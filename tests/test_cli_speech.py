"""`actowl simulate` speech-style options and `actowl interpret` with aliases."""

from __future__ import annotations

import json

import pytest
import yaml

from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene
from test_cli import run_inprocess


@pytest.fixture
def aliased(tmp_path):
    data = load_scene(bundled_scene_path("example-small-house")).to_dict()
    data["aliases"] = {"taro": ["Dad", "太郎"], "hanako": ["Hana"]}
    data.pop("relations")
    path = tmp_path / "aliased.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return str(path)


def test_rate_zero_options_change_nothing(aliased):
    base = run_inprocess("simulate", aliased, "--trials", "2", "--seed", "4", "--json")
    zero = run_inprocess("simulate", aliased, "--trials", "2", "--seed", "4", "--json",
                         "--pronoun-rate", "0", "--alias-rate", "0", "--japanese-rate", "0")  # fmt: skip
    assert base.returncode == zero.returncode == 0 and base.stdout == zero.stdout


def test_styles_run_and_learn(aliased):
    res = run_inprocess("simulate", aliased, "--trials", "2", "--json", "--pronoun-rate", "1",
                        "--alias-rate", "1", "--japanese-rate", "0.5")  # fmt: skip
    assert res.returncode == 0, res.stderr
    steps = json.loads(res.stdout)["steps"]
    assert steps[-1]["accuracy_mean"] == 1.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--alias-rate", "0.5"], "declares no aliases to speak"),
        (["--japanese-rate", "0.5", "--structured"], "--japanese-rate shape(s) free-text"),
        (["--pronoun-rate", "2"], "--pronoun-rate"),
    ],
)
def test_refused_combinations(args, message):
    res = run_inprocess("simulate", "example-small-house", "--trials", "1", *args)
    assert res.returncode == 2 and message in res.stderr and res.stdout == ""


def test_interpret_reads_aliases_and_reports_the_new_fields(aliased):
    got = run_inprocess("interpret", aliased, "--responder", "jiro", "Dad's mug", "--json")
    assert json.loads(got.stdout) == {"owner": "taro", "confidence": 0.95}
    rel = run_inprocess("interpret", aliased, "--responder", "jiro", "my sister's", "--json")
    assert json.loads(rel.stdout) == {"owner": "unknown", "confidence": 0.0,
                                      "relation": "sister", "relative_to": "jiro"}  # fmt: skip

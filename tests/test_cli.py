"""The command line as a user runs it: exit codes, messages, JSON, determinism."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


def run_inprocess(*args, stdin=None):
    """The same command, in this process (fast; used where many variants are checked)."""
    from typer.testing import CliRunner

    from actowl.cli.main import app

    result = CliRunner().invoke(app, list(args), input=stdin)
    return subprocess.CompletedProcess(args, result.exit_code, result.stdout, result.stderr)


def actowl(*args, stdin=None):
    """Run the installed command as a user would, in a subprocess."""
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run(
        [sys.executable, "-m", "actowl.cli", *args],
        capture_output=True,
        text=True,
        input=stdin,
        env=env,
        timeout=300,
    )


CONTRACT_SCENE = {
    "name": "small-house-3-users",
    "environment": "household",
    "owners": ["taro", "hanako", "jiro"],
    "relations": {
        "hanako": {"father": "taro", "brother": "jiro"},
        "jiro": {"father": "taro", "sister": "hanako"},
    },
    "areas": [
        {"name": "bedroom", "box": [-9.3, -1.5, -2.7, 3.1]},
        {"name": "kitchen", "box": [4.9, -5.5, 9.3, 3.1]},
    ],
    "model": {
        "concepts": 4,
        "position_components": 4,
        "weights": {"position": 1.0, "attribute": 1.0, "answer": 5.0},
    },
    "objects": [
        {
            "id": "cup-1",
            "class": "Cup",
            "x": -8.6,
            "y": 2.2,
            "color": "red",
            "size": "small",
            "shape": "round",
            "area": "bedroom",
            "owner": "hanako",
        },
        {
            "id": "cup-2",
            "class": "Cup",
            "x": 6.0,
            "y": 1.0,
            "color": "blue",
            "size": "small",
            "shape": "round",
            "area": "kitchen",
            "owner": "taro",
        },
        {
            "id": "clock-1",
            "class": "Clock",
            "x": 7.0,
            "y": 2.0,
            "color": "white",
            "area": "kitchen",
            "owner": "shared",
        },
        {
            "id": "book-1",
            "class": "Book",
            "x": -7.0,
            "y": 2.0,
            "color": "red",
            "area": "bedroom",
            "owner": "jiro",
        },
    ],
}


@pytest.fixture()
def scene_file(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(CONTRACT_SCENE, sort_keys=False))
    return path


def test_contract_example_scene_simulates(scene_file):
    r = actowl(
        "simulate", str(scene_file), "--method", "actowl", "--trials", "3", "--seed", "0", "--json"
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["scene"] == "small-house-3-users" and data["trials"] == 3 and data["seed"] == 0
    steps = data["steps"]
    assert [s["step"] for s in steps][:2] == [-1, 0]
    assert all(s["asked"] == max(s["step"], 0) for s in steps)
    assert {"step", "ari_mean", "ari_std", "accuracy_mean", "asked"} <= set(steps[0])


def test_simulate_json_is_byte_for_byte_reproducible():
    args = ("simulate", "exp1-small-house", "--trials", "3", "--seed", "7", "--json")
    a, b = actowl(*args), actowl(*args)
    assert a.returncode == 0, a.stderr
    assert a.stdout == b.stdout
    c = actowl("simulate", "exp1-small-house", "--trials", "3", "--seed", "8", "--json")
    assert c.stdout != a.stdout


def test_simulate_methods_and_ablations_act():
    """Every variant runs and changes what is learned; --max-questions is the default's prefix."""
    base = json.loads(run_inprocess("simulate", "example-small-house", "--trials", "2",
                                    "--particles", "30", "--json").stdout)  # fmt: skip
    assert (base["method"], base["trials"], base["seed"]) == ("actowl", 2, 0)
    variants = {
        ("--method", "no-llm"): "no-llm",
        ("--method", "ig-min"): "ig-min",
        ("--method", "random"): "random",
        ("--method", "llm-only"): "llm-only",
        ("--ablation", "color-only"): "actowl",
        ("--ablation", "attribute-only"): "actowl",
        ("--selector", "exact-ig"): "actowl",
    }
    seen = {json.dumps(base["steps"])}
    for extra, method in variants.items():
        particles = [] if "llm-only" in extra else ["--particles", "30"]  # it builds no learner
        r = run_inprocess("simulate", "example-small-house", "--trials", "2", *particles,
                          "--json", *extra)  # fmt: skip
        assert r.returncode == 0, (extra, r.stderr)
        data = json.loads(r.stdout)
        assert data["method"] == method, extra
        seen.add(json.dumps(data["steps"]))
        if extra == ("--method", "no-llm"):  # no pre-classification: every object is asked
            assert data["steps"][-1]["asked"] == 12 > base["steps"][-1]["asked"]
        if extra == ("--method", "llm-only"):  # the shared objects are right before any answer
            assert data["steps"][0]["accuracy_mean"] > base["steps"][0]["accuracy_mean"]
    assert len(seen) == 1 + len(variants), "a variant gave the default's steps: it did not act"
    r = run_inprocess("simulate", "example-small-house", "--trials", "2", "--particles", "30",
                      "--json", "--max-questions", "2")  # fmt: skip
    steps = json.loads(r.stdout)["steps"]
    assert [s["step"] for s in steps] == [-1, 0, 1, 2]
    assert steps == base["steps"][:4]


def _bad(tmp_path, mutate):
    data = json.loads(json.dumps(CONTRACT_SCENE))
    mutate(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    return path


BAD_SCENES = [
    (lambda d: d["objects"][0].update(owner="saburo"), "objects[cup-1].owner"),
    (lambda d: d["relations"]["hanako"].update(mother="yoko"), "relations[hanako].mother"),
    (lambda d: d["objects"][1].update(id="cup-1"), "objects[cup-1].id"),
    (lambda d: d["objects"][0].update(x=float("nan")), "objects[cup-1].x"),
    (lambda d: d["objects"][0].update(x="far"), "objects[cup-1].x"),
    (lambda d: d["objects"][0].update(color="purple"), "objects[cup-1].color"),
    (lambda d: d["objects"][0].update(size="huge"), "objects[cup-1].size"),
    (lambda d: d["objects"][0].update(shape="oval"), "objects[cup-1].shape"),
    (lambda d: d["objects"][0].update(area="garage"), "objects[cup-1].area"),
    (lambda d: d.update(owners=[]), "owners"),
    (lambda d: d.update(objects=[]), "objects"),
    (lambda d: d.update(owners="taro"), "owners"),
    (lambda d: d["objects"][2].pop("class"), "objects[clock-1].class"),
    (lambda d: d.pop("name"), "name"),
    (lambda d: d["objects"][0].update(colour="red"), "objects[cup-1].colour"),
]


@pytest.mark.parametrize("mutate,field", BAD_SCENES)
def test_bad_scene_exit_2_names_the_field(tmp_path, mutate, field):
    path = _bad(tmp_path, mutate)
    for cmd in (
        ["simulate", str(path), "--trials", "1", "--json"],
        ["ownership", str(path), "--json"],
    ):
        r = run_inprocess(*cmd)
        assert r.returncode == 2, r.stderr
        assert field in r.stderr, r.stderr
        assert "Traceback" not in r.stderr and r.stdout == ""


def test_several_problems_are_all_reported(tmp_path):
    def mutate(d):
        d["objects"][0]["color"] = "purple"
        d["objects"][1]["owner"] = "nobody"

    r = actowl("simulate", str(_bad(tmp_path, mutate)), "--json")  # the real process, once
    assert r.returncode == 2
    assert "objects[cup-1].color" in r.stderr and "objects[cup-2].owner" in r.stderr


def test_unreadable_inputs(tmp_path):
    r = actowl("simulate", str(tmp_path / "missing.yaml"))
    assert r.returncode == 2 and "no such file" in r.stderr
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: [unclosed\n")
    r = actowl("simulate", str(broken))
    assert r.returncode == 2 and "not valid YAML" in r.stderr and "Traceback" not in r.stderr
    r = actowl("simulate", "example-small-house", "--method", "oracle")
    assert r.returncode == 2 and "--method" in r.stderr


def test_ownership_json(scene_file, tmp_path):
    answers = tmp_path / "answers.yaml"
    answers.write_text(
        yaml.safe_dump(
            [
                {"object": "cup-1", "answer": "hanako"},
                {"object": "book-1", "text": "it's my brother's", "responder": "hanako"},
            ]
        )
    )
    r = actowl(
        "ownership",
        str(scene_file),
        "--answers",
        str(answers),
        "--particles",
        "100",
        "--seed",
        "0",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    objs = {o["id"]: o for o in data["objects"]}
    assert objs["cup-1"]["owner"] == "hanako" and objs["cup-1"]["confidence"] >= 0.9
    assert objs["book-1"]["owner"] == "jiro"
    assert objs["clock-1"]["owner"] == "shared"  # pre-classified
    for o in data["objects"]:
        assert sum(o["probabilities"].values()) == pytest.approx(1.0, abs=1e-5)
        assert set(o["probabilities"]) == {"taro", "hanako", "jiro", "shared"}
    r2 = actowl("ownership", str(scene_file), "--no-preclassify", "--json")
    assert r2.returncode == 0


@pytest.mark.parametrize(
    "items,field",
    [
        ([{"object": "mug-9", "answer": "taro"}], "answers[mug-9].object"),
        ([{"object": "cup-1", "answer": "saburo"}], "answers[cup-1].answer"),
        ([{"object": "cup-1", "text": "mine", "responder": "yoko"}], "answers[cup-1].responder"),
        ({"object": "cup-1"}, "must hold a list"),
    ],
)
def test_bad_answers_are_refused(scene_file, tmp_path, items, field):
    answers = tmp_path / "answers.json"
    answers.write_text(json.dumps(items))
    r = run_inprocess("ownership", str(scene_file), "--answers", str(answers), "--json")
    assert r.returncode == 2 and field in r.stderr and "Traceback" not in r.stderr


def test_interpret_single_and_batch(scene_file):
    r = actowl("interpret", str(scene_file), "--responder", "hanako", "it's my father's", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["owner"] == "taro"
    lines = [
        {"text": "mine", "responder": "jiro"},
        {"text": "no idea", "responder": "taro"},
        {"text": "it's shared", "responder": "taro"},
        {"text": "Hanako's"},
    ]
    r = actowl(
        "interpret",
        str(scene_file),
        "--batch",
        stdin="\n".join(json.dumps(x) for x in lines) + "\n",
    )
    assert r.returncode == 0, r.stderr
    got = [json.loads(x)["owner"] for x in r.stdout.splitlines()]
    assert got == ["jiro", "unknown", "shared", "hanako"]
    r = actowl("interpret", str(scene_file), "--batch", stdin="not json\n")
    assert r.returncode == 2 and "stdin line 1" in r.stderr


def test_generate_writes_a_valid_scene(tmp_path):
    out = tmp_path / "gen.yaml"
    r = actowl(
        "generate",
        str(out),
        "--kind",
        "laboratory",
        "--owners",
        "4",
        "--objects",
        "30",
        "--seed",
        "2",
    )
    assert r.returncode == 0, r.stderr
    r = actowl(
        "simulate", str(out), "--trials", "1", "--particles", "20", "--max-questions", "3", "--json"
    )
    assert r.returncode == 0, r.stderr


def test_free_text_answers_give_the_same_result_as_structured_at_zero_noise():
    base = ("simulate", "exp1-small-house", "--trials", "4", "--seed", "1", "--json")
    free = actowl(*base, "--free-text")
    structured = run_inprocess(*base, "--structured")
    assert free.returncode == 0, free.stderr
    assert json.loads(free.stdout) == json.loads(structured.stdout)


def test_noisy_simulated_user_options():
    r = run_inprocess(
        "simulate",
        "exp1-small-house",
        "--trials",
        "3",
        "--json",
        "--typo-rate",
        "0.3",
        "--wrong-answer-rate",
        "0.2",
        "--unknown-rate",
        "0.2",
    )
    assert r.returncode == 0, r.stderr
    clean = run_inprocess("simulate", "exp1-small-house", "--trials", "3", "--json")
    assert json.loads(r.stdout)["steps"] != json.loads(clean.stdout)["steps"]
    bad = run_inprocess("simulate", "exp1-small-house", "--typo-rate", "1.5")
    assert bad.returncode == 2


def test_the_documented_examples_run(tmp_path):
    """The scene example of docs/interface.md loads and runs as written, and so do its commands."""
    text = (ROOT / "docs" / "interface.md").read_text()
    block = text.split("```yaml", 1)[1].split("```", 1)[0]
    scene = tmp_path / "scene.yaml"
    scene.write_text(block)
    r = run_inprocess(
        "simulate", str(scene), "--method", "actowl", "--trials", "20", "--seed", "0", "--json"
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["scene"] == "small-house-3-users"
    answers = tmp_path / "answers.yaml"
    answers.write_text(
        '- {object: cup-1, answer: hanako}\n- {object: cup-1, text: "it\'s mine", responder: hanako}\n'
    )
    r = run_inprocess(
        "ownership",
        str(scene),
        "--answers",
        str(answers),
        "--particles",
        "100",
        "--seed",
        "0",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    obj = json.loads(r.stdout)["objects"][0]
    assert obj["id"] == "cup-1" and obj["owner"] == "hanako"
    r = run_inprocess(
        "interpret", str(scene), "--responder", "hanako", "it's my father's", "--json"
    )
    assert json.loads(r.stdout)["owner"] == "taro"


def test_simulate_with_the_deviation_calibration_and_a_bad_calibration_name():
    def stop(*extra):
        r = run_inprocess(
            "simulate", "example-small-house", "--trials", "1", "--particles", "20",
            "--confidence", "0.9", "--json", *extra,
        )  # fmt: skip
        assert r.returncode == 0, r.stderr
        data = json.loads(r.stdout)
        assert data["confidence"] == 0.9
        return data["stop"]

    plain, calibrated = stop(), stop("--calibration", "deviation")
    # the learned deviation rate tempers the probabilities: the stop comes later, still right
    assert calibrated["questions_mean"] > plain["questions_mean"]
    assert calibrated["accuracy_mean"] >= 0.9
    r = run_inprocess("simulate", "example-small-house", "--calibration", "platt")
    assert r.returncode == 2
    assert "--calibration" in r.stderr and "deviation" in r.stderr

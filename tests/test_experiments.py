"""The experiment harness: structure, determinism across backends, efficiency, CLI errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from actowl.experiments.harness import (
    VARIANTS,
    build_document,
    efficiency,
    make_tasks,
    questions_to_reach,
    run_experiments,
    strip_timing,
)
from actowl.experiments.report import evaluate_claims, write_outputs
from actowl.experiments.simulation import StepRecord, TrialResult, trial_seeds

FAST = dict(trials=2, particles=8, max_questions=3)
VARIANTS_FAST = ["actowl", "random", "no-llm", "color-only"]


def canonical(doc):
    return json.dumps(strip_timing(doc), indent=1, ensure_ascii=False)


@pytest.fixture(scope="module")
def serial_doc():
    return run_experiments(["exp1"], variants=VARIANTS_FAST, workers=1, **FAST)


def test_document_structure(serial_doc):
    doc = serial_doc
    assert doc["format"] == "actowl-experiment/1"
    assert doc["complete"] is True
    assert doc["config"]["trials"] == {"exp1": 2}
    exp = doc["experiments"]["exp1"]
    assert exp["scene"] == "exp1-small-house"
    assert exp["seeds"] == trial_seeds(0, 2)
    assert exp["finished"] == exp["expected"] == 8
    # runs in (variant, trial) order, paired seeds across methods
    assert [(r["variant"], r["trial"]) for r in exp["runs"]] == [
        (v, j) for v in VARIANTS_FAST for j in range(2)
    ]
    for r in exp["runs"]:
        assert r["seed"] == exp["seeds"][r["trial"]]
        assert r["method"] == VARIANTS[r["variant"]][0]
        assert r["ablation"] == VARIANTS[r["variant"]][1]
        # steps -1, 0, 1..3 (max_questions 3)
        assert [s["step"] for s in r["steps"]] == [-1, 0, 1, 2, 3]
        assert [s["asked"] for s in r["steps"]] == [0, 0, 1, 2, 3]
        assert r["steps"][0]["object_id"] is None and r["steps"][0]["ig"] is None
        for s in r["steps"][2:]:
            assert s["object_id"] is not None and s["ig"] >= -1e-12
        t = r["timing"]
        assert len(t["select_seconds"]) == len(t["update_seconds"]) == 5
    rows = exp["summary"]["actowl"]
    assert [r["step"] for r in rows] == [-1, 0, 1, 2, 3]
    assert rows[2]["ig_trials"] == 2
    assert set(exp["efficiency"]["ari"]["actowl"]) == {"≥0.9", "=1.0"}
    assert "execution" in doc
    # the shared objects of exp1 are never asked by actowl; no-llm may ask them
    shared = {"clock-1", "potted-plant-1", "trash-bin-can-1"}
    asked = {s["object_id"] for r in exp["runs"] if r["variant"] == "actowl" for s in r["steps"]}
    assert not (asked & shared)


def test_same_seed_same_bytes(serial_doc):
    again = run_experiments(["exp1"], variants=VARIANTS_FAST, workers=1, **FAST)
    assert canonical(again) == canonical(serial_doc)
    other = run_experiments(["exp1"], variants=VARIANTS_FAST, workers=1, seed=1, **FAST)
    assert canonical(other) != canonical(serial_doc)


def test_loky_two_workers_matches_serial(serial_doc):
    par = run_experiments(["exp1"], variants=VARIANTS_FAST, workers=2, **FAST)
    assert canonical(par) == canonical(serial_doc)
    assert par["execution"]["workers"] == 2


def test_dask_local_cluster_matches_serial(serial_doc):
    from dask import distributed

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        doc = run_experiments(
            ["exp1"],
            variants=VARIANTS_FAST,
            backend="dask",
            scheduler=cluster.scheduler_address,
            **FAST,
        )
    assert canonical(doc) == canonical(serial_doc)


def _trial(values, seed=0):
    steps = [StepRecord(step=-1, ari=values[0], accuracy=values[0], asked=0)]
    steps += [
        StepRecord(step=t, ari=v, accuracy=v, asked=max(t, 0))
        for t, v in enumerate(values[1:], start=0)
    ]
    return TrialResult("actowl", seed, steps)


def test_questions_to_reach_hand_made():
    t = _trial([0.1, 0.2, 0.95, 0.5, 0.92, 1.0, 1.0])  # steps -1, 0, 1..5; asked 0,0,1..5
    assert questions_to_reach(t.steps, 0.9) == 1
    assert questions_to_reach(t.steps, 0.9, stay=True) == 3
    assert questions_to_reach(t.steps, 1.0) == 4
    assert questions_to_reach(t.steps, 1.0, stay=True) == 4
    never = _trial([0.1, 0.2, 0.5, 0.89])
    assert questions_to_reach(never.steps, 0.9) is None
    assert questions_to_reach(never.steps, 0.9, stay=True) is None
    at_start = _trial([0.95, 1.0, 1.0])
    assert questions_to_reach(at_start.steps, 0.9) == 0


def test_efficiency_table_hand_made():
    trials = [
        _trial([0.1, 0.2, 0.95, 0.5, 0.92, 1.0, 1.0]),  # ≥0.9 first 1, stays 3; =1 at 4
        _trial([0.1, 0.3, 0.4, 0.9, 0.9, 0.9, 0.9]),  # ≥0.9 first 2, stays 2; =1 never
        _trial([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]),  # never
    ]
    table = efficiency(trials, "ari")
    assert table["≥0.9"] == {
        "trials": 3,
        "first_mean": 1.5,
        "first_never": 1,
        "stay_mean": 2.5,
        "stay_never": 1,
    }
    assert table["=1.0"] == {
        "trials": 3,
        "first_mean": 4.0,
        "first_never": 2,
        "stay_mean": 4.0,
        "stay_never": 2,
    }
    # the same numbers from run records (dicts), as the runner stores them
    records = [
        {"steps": [{"asked": s.asked, "ari": s.ari, "accuracy": s.accuracy} for s in t.steps]}
        for t in trials
    ]
    assert efficiency(records, "ari") == table


def test_outputs_and_claims(tmp_path, serial_doc):
    written = write_outputs(serial_doc, tmp_path, command="actowl experiment exp1")
    assert {p.name for p in written.values()} == {"results.json", "results.csv", "report.md"}
    lines = (tmp_path / "results.csv").read_text().splitlines()
    assert lines[0].startswith("experiment,scene,method,base_method,ablation,trial,seed,step")
    assert len(lines) == 1 + 8 * 5  # 4 variants x 2 trials x 5 steps
    # each figure decodes as a 6.4 x 3.8 in PNG at 100 dpi and draws the methods it compares
    # in their colours: the comparisons ActOwL and No-LLM (Random's grey is also the axes'),
    # the ablations ActOwL and colour-only, and not the other way round
    from matplotlib import colors, image

    from actowl.experiments.figures import STYLE

    def drawn(pixels, variant):
        rgb = np.array(colors.to_rgb(STYLE[variant][0]))
        return int(np.all(np.abs(pixels[..., :3] - rgb) <= 1.5 / 255, axis=-1).sum())

    compared = ("actowl", "no-llm")
    shown_in = {"ari": compared, "ig": compared, "accuracy": compared}
    shown_in["ablation"] = ("actowl", "color-only")
    for kind, shown in shown_in.items():
        pixels = image.imread(tmp_path / "figures" / f"exp1-{kind}.png")
        assert pixels.shape == (380, 640, 4), kind
        for variant in shown:
            assert drawn(pixels, variant) > 20, (kind, variant)
        left_out = "no-llm" if kind == "ablation" else "color-only"
        assert drawn(pixels, left_out) == 0, (kind, left_out)
    report = (tmp_path / "report.md").read_text()
    assert "](figures/exp1-ari.png)" in report
    assert "actowl experiment exp1" in report
    # hand-written notes survive regeneration
    (tmp_path / "report.md").write_text(report.replace("_No notes yet._", "Colour decides exp1."))
    write_outputs(serial_doc, tmp_path, command="actowl experiment exp1")
    assert "Colour decides exp1." in (tmp_path / "report.md").read_text()
    claims = evaluate_claims(serial_doc)
    assert {c.experiment for c in claims} == {"exp1"}
    # the verdicts, from the summary by hand: with actowl, random, no-llm and colour-only the
    # claims that need IG-min, LLM-only or the other ablations are not run; No-LLM is slower
    # when ActOwL's mean ARI over steps 1..3 is higher; ActOwL's curve has 3 steps, so it
    # converges by the paper's step 9
    summary = serial_doc["experiments"]["exp1"]["summary"]

    def mean_ari(variant):
        rows = {r["step"]: r["ari_mean"] for r in summary[variant]}
        return (rows[1] + rows[2] + rows[3]) / 3

    slower = "held" if mean_ari("actowl") > mean_ari("no-llm") else "did not hold"
    verdicts = ["not run", slower, "not run", "not run", "not run", "held"]
    assert [c.verdict for c in claims] == verdicts
    assert claims[1].claim == "No-LLM learns more slowly than ActOwL"
    assert f"ActOwL {mean_ari('actowl'):.3f}" in claims[1].evidence
    # without timing the files hold no wall-clock field
    write_outputs(serial_doc, tmp_path / "nt", command="x", timing=False)
    data = json.loads((tmp_path / "nt" / "results.json").read_text())
    assert "execution" not in data and "timing" not in data["experiments"]["exp1"]["runs"][0]


def _synthetic(curves, paper):
    """An experiment block with the given mean ARI per step 0, 1, 2, ... for each method."""
    return {
        "summary": {
            v: [{"step": t, "ari_mean": a} for t, a in enumerate(c)] for v, c in curves.items()
        },
        "efficiency": {"ari": {v: {"≥0.9": {"stay_mean": 2.0, "stay_never": 0}} for v in curves}},
        "paper_convergence_step": paper,
    }


def test_claim_verdicts_follow_the_numbers():
    """Curves chosen by hand so that each verdict is known (mean ARI over steps 1..4)."""
    exp1 = {
        "actowl": [0, 0.5, 0.8, 0.9, 1.0],  # mean 0.8, converges at step 4
        "ig-min": [0, 0.4, 0.7, 0.95, 1.0],  # above ActOwL at step 3 only
        "random": [0, 0.2, 0.3, 0.5, 0.6],
        "no-llm": [0, 0.3, 0.6, 0.8, 1.0],  # 0.675
        "llm-only": [0, 0.6, 0.6, 0.6, 0.6],  # 0.6
        "color-only": [0, 0.6, 0.9, 1.0, 1.0],  # 0.875
        "position-only": [0, 0.4, 0.5, 0.6, 0.7],  # 0.55
        "attribute-only": [0, 0.9, 0.9, 0.9, 0.9],  # 0.9
    }
    exp2 = {
        "actowl": [0, 0.5, 0.6, 0.7],  # mean 0.6, final 0.7
        "no-llm": [0, 0.2, 0.4, 0.9],  # mean 0.5, final 0.9: one of the two
        "random": [0, 0.1, 0.2, 0.3],
        "ig-min": [0, 0.9, 0.9, 0.9],
    }
    exp3 = {v: [0, 0.5, 0.5] for v in ("actowl", "ig-min", "random", "no-llm", "llm-only")}
    exp3["actowl"] = [0, 0.2, 0.6, 0.61, 0.9]  # converges at step 4, the paper says 3
    doc = {
        "experiments": {
            "exp1": _synthetic(exp1, 9),
            "exp2": _synthetic(exp2, 16),
            "exp3": _synthetic(exp3, 3),
        }
    }
    got = [(c.experiment, c.verdict) for c in evaluate_claims(doc)]
    assert got == [
        ("exp1", "partly held"),  # highest at 3 of 4 steps
        ("exp1", "held"),  # 0.8 > 0.675
        ("exp1", "held"),  # 0.8 > 0.6
        (
            "exp1",
            "partly held",
        ),  # colour-only 0.875 above ActOwL and position-only, not attribute-only
        ("exp1", "partly held"),  # ActOwL 0.8 above position-only 0.55, not attribute-only 0.9
        ("exp1", "held"),  # converges at step 4 <= 9
        ("exp2", "partly held"),  # No-LLM below in mean, above at the end
        ("exp2", "partly held"),  # above Random, below IG-min
        ("exp2", "held"),
        ("exp3", "held"),  # over steps 1..4: ActOwL 0.5775, the others 0.5 (carried)
        ("exp3", "held"),
        ("exp3", "did not hold"),  # step 4 > 3
    ]
    # a method that always wins holds every-step; one that never does, does not
    exp1["actowl"] = [0, 1.0, 1.0, 1.0, 1.0]
    assert evaluate_claims({"experiments": {"exp1": _synthetic(exp1, 9)}})[0].verdict == "held"
    exp1["actowl"] = [0, 0.0, 0.0, 0.0, 0.0]
    first = evaluate_claims({"experiments": {"exp1": _synthetic(exp1, 9)}})
    assert first[0].verdict == "did not hold" and first[1].verdict == "did not hold"


def test_interrupted_document_keeps_finished():
    tasks = make_tasks(["exp1"], trials=2, variants=["random"], particles=4, max_questions=1)
    from actowl.experiments.harness import run_task

    done = [run_task(tasks[1])]
    doc = build_document(
        ["exp1"],
        tasks,
        done,
        seed=0,
        variants=["random"],
        particles=4,
        max_questions=1,
        interrupted=True,
    )
    assert doc["complete"] is False
    assert doc["experiments"]["exp1"]["finished"] == 1
    assert [r["trial"] for r in doc["experiments"]["exp1"]["runs"]] == [1]


@pytest.mark.parametrize(
    "args, message",
    [
        (["experiment", "exp9"], "unknown experiment 'exp9'"),
        (["experiment", "exp1", "--workers", "0"], "--workers must be at least 1"),
        (["experiment", "exp1", "--methods", "magic"], "unknown method 'magic'"),
        (["experiment", "exp1", "--backend", "spark"], "--backend"),
        (["experiment", "exp1", "--scheduler", "tcp://127.0.0.1:1"], "--scheduler needs"),
    ],
)
def test_cli_errors_exit_2(args, message, tmp_path):
    from actowl.cli.main import app

    result = CliRunner().invoke(app, [*args, "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert message in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


def test_cli_unreachable_scheduler(tmp_path):
    from actowl.cli.main import app

    result = CliRunner().invoke(
        app,
        [
            "experiment",
            "exp1",
            "--backend",
            "dask",
            "--scheduler",
            "tcp://127.0.0.1:9",
            "--out",
            str(tmp_path / "o"),
        ],
    )
    assert result.exit_code == 2
    assert "cannot reach tcp://127.0.0.1:9" in result.output
    assert "Traceback" not in result.output


def test_cli_runs_and_prints_report(tmp_path):
    from actowl.cli.main import app

    result = CliRunner().invoke(
        app,
        [
            "experiment",
            "exp1",
            "--trials",
            "1",
            "--particles",
            "4",
            "--max-questions",
            "2",
            "--methods",
            "actowl,llm-only",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 0, result.output
    assert f"report: {tmp_path / 'report.md'}" in result.output
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["config"]["methods"] == ["actowl", "llm-only"]

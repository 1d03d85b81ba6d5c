"""The benchmark: the suite, the per-trial numbers, calibration, determinism, the command."""

from __future__ import annotations

import csv
import json

import pytest
from typer.testing import CliRunner

from actowl.experiments.benchmark import (
    COLOR_LEVELS,
    PAPER,
    VARIANTS,
    BenchTask,
    ari_after,
    available_variants,
    calibration_counts,
    candidate_beliefs,
    expected_calibration_error,
    families,
    make_tasks,
    merge_calibration,
    profile_suite,
    profile_summary,
    questions_to_accuracy,
    reliability,
    run_benchmark,
    run_benchmark_task,
    scene_summary,
    scene_trial_seeds,
    stop_index,
    suite,
    summarise,
    targets,
    trial_metrics,
)
from actowl.experiments.harness import strip_timing
from actowl.experiments.simulation import StepRecord, TrialResult
from actowl.scenes.scene import load_scene

FAST = dict(quick=True, variants=[PAPER, "exact-ig"], particles=16)


# -- the suite ------------------------------------------------------------------------------
def test_suite_size_and_ranges():
    specs = suite()
    assert len(specs) >= 30
    assert len({s.key for s in specs}) == len(specs)
    assert [s.index for s in specs] == list(range(len(specs)))
    assert {s.kind for s in specs} == {"household", "laboratory"}
    assert all(2 <= s.owners <= 10 for s in specs)
    assert all(10 <= s.objects <= 200 for s in specs)
    assert {s.owners for s in specs} >= {2, 10} and {s.objects for s in specs} >= {10, 200}
    assert {s.color_strength for s in specs} == {1.0, 0.8, 0.5, 0.2}
    assert {s.inconsistency for s in specs} == {0.0, 0.1, 0.3}
    assert all(2 <= s.trials <= 3 for s in specs)
    # most scenes have at most 80 objects, a few large ones up to 200
    large = [s for s in specs if s.objects > 80]
    assert 1 <= len(large) <= 5 and len(specs) - len(large) >= 30
    # every family has several scenes; kind x colour families cover every colour level
    fams = families(specs)
    assert len(fams) == 9
    for f in fams:
        assert sum(s.family == f for s in specs) >= 3
    for kind in ("household", "laboratory"):
        for color in COLOR_LEVELS:
            assert f"{kind} · {color}" in fams


def test_suite_scenes_are_valid_and_fixed():
    specs = suite()
    for s in specs[:: len(specs) // 6]:
        data = s.data()
        assert data == s.data()  # the suite is generated from fixed seeds
        scene = load_scene(data)
        assert len(scene.objects) == s.objects and len(scene.owners) == s.owners
        assert scene.environment == s.kind
    quick = suite(quick=True)
    assert 1 <= len(quick) <= 3 and all(s.objects <= 12 and s.trials == 1 for s in quick)


def test_tasks_are_paired_across_variants():
    specs = suite()[:3]
    tasks = make_tasks(specs, [PAPER, "exact-ig"], seed=5)
    assert len(tasks) == sum(2 * s.trials for s in specs)
    for s in specs:
        seeds = scene_trial_seeds(5, s.index, s.trials)
        for v in (PAPER, "exact-ig"):
            assert [t.seed for t in tasks if t.scene == s and t.variant == v] == seeds
    # different scenes get different trial seeds, a different master seed changes them
    assert scene_trial_seeds(5, 0, 3) != scene_trial_seeds(5, 1, 3)
    assert scene_trial_seeds(5, 0, 3) != scene_trial_seeds(6, 0, 3)


# -- per-trial numbers on hand-made trials --------------------------------------------------
def _trial(acc, ari, conf=None):
    """Steps −1, 0, 1, ... with these accuracies, ARIs and min confidences."""
    steps = []
    for j, (a, r) in enumerate(zip(acc, ari, strict=True)):
        step = j - 1
        steps.append(
            {
                "step": step,
                "asked": max(step, 0),
                "accuracy": a,
                "ari": r,
                "min_confidence": None if conf is None else conf[j],
            }
        )
    return steps


def test_questions_to_threshold_and_ari_after_u():
    acc = [0.2, 0.3, 0.5, 0.9, 0.85, 1.0, 1.0]
    ari = [0.0, 0.1, 0.4, 0.6, 0.7, 0.95, 1.0]
    steps = _trial(acc, ari)
    assert questions_to_accuracy(steps, 0.9) == 2
    assert questions_to_accuracy(steps, 1.0) == 4
    assert questions_to_accuracy(steps, 0.2) == 0
    assert ari_after(steps, 3) == 0.7
    assert ari_after(steps, 0) == 0.1  # after the pre-classification, not step -1
    assert ari_after(steps, 99) == 1.0  # the trial ended earlier: its final ARI
    never = _trial([0.2, 0.3, 0.5, 0.8], [0, 0, 0, 0])
    assert questions_to_accuracy(never, 0.9) is None
    # the same from StepRecords of a TrialResult
    rec = TrialResult(
        "actowl",
        0,
        [StepRecord(step=s["step"], ari=s["ari"], accuracy=s["accuracy"], asked=s["asked"])
         for s in steps],
    )  # fmt: skip
    assert questions_to_accuracy(rec.steps, 0.9) == 2
    assert ari_after(rec.steps, 3) == 0.7


def test_stop_and_trial_metrics():
    acc = [0.2, 0.3, 0.5, 0.9, 0.85, 1.0]
    conf = [None, 0.3, 0.5, 0.89, 0.95, 1.0]
    steps = _trial(acc, [0.0] * 6, conf)
    assert stop_index(steps, 0.9) == 4  # step 3: the first with min confidence >= 0.9
    assert stop_index(steps, 0.5) == 2
    assert stop_index(steps, 0.99) == 5  # the last step
    m = trial_metrics(steps, owners=2, tau=0.9)
    assert m == {
        "q_0.9": 2,
        "q_1.0": 4,
        "questions": 4,
        "ari_after_u": 0.0,
        "stop_questions": 3,
        "stop_accuracy": 0.85,
    }
    # a trial that never gets confident stops when no candidate is left (min confidence 1.0)
    steps = _trial([0.2, 0.5, 0.7, 1.0], [0.0] * 4, [None, 0.2, 0.6, 1.0])
    assert trial_metrics(steps, 1)["stop_questions"] == 2
    # no recorded beliefs: no stop
    assert trial_metrics(_trial([0.2, 0.5], [0, 0]), 1)["stop_questions"] is None


def test_candidate_beliefs_are_the_learners_candidates():
    def rec(step, asked_id, beliefs, candidates):
        return StepRecord(step=step, ari=0.0, accuracy=0.0, asked=max(step, 0),
                          object_id=asked_id, beliefs=beliefs, candidates=candidates)  # fmt: skip

    b = lambda p1, p2, p3: (  # noqa: E731
        ("a", "u", p1, True),
        ("b", "v", p2, False),
        ("clock", "shared", p3, True),
    )
    steps = [rec(-1, None, b(0.5, 0.5, 0.5), ("a", "b", "clock")),
             rec(0, None, b(0.4, 0.6, 0.99), ("a", "b")),
             rec(1, "a", b(1.0, 0.7, 0.99), ("b",))]  # fmt: skip
    out = candidate_beliefs(steps)
    assert out == [None, [(0.4, True), (0.6, False)], [(0.7, False)]]
    soft = [rec(1, "a", b(1.0, 0.7, 0.99), ("b", "clock"))]  # a soft-shared object stays one
    assert candidate_beliefs(soft) == [[(0.7, False), (0.99, True)]]
    assert candidate_beliefs([rec(1, "a", b(1.0, 0.7, 0.99), None)]) == [None]


# -- calibration ----------------------------------------------------------------------------
def test_calibration_and_ece_known_answer():
    rows = [(0.95, True)] * 3 + [(0.95, False)] + [(0.55, True)] * 3 + [(0.55, False)] * 3
    c = calibration_counts(rows)
    assert c["count"] == [0, 0, 0, 0, 0, 6, 0, 0, 0, 4]
    assert c["correct"] == [0, 0, 0, 0, 0, 3, 0, 0, 0, 3]
    bins = reliability(c)
    assert [(b["low"], b["count"]) for b in bins] == [(0.5, 6), (0.9, 4)]
    assert bins[1]["confidence"] == pytest.approx(0.95) and bins[1]["accuracy"] == 0.75
    # ECE = 0.6 |0.5 - 0.55| + 0.4 |0.75 - 0.95| = 0.03 + 0.08
    assert expected_calibration_error(c) == pytest.approx(0.11)
    # probability 1 falls in the last bin; merging adds counts exactly
    one = calibration_counts([(1.0, True), (0.0, False)])
    assert one["count"][-1] == 1 and one["count"][0] == 1
    merged = merge_calibration([c, one])
    assert merged["count"][-1] == 5 and merged["correct"][-1] == 4
    assert expected_calibration_error(calibration_counts([])) is None
    perfect = calibration_counts([(0.75, True)] * 3 + [(0.75, False)])
    assert expected_calibration_error(perfect) == pytest.approx(0.0)


# -- summaries ------------------------------------------------------------------------------
def _run(scene, variant, trial, q9, q10, questions, stop_acc=1.0):
    return {
        "scene": scene.key,
        "index": scene.index,
        "family": scene.family,
        "variant": variant,
        "trial": trial,
        "seed": 0,
        "beliefs": True,
        "steps": [],
        "metrics": {
            "q_0.9": q9,
            "q_1.0": q10,
            "questions": questions,
            "ari_after_u": 0.5,
            "stop_questions": questions,
            "stop_accuracy": stop_acc,
        },
        "calibration": calibration_counts([(0.95, True)]),
    }


def test_scene_summary_and_paired_saving():
    s0, s1 = suite()[0], suite()[4]
    runs = [
        _run(s0, PAPER, 0, 10, 20, 30),
        _run(s0, PAPER, 1, None, None, 30),  # never: counts its 30 questions
        _run(s0, "exact-ig", 0, 8, 20, 30),
        _run(s0, "exact-ig", 1, 12, 20, 30, stop_acc=0.6),
        _run(s1, PAPER, 0, 10, 10, 10),
        _run(s1, "exact-ig", 0, 5, 10, 10),
    ]
    row = scene_summary(runs[:2])
    assert row["q_0.9"] == 10 and row["never_0.9"] == 1 and row["qc_0.9"] == 20
    assert scene_summary(runs[2:4])["stop_ok"] == 0.5
    summary = summarise(runs, [s0, s1], [PAPER, "exact-ig"])
    g = summary["overall"]["exact-ig"]
    # per-scene savings 1 - 10/20 = 0.5 and 1 - 5/10 = 0.5; means 7.5 vs 15
    assert g["saving_0.9"] == pytest.approx(0.5)
    assert g["saving_0.9_of_means"] == pytest.approx(0.5)
    assert g["stop_ok_scenes"] == 0.5  # s0: mean accuracy at the stop (1.0 + 0.6) / 2 < 0.9
    assert summary["best"] == "exact-ig"
    assert set(summary["families"]) == {s0.family, s1.family}
    verdict = {t["target"]: t["met"] for t in summary["targets"]}
    assert verdict == {"saving": True, "stop": False, "ece": True}


def test_targets_fail_when_a_family_needs_more():
    overall = {
        PAPER: {"saving_0.9": None},
        "x": {"saving_0.9": 0.4, "saving_0.9_of_means": 0.3, "stop_ok_scenes": 0.95,
              "stop_questions": 4.0},
    }  # fmt: skip
    fams = {"f1": {PAPER: {"qc_0.9": 10.0}, "x": {"qc_0.9": 5.0}},
            "f2": {PAPER: {"qc_0.9": 10.0}, "x": {"qc_0.9": 11.0}}}  # fmt: skip
    calib = {"x": {"ece": 0.06}, PAPER: {"ece": 0.1}}
    out = {t["target"]: t for t in targets(overall, fams, calib, "x")}
    assert out["saving"]["met"] is False and out["saving"]["worse_families"] == ["f2"]
    assert out["stop"]["met"] is True
    assert out["ece"]["met"] is False


# -- running --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def quick_doc():
    return run_benchmark(workers=1, **FAST)


def test_quick_document(quick_doc):
    doc = quick_doc
    assert doc["format"] == "actowl-benchmark/1" and doc["complete"] is True
    specs = suite(quick=True)
    households = profile_suite(quick=True)
    assert doc["expected"] == doc["finished"] == (len(specs) + 2 * len(households)) * 2
    assert [(r["scene"], r["variant"]) for r in doc["runs"]] == [
        (s.key, v) for s in specs for v in (PAPER, "exact-ig")
    ]
    for r in doc["runs"]:
        m = r["metrics"]
        assert m["q_1.0"] is not None and m["q_0.9"] <= m["q_1.0"] <= m["questions"]
        if doc["beliefs"]:
            assert 0 <= m["stop_questions"] <= m["questions"]
            assert sum(r["calibration"]["count"]) > 0
    assert set(doc["summary"]["overall"]) == {PAPER, "exact-ig"}


def test_deterministic_across_workers(quick_doc):
    again = run_benchmark(workers=1, **FAST)
    parallel = run_benchmark(workers=2, **FAST)
    a = json.dumps(strip_timing(quick_doc), sort_keys=True)
    assert a == json.dumps(strip_timing(again), sort_keys=True)
    assert a == json.dumps(strip_timing(parallel), sort_keys=True)
    other = run_benchmark(workers=1, seed=1, **FAST)
    assert [r["seed"] for r in other["runs"]] != [r["seed"] for r in quick_doc["runs"]]


def test_stop_matches_run_trial_confidence():
    """The stop read off a full run is where run_trial(confidence=τ) stops."""
    from actowl.experiments.benchmark import _priors, _scene
    from actowl.experiments.simulation import run_trial

    spec = suite(quick=True)[1]
    for variant in [v for v in (PAPER, "soft") if v in available_variants()]:
        rec = run_benchmark_task(BenchTask(spec, variant, 0, 77, particles=16))
        config = VARIANTS[variant].learner_config(16)
        stopped = run_trial(
            _scene(spec), "actowl", 77, config, priors=dict(_priors(spec)), confidence=0.9
        )
        last = stopped.steps[-1]
        assert rec["metrics"]["stop_questions"] == last.asked, variant
        assert rec["metrics"]["stop_accuracy"] == pytest.approx(last.accuracy), variant


# -- the command ----------------------------------------------------------------------------
def invoke(*args):
    from actowl.cli.main import app

    return CliRunner().invoke(app, ["benchmark", *args])


def test_cli_quick_end_to_end(tmp_path):
    out = tmp_path / "bench"
    r = invoke("--quick", "--out", str(out), "--workers", "1", "--particles", "16",
               "--variants", "paper,exact-ig", "--no-timing")  # fmt: skip
    assert r.exit_code == 0, r.output
    assert "report:" in r.stdout
    for name in ("results.json", "results.csv", "report.md", "figures/questions-to-0.9.png"):
        assert (out / name).is_file(), name
    report = (out / "report.md").read_text()
    assert "## Targets" in report and "## Per family" in report and "exact-ig" in report
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(rows) == 4 and {r["variant"] for r in rows} == {PAPER, "exact-ig"}
    assert "seconds" not in rows[0]
    doc = json.loads((out / "results.json").read_text())
    assert "execution" not in doc
    # the notes section is kept when the report is regenerated
    text = report.replace("_No notes yet._", "Kept by hand.")
    (out / "report.md").write_text(text)
    r = invoke("--quick", "--out", str(out), "--workers", "1", "--particles", "16",
               "--variants", "paper", "--no-timing")  # fmt: skip
    assert r.exit_code == 0, r.output
    assert "Kept by hand." in (out / "report.md").read_text()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--tau", "0"], "--tau must be in (0, 1]"),
        (["--tau", "1.5"], "--tau must be in (0, 1]"),
        (["--workers", "0"], "--workers must be at least 1"),
        (["--trials", "0"], "--trials must be at least 1"),
        (["--particles", "0"], "--particles: must be >= 1"),
        (["--variants", "bogus"], "unknown variant 'bogus'"),
        (["--variants", "exact-ig"], "include 'paper'"),
        (["--backend", "spark"], "is not one of loky, dask"),
        (["--scheduler", "tcp://x:1"], "--scheduler needs --backend dask"),
    ],
)
def test_cli_errors_exit_2(tmp_path, args, message):
    r = invoke("--quick", "--out", str(tmp_path / "o"), *args)
    assert r.exit_code == 2, r.output
    assert message in r.stderr
    assert "Traceback" not in r.output
    assert not (tmp_path / "o").exists()


def test_cli_out_is_a_file(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    r = invoke("--quick", "--out", str(f))
    assert r.exit_code == 2 and "exists and is not a directory" in r.stderr


# -- the profile households -----------------------------------------------------------------
def test_profile_households_are_numbered_after_the_suite_and_differ_only_in_classes():
    for quick in (True, False):
        specs, extra = suite(quick), profile_suite(quick)
        assert [s.index for s in extra] == list(range(len(specs), len(specs) + len(extra)))
        assert {s.profiles for s in extra} == {"informative", "uninformative", "misleading"}
        assert len({s.key for s in [*specs, *extra]}) == len(specs) + len(extra)
    a, b = (profile_suite()[j].data() for j in (0, 4))  # household a, informative/uninformative
    assert [(o["x"], o["y"], o["color"]) for o in a["objects"]] == [
        (o["x"], o["y"], o["color"]) for o in b["objects"]
    ]
    assert "profiles" not in suite()[0].describe() and "profiles" in profile_suite()[0].describe()


def test_profile_arms_share_trial_seeds_and_only_the_with_arm_has_profiles():
    from actowl.experiments.benchmark import _scene

    spec = profile_suite(quick=True)[0]
    tasks = make_tasks([spec], [PAPER], seed=3)
    assert [t.arm for t in tasks] == ["without", "with"]
    assert tasks[0].seed == tasks[1].seed
    assert _scene(spec, "with").profiles and not _scene(spec, "without").profiles
    assert _scene(spec, "with").objects == _scene(spec, "without").objects


def _profile_run(scene, variant, arm, trial, q, ari=0.5, subset=0.5, questions=10):
    metrics = {"q_0.9": q, "questions": questions, "ari_after_u": ari, "subset_after_u": subset}
    return {"scene": scene, "variant": variant, "arm": arm, "trial": trial, "metrics": metrics}


def test_profile_summary_known_answer():
    specs = [s for s in profile_suite() if s.profiles == "informative"][:2]
    a, b = specs[0].key, specs[1].key
    runs = [
        _profile_run(a, PAPER, "without", 0, 8, ari=0.2),
        _profile_run(a, PAPER, "without", 1, None, ari=0.4),  # never: counts its 10 questions
        _profile_run(a, PAPER, "with", 0, 4, ari=0.6, subset=0.9),
        _profile_run(a, PAPER, "with", 1, 6, ari=0.8, subset=0.7),
        _profile_run(b, PAPER, "without", 0, 6),
        _profile_run(b, PAPER, "with", 0, 6),
        _profile_run(b, "exact-ig", "with", 0, 2),  # no without arm: left out
    ]
    out = profile_summary(runs, specs, [PAPER, "exact-ig"])
    assert list(out) == ["informative"] and list(out["informative"]) == [PAPER]
    g = out["informative"][PAPER]
    assert g["households"] == 2
    assert g["without"]["qc_0.9"] == pytest.approx((9 + 6) / 2)
    assert g["with"]["qc_0.9"] == pytest.approx((5 + 6) / 2)
    assert g["change_0.9"] == pytest.approx(5.5 / 7.5 - 1)
    assert g["without"]["ari_after_u"] == pytest.approx((0.3 + 0.5) / 2)
    assert g["with"]["subset_after_u"] == pytest.approx((0.8 + 0.5) / 2)
    diffs = [4 - 8, 6 - 10, 0]
    import numpy as np

    assert g["se_0.9"] == pytest.approx(np.std(diffs, ddof=1) / np.sqrt(3))


def test_quick_document_has_the_three_kinds_with_and_without_profiles(quick_doc):
    doc = quick_doc
    households = profile_suite(quick=True)
    assert [(r["scene"], r["variant"], r["arm"]) for r in doc["profile_runs"]] == [
        (s.key, v, arm)
        for s in households
        for v in (PAPER, "exact-ig")
        for arm in ("without", "with")
    ]
    for r in doc["profile_runs"]:
        assert 0.0 <= r["metrics"]["subset_after_u"] <= 1.0
        assert all("subset_accuracy" in s for s in r["steps"])
    assert all("arm" not in r and "subset_accuracy" not in r["steps"][0] for r in doc["runs"])
    assert set(doc["summary"]["profiles"]) == {"informative", "uninformative", "misleading"}
    plain = run_benchmark(workers=1, profiles=False, **FAST)
    assert "profile_runs" not in plain and "profiles" not in plain["summary"]
    assert strip_timing(plain)["runs"] == strip_timing(doc)["runs"]
    assert strip_timing(plain)["summary"] == {
        k: v for k, v in strip_timing(doc)["summary"].items() if k != "profiles"
    }


def test_cli_report_has_the_profile_households(tmp_path):
    out = tmp_path / "bench"
    r = invoke("--quick", "--out", str(out), "--workers", "1", "--particles", "16",
               "--variants", "paper", "--no-timing")  # fmt: skip
    assert r.exit_code == 0, r.output
    report = (out / "report.md").read_text()
    assert "## Owner profiles" in report
    for kind in ("informative", "uninformative", "misleading"):
        assert f"| {kind} | paper | 1 |" in report
    rows = list(csv.DictReader((out / "profiles.csv").open()))
    assert len(rows) == 6 and {r["arm"] for r in rows} == {"with", "without"}
    r = invoke("--quick", "--out", str(tmp_path / "plain"), "--workers", "1", "--particles",
               "16", "--variants", "paper", "--no-timing", "--no-profiles")  # fmt: skip
    assert r.exit_code == 0, r.output
    assert "## Owner profiles" not in (tmp_path / "plain" / "report.md").read_text()
    assert not (tmp_path / "plain" / "profiles.csv").exists()

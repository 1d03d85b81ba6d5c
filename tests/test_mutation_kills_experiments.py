"""The experiments' documented numbers that no other test pinned: owner accuracy over the
objects with a truth and a prediction, the trial seeds as ``SeedSequence(seed).spawn``, a
run marked incomplete when it was interrupted or a trial is missing (in results.json and in
report.md), the report's mean-ARI table from step −1, the benchmark's savings in per cent,
No-LLM without a pre-classification, and the simulated user asking someone else again.

Each test pins a behaviour that a mutant of ``benchmarks/mutants.toml`` (``owner-accuracy-*``,
``trial-seeds-*``, ``complete-*``, ``report-*``, ``benchmark-report-*``, ``simulation-*``,
``user-*``) changes.
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from actowl.engine.settings import Settings
from actowl.experiments.benchmark import PAPER
from actowl.experiments.benchmark_report import group_table, overall_table
from actowl.experiments.harness import build_document, make_tasks, run_task
from actowl.experiments.metrics import owner_accuracy
from actowl.experiments.report import convergence_step, evaluate_claims, render_report
from actowl.experiments.simulation import run_trial, trial_seeds
from actowl.experiments.user import SimulatedUser
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene


# -- metrics.py ------------------------------------------------------------------------------
def test_owner_accuracy_scores_the_objects_with_a_truth_and_a_prediction():
    truth = {"cup-1": "taro", "cup-2": "jiro", "cup-3": "hanako"}
    assert owner_accuracy(truth, {"cup-1": "taro", "cup-2": "taro"}) == 0.5
    assert owner_accuracy(truth, {"cup-1": "taro", "book-9": "jiro"}) == 1.0
    assert math.isnan(owner_accuracy(truth, {}))
    assert math.isnan(owner_accuracy({}, {"cup-1": "taro"}))


# -- simulation.py: the trial seeds ----------------------------------------------------------
@pytest.mark.parametrize("seed", [0, 7, 2**40])
def test_trial_seeds_are_the_first_words_of_spawned_children(seed):
    children = np.random.SeedSequence(seed).spawn(5)
    expected = [int(c.generate_state(1, dtype=np.uint32)[0]) for c in children]
    assert trial_seeds(seed, 5) == expected
    assert trial_seeds(seed, 2) == expected[:2]  # a longer run extends a shorter one
    assert all(0 <= s < 2**32 for s in expected)


# -- harness.py and report.py: an incomplete run ---------------------------------------------
@pytest.fixture(scope="module")
def two_trials():
    tasks = make_tasks(["exp1"], trials=2, variants=["random"], particles=4, max_questions=0)
    return tasks, [run_task(t) for t in tasks]


def _document(tasks, records, interrupted):
    return build_document(["exp1"], tasks, records, seed=0, variants=["random"], particles=4,
                          max_questions=0, interrupted=interrupted)  # fmt: skip


def test_a_run_is_complete_only_when_every_trial_finished_uninterrupted(two_trials):
    tasks, records = two_trials
    assert _document(tasks, records, interrupted=False)["complete"] is True
    assert _document(tasks, records, interrupted=True)["complete"] is False
    missing = _document(tasks, records[:1], interrupted=False)
    assert missing["complete"] is False
    assert missing["experiments"]["exp1"]["finished"] == 1
    assert missing["experiments"]["exp1"]["expected"] == 2


def test_the_report_of_an_incomplete_run_says_so(two_trials, tmp_path):
    tasks, records = two_trials
    doc = _document(tasks, records[:1], interrupted=True)
    text = render_report(doc, {}, tmp_path, command="actowl experiment exp1")
    assert "- **incomplete run**: interrupted after 1 of 2 trials" in text
    whole = render_report(_document(tasks, records, False), {}, tmp_path, command="x")
    assert "incomplete run" not in whole


def test_the_mean_ari_table_starts_at_step_minus_one(two_trials, tmp_path):
    tasks, records = two_trials
    text = render_report(_document(tasks, records, False), {}, Path(tmp_path), command="x")
    lines = text.splitlines()
    head = lines.index("Mean ARI by step:")
    assert lines[head + 2] == "| step | Random |"
    assert [row.split(" | ")[0] for row in lines[head + 4 : head + 6]] == ["| -1", "| 0"]
    assert not lines[head + 6].startswith("|")


def _summary(curves):
    """An experiment block with the given mean ARI per step 0, 1, 2, ... for each method."""
    return {
        "summary": {
            v: [{"step": t, "ari_mean": a} for t, a in enumerate(c)] for v, c in curves.items()
        },
        "efficiency": {"ari": {v: {"≥0.9": {"stay_mean": 2.0, "stay_never": 0}} for v in curves}},
        "paper_convergence_step": 3,
    }


def test_a_method_that_stopped_early_keeps_its_last_mean_ari():
    # IG-min and Random stop after step 2 at 0.7: over steps 1..4 they score
    # (0.5 + 0.7 + 0.7 + 0.7) / 4 = 0.65, above ActOwL's (0.2 + 0.6 + 0.61 + 0.9) / 4
    curves = {v: [0, 0.5, 0.7] for v in ("ig-min", "random", "no-llm", "llm-only")}
    curves["actowl"] = [0, 0.2, 0.6, 0.61, 0.9]
    claim = evaluate_claims({"experiments": {"exp3": _summary(curves)}})[0]
    assert claim.claim == "ActOwL slightly above IG-min and Random"
    assert claim.verdict == "did not hold"
    assert claim.evidence.startswith("ActOwL 0.578; IG-min 0.650; Random 0.650 (T = 4)")


def test_convergence_is_the_first_step_within_one_hundredth_of_the_last_value():
    summary = _summary({"actowl": [0, 0.5, 0.985, 0.995, 1.0]})["summary"]
    assert convergence_step(summary) == (3, 1.0)  # 0.985 is 0.015 away: not yet
    summary = _summary({"actowl": [0, 0.5, 0.992, 0.995, 1.0]})["summary"]
    assert convergence_step(summary) == (2, 1.0)


# -- benchmark_report.py: the tables' numbers ------------------------------------------------
def _group(saving, stop_ok):
    return {"scenes": 2, "qc_0.9": 5.0, "qc_1.0": 8.0, "saving_0.9": saving, "never_0.9": 0,
            "never_1.0": 1, "ari_after_u": 0.75, "stop_questions": 6.0, "stop_accuracy": 0.95,
            "stop_ok_scenes": stop_ok}  # fmt: skip


def test_the_benchmark_tables_give_savings_and_shares_in_per_cent():
    overall = {PAPER: _group(None, 0.5), "exact-ig": _group(0.5, 0.95)}
    summary = {"overall": overall, "calibration": {}, "best": "exact-ig"}
    rows = overall_table(summary, [PAPER, "exact-ig"])
    paper, best = rows[2].split(" | "), rows[3].split(" | ")
    assert best[0] == "| **exact-ig**" and best[2] == "+50.0 %" and best[8] == "95 %"
    assert paper[2] == "–" and paper[8] == "50 %"
    table = group_table({"household": overall}, [PAPER, "exact-ig"], "qc_0.9", 1, saving=True)
    assert table[2] == "| household | 2 | 5.0 | 5.0 (+50.0 %) |"


# -- simulation.py: No-LLM -------------------------------------------------------------------
def test_no_llm_has_no_pre_classification_every_object_is_a_candidate():
    scene = load_scene(bundled_scene_path("exp1-small-house"))
    config = Settings(particles=8)
    plain = run_trial(scene, "no-llm", 1, config, max_questions=0, record_beliefs=True)
    ours = run_trial(scene, "actowl", 1, config, max_questions=0, record_beliefs=True)
    assert [s.step for s in plain.steps] == [-1, 0]
    assert set(plain.steps[1].candidates) == set(scene.object_ids)
    assert len(ours.steps[1].candidates) < len(scene.object_ids)  # the shared ones are out
    assert plain.steps[1].beliefs == plain.steps[0].beliefs  # step 0 changed nothing


# -- user.py: asked again --------------------------------------------------------------------
def test_a_question_asked_again_goes_to_someone_else_unless_nobody_is_left():
    scene = load_scene(bundled_scene_path("example-small-house"))
    user = SimulatedUser(scene, np.random.default_rng(3))
    oid = scene.object_ids[0]
    assert {user.answer(oid, ("taro", "hanako")).responder for _ in range(50)} == {"jiro"}
    again = Counter(user.answer(oid, ("taro",)).responder for _ in range(200))
    assert set(again) == {"hanako", "jiro"}
    everyone = {user.answer(oid, tuple(scene.owners)).responder for _ in range(200)}
    assert everyone == set(scene.owners)

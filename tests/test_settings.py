"""The one settings object: its rules, its combinations, its JSON, its command-line options,
and the two bugs its redesign fixed (auto weights on the incremental path; one stop rule)."""

import dataclasses
import json
import math
import pickle
import subprocess
import sys
from pathlib import Path

import pytest

from actowl.app.session import Session
from actowl.app.store import Store, StoreConfig
from actowl.engine.learner import Learner
from actowl.engine.settings import (
    MAX_CONCEPTS,
    MAX_PARTICLES,
    MAX_PSEUDO_ANSWERS,
    MAX_SWEEPS,
    PRESETS,
    REQUIRES,
    Settings,
    from_preset,
    option_name,
    preset_of,
)
from actowl.experiments.benchmark import (
    VARIANTS,
    BenchTask,
    Variant,
    run_benchmark_task,
    suite,
)
from actowl.experiments.harness import Task, make_tasks, task_settings
from actowl.experiments.simulation import class_priors, method_settings, run_trial
from actowl.language.registry import get_backend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

ACTOWL = str(Path(sys.executable).parent / "actowl")


def run(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([ACTOWL, *args], capture_output=True, text=True, timeout=300, input=stdin)


# -- rules -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "changes, message",
    [
        ({"particles": 0}, "--particles: must be >= 1"),
        ({"particles": 10**7}, "--particles: must be <= 100000"),
        ({"particles": 2.5}, "--particles: expected a whole number"),
        ({"particles": True}, "--particles: expected a number"),
        ({"particles": "100"}, "--particles: expected a number"),
        ({"selector": "best"}, "--selector: 'best' is not one of"),
        ({"elimination": float("nan")}, "--elimination: expected a finite number"),
        ({"elimination": -1.0}, "--elimination: must be >= 0"),
        ({"reliability_value": 0.0}, "--reliability-value: must be > 0"),
        ({"reliability": "fixed", "reliability_value": 1.5}, "--reliability-value: must be <= 1"),
        ({"concepts": 0}, "--concepts: must be >= 1"),
        ({"weights": "learned"}, "--weights: 'learned' is not one of auto"),
        ({"weights": {"colour": 1.0}}, "--weights: unknown modality weight 'colour'"),
        ({"weights": {"color": float("inf")}}, "--weights: color must be a finite number"),
        ({"calibration": "platt"}, "--calibration: 'platt' is not one of none, deviation"),
        ({"sharedness": None}, "--sharedness: a value is required"),
        ({"deviation_prior": (0.0, 5.0)}, "deviation prior"),
    ],
)
def test_every_rule_refuses_with_the_option_named(changes, message):
    with pytest.raises(ValueError) as exc:
        Settings(**changes)
    assert message in str(exc.value)
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize(
    "changes, first, second",
    [
        ({"pseudo_answers": 3, "selector": "exact-ig"}, "--pseudo-answers", "--selector"),
        ({"reliability_value": 0.8}, "--reliability-value", "--reliability"),
        ({"reask_limit": 2}, "--reask-limit", "--reliability"),
        ({"deviation_prior": (0.2, 5.0)}, "--deviation-prior", "--calibration"),
        ({"update": "incremental", "reliability": "learn"}, "--update", "--reliability"),
        ({"rejuvenation": 1, "update": "incremental"}, "--rejuvenation", "--update"),
    ],
)
def test_a_combination_that_cannot_act_is_refused_naming_both(changes, first, second):
    with pytest.raises(ValueError) as exc:
        Settings(**changes)
    text = str(exc.value)
    assert text.startswith(first) and second in text


def test_every_bound_is_inclusive_the_limit_itself_is_allowed():
    bounded = [(f.name, f.metadata["rule"]) for f in dataclasses.fields(Settings)]
    highs = [(n, r) for n, r in bounded if r.high is not None]
    lows = [(n, r) for n, r in bounded if r.low is not None]
    assert {n for n, _ in highs} >= {"particles", "pseudo_answers", "reliability_value"}
    for name, rule in highs:
        assert rule.check(name, rule.high) is None, name
        above = rule.high + 1 if rule.kind is int else math.nextafter(rule.high, math.inf)
        assert (
            rule.check(name, above)
            == f"{option_name(name)}: must be <= {rule.high:g}, got {above:g}"
        )
    for name, rule in lows:
        below = rule.low - 1 if rule.kind is int else math.nextafter(rule.low, -math.inf)
        assert rule.check(name, below) is not None, name
        assert (rule.check(name, rule.low) is None) is not rule.open_low, name
    # the largest values, together, are settings
    top = Settings(
        particles=MAX_PARTICLES, pseudo_answers=MAX_PSEUDO_ANSWERS, rejuvenation=MAX_SWEEPS,
        concepts=MAX_CONCEPTS, reliability="fixed", reliability_value=1.0, reask_limit=100,
    )  # fmt: skip
    assert (top.particles, top.reliability_value, top.rejuvenation) == (
        MAX_PARTICLES,
        1.0,
        MAX_SWEEPS,
    )


def test_the_settings_keep_a_read_only_copy_of_what_they_are_given():
    weights = {"position": 2.0, "color": 0.5}
    prior = [0.2, 5.0]
    s = Settings(weights=weights, calibration="deviation", deviation_prior=prior)
    weights["position"] = -1.0  # refused by the rules, had it been given
    weights["colour"] = 3.0
    prior[0] = 7.0
    assert dict(s.weights) == {"position": 2.0, "color": 0.5}
    assert s.deviation_prior == (0.2, 5.0)
    with pytest.raises(TypeError):
        s.weights["position"] = 0.0
    same = Settings(weights={"color": 0.5, "position": 2.0}, calibration="deviation",
                    deviation_prior=(0.2, 5.0))  # fmt: skip
    assert s == same and hash(s) == hash(same)
    assert len({s, same, Settings(), Settings(), PRESETS["recommended"]}) == 3
    assert s.weights == {"position": 2.0, "color": 0.5}  # equal to the plain mapping
    assert s.to_json()["weights"] == {"position": 2.0, "color": 0.5}
    assert Settings.from_json(json.loads(json.dumps(s.to_json()))) == s
    assert pickle.loads(pickle.dumps(s)) == s


def test_the_combinations_are_allowed_where_they_act():
    Settings(pseudo_answers=3)
    Settings(reliability="fixed", reliability_value=0.8, reask_limit=1)
    Settings(calibration="deviation", deviation_prior=(0.2, 5.0))
    Settings(update="incremental")
    Settings(rejuvenation=2)
    Settings(kinds="whose,confirm-owner", selector="epig", request={"cup": 2.0})
    Settings(kinds="which-mine", selector="exact-ig")
    assert len(REQUIRES) == 8


def test_json_round_trip_of_every_field():
    s = Settings(
        particles=7, selector="hybrid", weights={"position": 2.0, "shape": 0.0}, concepts=5,
        components=3, pseudo_answer_weight=2.5, ablation="color-only", rejuvenation=1,
        map_rule="weight", update="rebuild", sharedness="soft", elimination=2.0,
        reliability="learn", use_observations=False, reliability_value=0.7, reask_limit=1,
        skip_cooldown=2, calibration="deviation", deviation_prior=(0.3, 2.0), profile_weight=0.3,
        hyper=dataclasses.replace(Settings().hyper, gamma=3.0, m0=(1.0, -2.0)),
    )  # fmt: skip
    other = Settings(pseudo_answers=3)  # J acts with the paper's selector only
    kinds = Settings(
        selector="epig", kinds="whose,which-mine", subset_size=3, costs={"whose": 6.0},
        request={"cup": 2.0}, stop_level=0.95,
    )  # fmt: skip
    every = {f.name for f in dataclasses.fields(Settings)}
    changed = set(s.changed()) | set(other.changed()) | set(kinds.changed())
    assert changed == every  # together they change every field
    for settings in (s, other, kinds):
        text = json.dumps(settings.to_json())
        assert Settings.from_json(json.loads(text)) == settings
    with pytest.raises(ValueError, match="unknown setting 'colour'"):
        Settings.from_json({"colour": 1})


def test_presets():
    assert PRESETS["paper"] == Settings()
    assert PRESETS["recommended"].changed() == {
        "selector": "hybrid", "weights": "auto", "elimination": 3.0, "calibration": "deviation"
    }  # fmt: skip
    assert from_preset("recommended", {"particles": 30}).particles == 30
    assert preset_of(Settings()) == "paper" and preset_of(Settings(particles=3)) is None
    with pytest.raises(ValueError, match="--preset: 'best' is not one of paper, recommended"):
        from_preset("best", {})
    assert option_name("pseudo_answers") == "--pseudo-answers"


# -- methods, variants and tasks are settings too --------------------------------------------
def test_a_method_refuses_the_settings_it_cannot_use():
    with pytest.raises(ValueError, match="--method random is its own selector"):
        method_settings("random", Settings(selector="exact-ig"))
    with pytest.raises(ValueError, match="--method llm-only builds no learner: --particles"):
        method_settings("llm-only", Settings(particles=20))
    assert method_settings("ig-min", Settings(weights="auto")).selector == "ig-min"


def test_every_benchmark_variant_changes_exactly_its_own_settings():
    for name, variant in VARIANTS.items():
        assert variant.settings(16).changed() == {"particles": 16, **dict(variant.config)}, name
    assert VARIANTS["paper"].settings() == Settings()
    assert VARIANTS["recommended"].settings() == PRESETS["recommended"]
    # a variant whose combination cannot act is refused where it is defined
    with pytest.raises(ValueError, match="--pseudo-answers acts only with --selector paper-ig"):
        Variant("bad", "J with exact IG", (("pseudo_answers", 3), ("selector", "exact-ig")))


def test_experiment_tasks_carry_the_settings_to_the_model_based_variants():
    tasks = make_tasks(["exp1"], trials=1, variants=["actowl", "random", "llm-only"],
                       settings=Settings(selector="exact-ig", weights="auto"))  # fmt: skip
    by = {t.variant: task_settings(t) for t in tasks}
    assert by["actowl"] == Settings(selector="exact-ig", weights="auto")
    assert by["random"] == Settings(weights="auto")  # random is its own selector
    assert by["llm-only"] is None
    assert task_settings(Task("exp1", "exp1-small-house", "color-only", 0, 1)) == Settings(
        ablation="color-only"
    )


# -- bug 1: learned weights on the incremental update path -----------------------------------
def test_auto_weights_are_learned_on_the_incremental_path_too():
    scene = load_scene(bundled_scene_path("exp2-small-house"))
    truth = scene.ground_truth()
    learned = {}
    for update in ("rebuild", "incremental"):
        learner = Learner(scene, Settings(weights="auto", update=update), seed=1)
        assert learner.learned_weights["position"] == 1.0
        # 8 answers: the 6th names a new owner (no re-fit when incremental), the 7th repeats one
        for oid in list(truth)[:8]:
            learner.tell(oid, truth[oid])
        learned[update] = learner.learned_weights
    assert learned["rebuild"]["position"] != 1.0  # this scene's answers move the weights
    assert learned["incremental"] == learned["rebuild"]


# -- bug 2: one stop rule for simulate, benchmark, ask and serve ------------------------------
def _session_questions(tmp_path, scene, settings, seed, priors, tau):
    truth = scene.ground_truth()
    config = StoreConfig(settings=settings, priors=priors)
    with Store.create(tmp_path / f"s{seed}.sqlite", scene, config, seed) as store:
        session = Session(store, get_backend("rules"), tau)
        asked = []
        while (q := session.question()) is not None:
            asked.append(q.object_id)
            session.answer_structured(q.object_id, truth[q.object_id])
        status = session.status()
        assert status.done
        return asked, session.learner.stop_reason(tau), status.reason


@pytest.mark.parametrize("preset", ["paper", "recommended", "soft"])
def test_simulate_benchmark_and_ask_stop_by_one_rule(tmp_path, preset):
    spec = suite(quick=True)[0]
    scene = load_scene(spec.data())
    priors = class_priors(scene)
    base = VARIANTS[preset].settings() if preset == "soft" else PRESETS[preset]
    settings = dataclasses.replace(base, particles=30)
    tau = 0.9
    for seed in (5, 6):
        stopped = run_trial(scene, "actowl", seed, settings, priors=priors, confidence=tau)
        asked_sim = [s.object_id for s in stopped.steps if s.object_id]
        asked_ask, reason, status_reason = _session_questions(
            tmp_path, scene, settings, seed, priors, tau
        )
        assert asked_ask == asked_sim
        assert reason == status_reason and reason is not None
        rec = run_benchmark_task(BenchTask(spec, preset, 0, seed, particles=30))
        assert rec["metrics"]["stop_questions"] == len(asked_sim)


def test_the_stop_rule_looks_at_the_remaining_candidates_only():
    scene = load_scene(bundled_scene_path("exp1-small-house"))
    learner = Learner(scene, Settings(particles=30), seed=0)
    assert learner.stop_reason(None) is None
    assert learner.stop_reason(0.0) == "confident"
    learner.preclassify(class_priors(scene))
    low = learner.least_confidence()
    ids = learner.candidates()
    probs = learner.owner_probabilities()
    idx = [scene.index_of(o) for o in ids]
    assert low == pytest.approx(float(probs[idx].max(axis=1).min()))
    assert learner.stop_reason(low) == "confident"
    assert learner.stop_reason(min(1.0, low + 1e-6)) is None


# -- the command line takes its learner options from the one definition ----------------------
def test_every_learner_command_offers_the_same_options():
    import typer.main

    from actowl.cli.main import app

    group = typer.main.get_command(app)
    rules = {option_name(f.name): f.metadata["rule"] for f in dataclasses.fields(Settings)}
    offered = {option_name(n) for n, r in ((f.name, f.metadata["rule"])
               for f in dataclasses.fields(Settings)) if r.cli}  # fmt: skip
    for command, missing in (("simulate", set()), ("ownership", set()), ("ask", set()), ("serve", set()),
                             ("experiment", {"--ablation"})):  # fmt: skip
        params = {o: p for p in group.commands[command].params for o in p.opts}
        assert "--preset" in params, command
        assert offered - missing <= set(params), (command, offered - set(params))
        for flag in offered - missing:
            assert rules[flag].help in (params[flag].help or ""), (command, flag)
    bench = {o for p in group.commands["benchmark"].params for o in p.opts}
    assert "--particles" in bench and "--selector" not in bench


def test_benchmark_takes_particles_from_the_same_definition():
    r = run("benchmark", "--quick", "--particles", "0", "--out", "/nonexistent/x")
    assert (
        r.returncode == 2 and r.stderr.strip() == "actowl: error: --particles: must be >= 1, got 0"
    )


@pytest.mark.parametrize(
    "args, message",
    [
        (["simulate", "exp1-small-house", "--pseudo-answers", "3", "--selector", "exact-ig"],
         "--pseudo-answers acts only with --selector paper-ig"),
        (["simulate", "exp1-small-house", "--method", "random", "--preset", "recommended"],
         "--method random is its own selector: --selector hybrid cannot act with it"),
        (["simulate", "exp1-small-house", "--preset", "best"], "--preset: 'best' is not one of"),
        (["experiment", "exp1", "--methods", "random", "--selector", "exact-ig"],
         "--selector cannot act on --methods random"),
        (["experiment", "exp1", "--methods", "llm-only", "--weights", "auto"],
         "--weights cannot act on --methods llm-only"),
    ],
)  # fmt: skip
def test_refused_combinations_exit_2_with_one_line(args, message, tmp_path):
    r = run(*args, "--out", str(tmp_path / "o")) if args[0] == "experiment" else run(*args)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and message in r.stderr, r.stderr


def test_ask_refuses_learner_options_for_an_existing_store(tmp_path):
    db = tmp_path / "h.sqlite"
    r = run("ask", "example-small-house", "--db", str(db), "--as", "hanako", stdin="stop\n")
    assert r.returncode == 0, r.stderr
    with Store.open(db) as store:
        assert store.config.settings == PRESETS["recommended"]  # a new store: the best settings
    r = run("ask", "--db", str(db), "--selector", "exact-ig", stdin="stop\n")
    assert r.returncode == 2
    assert "--selector applies only to a new store" in r.stderr


def test_experiment_with_a_selector_records_it(tmp_path):
    out = tmp_path / "e"
    r = run("experiment", "exp1", "--trials", "1", "--methods", "actowl,random",
            "--selector", "exact-ig", "--particles", "20", "--no-timing", "--out", str(out))  # fmt: skip
    assert r.returncode == 0, r.stderr
    doc = json.loads((out / "results.json").read_text())
    assert doc["config"]["settings"] == {"selector": "exact-ig"}
    assert "--selector exact-ig" in (out / "report.md").read_text()


def test_ask_does_not_stop_while_soft_shared_candidates_are_unsure(tmp_path):
    # soft sharedness keeps the pre-classified objects as candidates: the session must not
    # stop because every *other* object is sure (the rule ask used before the redesign)
    scene = load_scene(bundled_scene_path("exp2-small-house"))
    priors = class_priors(scene)
    config = StoreConfig(settings=Settings(particles=30, sharedness="soft"), priors=priors)
    truth = scene.ground_truth()
    with Store.create(tmp_path / "soft.sqlite", scene, config, 0) as store:
        session = Session(store, get_backend("rules"), 0.9)
        pseudo = set(session.learner.pseudo_shared)
        for oid in [c for c in session.learner.candidates() if c not in pseudo]:
            session.answer_structured(oid, truth[oid])
        learner = session.learner
        others = [b.confidence for o, b in learner.ownership().items() if o not in pseudo]
        assert min(others) >= 0.9  # every object but the soft-shared ones is sure
        assert learner.least_confidence() < 0.9  # the soft-shared candidates are not
        assert learner.stop_reason(0.9) is None
        assert not session.status().done
        assert session.question() is not None


def test_the_settings_page_lists_every_setting_as_the_code_defines_it():
    from actowl.engine.settings import settings_table

    page = (Path(__file__).parents[1] / "docs" / "settings.md").read_text()
    assert settings_table() in page

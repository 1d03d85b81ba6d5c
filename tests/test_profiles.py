"""Owner profiles: validation, the rules prior, the model's soft pseudo-answer against exact
enumeration, the learned weight, the statement path through ask and the API, the OpenAI
backend's prompt through the scripted server of the OpenAI tests."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.special import logsumexp

from actowl.core import filter as pf
from actowl.core.model import Hyperparameters
from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.language import profiles as pr
from actowl.policies.relevance import learn_profile_weight
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import SceneError, scene_from_data

H = Hyperparameters()


def scene_data(profiles=None):
    data = {
        "name": "tiny-profiles",
        "environment": "household",
        "owners": ["taro", "hanako", "jiro"],
        "areas": [{"name": "a", "box": [0, 0, 2, 2]}, {"name": "b", "box": [3, 0, 5, 2]}],
        "objects": [
            {"id": "s-1", "class": "Stethoscope", "x": 1, "y": 1, "area": "a", "owner": "taro"},
            {"id": "t-1", "class": "Textbook", "x": 1.2, "y": 1, "area": "a", "owner": "hanako"},
            {"id": "c-1", "class": "Toy Car", "x": 4, "y": 1, "area": "b", "owner": "jiro"},
            {"id": "c-2", "class": "Toy Car", "x": 4.2, "y": 1, "area": "b", "owner": "jiro"},
            {"id": "cup-1", "class": "Cup", "x": 4.1, "y": 1.3, "area": "b", "owner": "taro"},
        ],
    }
    if profiles is not None:
        data["profiles"] = profiles
    return data


PROFILES = {
    "taro": {"role": "nurse"},
    "hanako": {"text": "a university student who loves music"},
    "jiro": {"age_group": "child"},
}


# -- the scene format ----------------------------------------------------------------------
@pytest.mark.parametrize(
    "bad, message",
    [
        ({"bob": {"role": "x"}}, "profiles[bob]: 'bob' is not in owners"),
        ({"taro": {"role": "x" * 41}}, "profiles.taro.role: must be 1 to 40 characters"),
        ({"taro": {"age_group": "baby"}}, "unknown age group 'baby'"),
        ({"taro": {"text": "x" * 301}}, "at most 300 characters"),
        ({"taro": {"hobby": "x"}}, "profiles.taro.hobby"),
        ({"taro": {"interests": ["a"] * 17}}, "at most 16 items"),
        ({"taro": {"role": 3}}, "must be text"),
    ],
)
def test_bad_profiles_are_refused_naming_the_field(bad, message):
    with pytest.raises(SceneError, match=message.replace("[", r"\[").replace("(", r"\(")):
        scene_from_data(scene_data(bad))


def test_profiles_fold_and_round_trip_and_a_scene_without_them_is_unchanged():
    s = scene_from_data(scene_data({"taro": {"role": " Night  Nurse ", "text": "a\n nurse"}}))
    assert s.profiles["taro"].role == "night nurse" and s.profiles["taro"].text == "a nurse"
    assert scene_from_data(s.to_dict()).to_dict() == s.to_dict()
    assert "profiles" not in scene_from_data(scene_data()).to_dict()
    assert "profiles" not in scene_from_data(scene_data({"taro": {}})).to_dict()


# -- the rules prior -----------------------------------------------------------------------
def test_rules_prior_multiplies_the_table_ratios_of_each_owners_tags():
    s = scene_from_data(scene_data(PROFILES))
    prior = pr.rules_prior(s)
    # nurse: Stethoscope 8; the student's text names the role; a child: Toy Car 8
    assert prior["Stethoscope"] == pytest.approx({"taro": 0.8, "hanako": 0.1, "jiro": 0.1})
    assert prior["Textbook"] == pytest.approx({"taro": 0.1, "hanako": 0.8, "jiro": 0.1})
    assert prior["Toy Car"] == pytest.approx({"taro": 0.1, "hanako": 0.1, "jiro": 0.8})
    assert "Cup" not in prior  # nobody's tags say anything about a cup
    assert pr.rules_prior(scene_from_data(scene_data())) == {}


def test_the_table_refuses_ratios_out_of_bounds():
    with pytest.raises(ValueError, match="ratio must be in"):
        pr.ProfileTable.from_data({"roles": {"x": {"classes": {"Cup": 1000}}}})
    with pytest.raises(ValueError, match="needs a classes mapping"):
        pr.ProfileTable.from_data({"roles": {"x": {}}})


def test_rules_prior_is_computed_once_per_class_and_profile():
    # the speed (1 000 objects x 20 owners) is measured by benchmarks/profile_prior_speed.py
    data = generate_scene("household", owners=4, objects=60, seed=3, profiles="informative")
    data["profiles"]["taro"] = dict(data["profiles"]["hanako"])  # two owners share a profile
    s = scene_from_data(data)
    pr._ratio.cache_clear()
    prior = pr.object_prior(s, pr.rules_prior(s))
    assert len(prior) > 30
    info = pr._ratio.cache_info()
    distinct = len({json.dumps(p.model_dump(), sort_keys=True) for p in s.profiles.values()})
    assert distinct == 3 and info.currsize == len(s.classes) * distinct
    misses = info.misses
    assert pr.object_prior(s, pr.rules_prior(s)) == prior
    assert pr._ratio.cache_info().misses == misses  # asked again: every product from the cache


# -- the statement -------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text, expected",
    [
        ("Taro is a student", ("taro", {"role": "student"})),
        ("taro is an office worker.", ("taro", {"role": "office worker"})),
        ("Jiro is a kid", ("jiro", {"age_group": "child"})),
        ("Hanako likes cooking", ("hanako", {"interests": ["cooking"]})),
        ("it's Taro's", None),
        ("Taro is the owner", None),
        ("Bob is a student", None),
        ("Taro is mine", None),
        ("Taro is a " + "x" * 41, None),
    ],
)
def test_parse_statement(text, expected):
    assert pr.parse_statement(text, scene_from_data(scene_data())) == expected


JA_ALIASES = {"taro": ["太郎"], "jiro": ["次郎"], "hanako": ["花子"]}


@pytest.mark.parametrize(
    "text, expected",
    [
        ("太郎は学生です", ("taro", {"role": "student"})),
        ("太郎さんは看護師です。", ("taro", {"role": "nurse"})),
        ("Taroは医者です", ("taro", {"role": "doctor"})),
        ("花子は大学生", ("hanako", {"role": "student"})),
        ("次郎くんは子供だよ", ("jiro", {"age_group": "child"})),
        ("次郎は高校生です", ("jiro", {"age_group": "teen"})),
        ("花子は料理が好きです", ("hanako", {"interests": ["cooking"]})),
        ("花子の趣味は音楽です", ("hanako", {"interests": ["music"]})),
        ("太郎のです", None),  # an answer
        ("それは太郎のです", None),
        ("太郎は知らない", None),
        ("太郎は違う", None),
        ("太郎は宇宙飛行士です", None),  # a word the table does not know
        ("ボブは学生です", None),  # no such owner
        ("花子は散歩が好きです", None),
    ],
)
def test_parse_japanese_statement(text, expected):
    scene = scene_from_data({**scene_data(), "aliases": JA_ALIASES})
    assert pr.parse_statement(text, scene) == expected


def test_japanese_words_name_the_table_tags():
    table = pr.default_table()
    assert table.tags(pr.Profile(text="夜勤の看護師")) == (("roles", "nurse"),)
    assert table.tags(pr.Profile(interests=["料理"])) == (("interests", "cooking"),)
    assert table.tags(pr.Profile(text="a 看護師")) == (("roles", "nurse"),)


# -- the model: exact against enumeration --------------------------------------------------
def soft_target(spec, obs, order):
    """Every assignment C with fixed areas: the filter's target with soft answers, the
    sequential product in ``order`` of p(C_n | C_<n) · p(i_n | C_n) · p(x) · p(o | C)^ω ·
    (Σ_z p(z | l) L_n(z))^ω_n, each recomputed from raw counts with plain loops."""
    N, L, W = obs.positions.shape[0], spec.n_concepts, spec.n_words
    K, D = spec.n_components, spec.n_dims
    rows = []
    for C in itertools.product(range(L), repeat=N):
        lp = 0.0
        done: list[int] = []
        for n in order:
            l = C[n]
            members = [m for m in done if C[m] == l]
            lp += np.log(len(members) + H.gamma / L) - np.log(len(done) + H.gamma)
            k = obs.fixed_area[n]
            n_lk = sum(1 for m in members if obs.fixed_area[m] == k)
            lp += np.log(n_lk + H.lam / K) - np.log(len(members) + H.lam)
            tok = np.zeros(D)
            for m in members:
                tok[obs.active[m][obs.active[m] < D]] += 1
            own = obs.active[n][obs.active[n] < D]
            a = 0.0
            t = tok.copy()
            for d in own:  # Polya predictive of the tokens, one at a time
                a += np.log(t[d] + H.alpha) - np.log(t.sum() + D * H.alpha)
                t[d] += 1
            lp += spec.w_attribute * a
            if obs.answers[n] >= 0:
                counts = np.zeros(W)
                for m in members:
                    if obs.answers[m] >= 0:
                        ev = obs.evidence[m]
                        counts += obs.answer_count[m] * ev / ev.sum()
                p = (counts + H.beta) / (counts.sum() + W * H.beta)
                lp += obs.answer_weight[n] * np.log(p @ obs.evidence[n])
            done.append(n)
        rows.append((np.array(C), lp))
    lps = np.array([r[1] for r in rows])
    probs = np.exp(lps - logsumexp(lps))
    return [(r[0], p) for r, p in zip(rows, probs, strict=True)]


def test_profile_pseudo_answers_match_exact_enumeration():
    rng = np.random.default_rng(4)
    N, L, K, W, D = 5, 3, 2, 3, 4
    x = rng.normal(size=(N, 2))
    active = np.array([[0, 2], [0, 3], [1, 2], [1, 3], [0, 2]])
    fixed = np.array([0, 0, 1, 1, 0])
    answers = np.array([0, -1, 1, -1, -1])
    # objects 2 and 4 carry a profile's guess: evidence U·P for owners 0, 1 and 1 for shared
    evidence = np.eye(W)[np.where(answers >= 0, answers, 0)]
    evidence[2] = [0.3, 2.4, 1.0]
    evidence[4] = [2.1, 0.6, 1.0]
    answers[[2, 4]] = [1, 0]
    f = 0.5
    weight = np.array([5.0, 0.0, 5 * f, 0.0, 5 * f])
    count = np.array([1.0, 1.0, f, 1.0, f])
    spec = pf.ModelSpec(
        n_concepts=L, n_components=K, n_words=W, n_dims=D, hyper=H, m0=x.mean(0),
        v0=0.1 * np.eye(2), w_position=1.0, w_attribute=1.0, w_answer=5.0,
    )  # fmt: skip
    obs = pf.Observations(
        positions=x, active=active, n_tokens=np.full(N, 2), fixed_area=fixed,
        answers=answers, answer_weight=weight, answer_count=count, evidence=evidence,
    )  # fmt: skip
    order = [0, 2, 4, 1, 3]
    rows = soft_target(spec, obs, order)
    co_exact = sum(p * (C[:, None] == C[None, :]) for C, p in rows)
    seeds = range(8)
    co = []
    for s in seeds:
        state, _ = pf.run(np.random.default_rng(s), spec, obs, order, 3000)
        same = (state.C[:, :, None] == state.C[:, None, :]).astype(float)
        co.append(np.einsum("r,rab->ab", state.weights(), same))
    co = np.array(co)
    se = co.std(0, ddof=1) / np.sqrt(len(seeds))
    assert np.all(np.abs(co.mean(0) - co_exact) <= 5 * se + 0.01)
    # a real mutation of the target (the profile weight left out) is detectably different
    plain = pf.Observations(**{**obs.__dict__, "answer_weight": np.where(weight == 2.5, 0, weight)})
    co_off = sum(p * (C[:, None] == C[None, :]) for C, p in soft_target(spec, plain, order))
    assert np.max(np.abs(co_off - co_exact)) > 0.05


def test_the_learner_carries_the_prior_as_a_soft_pseudo_answer_a_real_answer_replaces():
    s = scene_from_data(scene_data(PROFILES))
    learner = Learner(s, Settings(particles=50), seed=0)
    assert pr.apply_profiles(learner)
    obs = learner.observations()
    n = s.index_of("s-1")
    assert obs.evidence[n].tolist() == pytest.approx([3 * 0.8, 3 * 0.1, 3 * 0.1, 1.0])
    assert obs.answer_weight[n] == pytest.approx(0.5 * learner.spec.w_answer)
    assert obs.answer_count[n] == pytest.approx(0.5)
    assert obs.answers[s.index_of("cup-1")] == pf.NO_ANSWER
    own = learner.ownership()
    assert own["s-1"].owner == "taro" and own["c-1"].owner == "jiro"
    assert "s-1" in learner.candidates()  # a guess is no answer: still asked
    learner.tell("s-1", "hanako")
    obs = learner.observations()
    assert obs.answers[n] == s.owners.index("hanako") and obs.answer_count[n] == 1.0
    off = Learner(s, Settings(particles=50, profile_weight=0.0), seed=0)
    assert pr.apply_profiles(off) == {}
    assert off.observations().evidence is None


def test_scenes_without_profiles_give_the_same_learner():
    plain = Learner(scene_from_data(scene_data()), Settings(particles=30), seed=2)
    other = Learner(scene_from_data(scene_data()), Settings(particles=30), seed=2)
    assert pr.apply_profiles(other) == {}
    np.testing.assert_array_equal(plain.state.log_w, other.state.log_w)


# -- the learned weight --------------------------------------------------------------------
def test_learned_weight_follows_how_well_the_prior_predicted_the_answers():
    owners = [0, 1, 2]
    rows = np.array([[2.4, 0.3, 0.3, 1.0]] * 6)
    right = learn_profile_weight(rows, np.zeros(6, dtype=int), owners, 0.5)
    wrong = learn_profile_weight(rows, np.ones(6, dtype=int), owners, 0.5)
    assert right > 0.7 and wrong < 0.2
    many = np.array([[2.4, 0.3, 0.3, 1.0]] * 30)
    assert learn_profile_weight(many, np.ones(30, dtype=int), owners, 0.5) < 0.05
    assert learn_profile_weight(rows[:0], np.zeros(0, dtype=int), owners, 0.4) == 0.4
    # MAP of the mixture weight under the Beta prior, against a grid search
    grid = np.linspace(1e-4, 1 - 1e-4, 20001)
    p, u = 0.8, 1 / 3
    ans = np.array([0, 0, 1, 0, 2, 1])
    pa = np.where(ans == 0, p, 0.1)
    # Beta(2, 2): two answers' worth at 0.5 on a flat prior
    score = [np.sum(np.log(g * pa + (1 - g) * u)) + np.log(g) + np.log(1 - g) for g in grid]
    got = learn_profile_weight(np.array([[2.4, 0.3, 0.3, 1.0]] * 6), ans, owners, 0.5)
    assert got == pytest.approx(grid[int(np.argmax(score))], abs=1e-3)


def test_weights_auto_gives_a_misleading_profile_less_say():
    data = generate_scene("household", owners=3, objects=16, seed=1, profiles="misleading")
    s = scene_from_data(data)
    learner = Learner(s, Settings(particles=30, weights="auto"), seed=0)
    pr.apply_profiles(learner)
    start = learner.profile_fraction
    for o in s.objects[:8]:
        if o.owner != "shared":
            learner.tell(o.id, o.owner)
    assert learner.profile_fraction < start / 2


# -- the statement through ask and the API --------------------------------------------------
def run_cli(*args, stdin=""):
    return subprocess.run(
        [sys.executable, "-m", "actowl", *args], input=stdin, capture_output=True, text=True,
        timeout=300,
    )  # fmt: skip


def test_ask_takes_a_profile_statement_and_a_rebuild_keeps_it(tmp_path):
    scene = tmp_path / "s.json"
    scene.write_text(json.dumps({**scene_data(), "aliases": JA_ALIASES}, ensure_ascii=False))
    db = tmp_path / "s.db"
    res = run_cli("ask", str(scene), "--db", str(db), "--as", "taro",
                  stdin="Jiro is a child\nstop\n")  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert "Noted: jiro's age group child." in res.stdout
    res = run_cli("ask", str(scene), "--db", str(db), "--as", "taro",
                  stdin="太郎は看護師です\nstop\n")  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert "Noted: taro's role nurse." in res.stdout
    from actowl.app.store import Store

    store = Store.open(db)
    try:
        event, nurse = [e for e in store.events() if e.kind == "profile_set"]
        assert nurse.data["who"] == "taro" and nurse.data["profile"]["role"] == "nurse"
        assert event.data["who"] == "jiro" and event.data["profile"]["age_group"] == "child"
        assert event.data["prior"]["Toy Car"]["jiro"] == pytest.approx(0.8)
        from actowl.app.replay import rebuild_learner

        learner = rebuild_learner(store.base_scene, store.config, store.seed, store.events())
        assert learner.ownership()["c-1"].owner == "jiro"
    finally:
        store.close()


def test_the_api_takes_a_profile_statement(tmp_path):
    pytest.importorskip("fastapi")
    from fastapi.testclient import TestClient

    from actowl.app.config import StoreConfig
    from actowl.app.server import create_app
    from actowl.app.store import Store

    db = tmp_path / "api.db"
    Store.create(db, scene_from_data(scene_data()), StoreConfig(), seed=0).close()
    client = TestClient(create_app(db), base_url="http://127.0.0.1")
    got = client.post("/api/profile", json={"text": "Taro is a nurse"})
    assert got.status_code == 200, got.text
    assert got.json()["who"] == "taro" and got.json()["profile"]["role"] == "nurse"
    seq = got.json()["seq"]
    bad = client.post("/api/profile", json={"text": "it's mine"})  # no statement: nothing logged
    assert bad.status_code == 200 and bad.json()["noted"] is False, bad.text
    assert "not a profile statement" in bad.json()["reason"] and bad.json()["seq"] is None
    assert got.json()["noted"] is True
    assert client.get("/api/log").json()["events"][-1]["seq"] == seq
    assert client.post("/api/profile", json={"text": 3}).status_code == 422


# -- the OpenAI-compatible backend, through the scripted server of its tests ---------------
def test_openai_prior_is_validated_and_falls_back_to_the_rules_prior():
    from actowl.language.openai_backend import OpenAIBackend
    from test_openai_backend import ScriptedServer

    srv = ScriptedServer()
    srv.thread.start()
    try:
        s = scene_from_data(scene_data(PROFILES))
        rows = {c: {"taro": 0.2, "hanako": 0.2, "jiro": 0.6} for c in s.classes}
        rows["Cup"] = {"taro": 2.0, "hanako": -1.0, "jiro": 0.0}  # invalid: the rules' row
        srv.script = [("reply", "Here: " + json.dumps(rows)), ("reply", "no JSON at all")]
        backend = OpenAIBackend(base_url=srv.base_url, model="m", max_retries=0, timeout=2.0)
        got = pr.prior_of(backend, s)
        assert got["Toy Car"] == pytest.approx({"taro": 0.2, "hanako": 0.2, "jiro": 0.6})
        assert "Cup" not in got  # the rules prior says nothing of a cup
        assert backend.stats["fallbacks"] == 1
        assert "Taro" in srv.requests[0]["messages"][1]["content"] or "taro" in str(srv.requests[0])
        again = pr.prior_of(backend, s)  # an unusable reply: the rules prior whole
        assert again == pr.rules_prior(s)
    finally:
        srv.httpd.shutdown()
        srv.httpd.server_close()


# -- actowl generate --profiles -------------------------------------------------------------
def run_inprocess(*args):
    from typer.testing import CliRunner

    from actowl.cli.main import app

    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_generate_writes_profile_households(tmp_path):
    from actowl.scenes.scene import load_scene

    out = tmp_path / "p.yaml"
    code, _, err = run_inprocess("generate", str(out), "--profiles", "misleading", "--seed", "4",
                                 "--objects", "20", "--profile-break", "0.3")  # fmt: skip
    assert code == 0, err
    s = load_scene(out)
    want = generate_scene("household", owners=3, objects=20, seed=4, profiles="misleading",
                          profile_break=0.3)  # fmt: skip
    assert s.to_dict() == scene_from_data(want).to_dict()
    assert set(s.profiles) == set(s.owners) and s.name.endswith("-misleading")


@pytest.mark.parametrize(
    "args, message",
    [
        (("--profile-break", "0.3"), "--profile-break: needs --profiles"),
        (("--profiles", "helpful"), "--profiles: 'helpful' is not one of none, informative"),
        (("--profiles", "informative", "--owners", "11"), "--profiles: at most 10 --owners"),
    ],
)
def test_generate_refuses_profile_options_that_cannot_act(tmp_path, args, message):
    out = tmp_path / "p.yaml"
    code, _, err = run_inprocess("generate", str(out), *args)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


# -- a store's export and import ------------------------------------------------------------
def test_profile_events_survive_export_and_import_and_a_bad_one_is_refused(tmp_path):
    from actowl.app.config import StoreConfig
    from actowl.app.errors import StoreError
    from actowl.app.store import Store

    scene = scene_from_data(scene_data({"taro": {"role": "nurse"}}))
    cfg = StoreConfig(settings=Settings(particles=30, weights="auto"))
    with Store.create(tmp_path / "a.db", scene, cfg, seed=3) as st:
        st.record_profile("jiro", {"age_group": "child"})
        st.record_answer("s-1", text="taro's", responder="taro", owner="taro", confidence=0.9,
                         effect="tell")  # fmt: skip
        st.add_object({"id": "bear-1", "class": "Teddy Bear", "x": 4.3, "y": 1.1})
        st.record_profile("hanako", {"role": "student"})
        data = json.loads(json.dumps(st.export(), ensure_ascii=False))
        before = {
            k: (b.owner, round(b.confidence, 12)) for k, b in st.learner().ownership().items()
        }
    kinds = [e["kind"] for e in data["events"]]
    assert kinds.count("profile_set") == 2
    assert set(data["events"][-1]["prior"]["Teddy Bear"]) == {"taro", "hanako", "jiro"}
    with Store.import_data(tmp_path / "b.db", data) as copy:
        assert copy.export() == data
        after = {
            k: (b.owner, round(b.confidence, 12)) for k, b in copy.learner().ownership().items()
        }
    assert after == before and before["bear-1"][0] == "jiro"
    last = len(data["events"]) - 1
    for bad, message in [
        ({"Teddy Bear": {"taro": float("nan"), "hanako": 0.5, "jiro": 0.5}}, "must be in [0, 1]"),
        ({"Rocket": {"taro": 1.0, "hanako": 0.0, "jiro": 0.0}}, "'Rocket' is no class"),
        ({"Teddy Bear": {"taro": 0.5, "hanako": 0.5, "jiro": 0.5}}, "must sum to 1"),
        ({"Teddy Bear": {"taro": 0.6, "hanako": 0.6, "jiro": -0.2}}, "must be in [0, 1]"),
    ]:
        tampered = json.loads(json.dumps(data))
        tampered["events"][last]["prior"] = bad
        with pytest.raises(StoreError, match=rf"events\[{last}\]: profile") as info:
            Store.import_data(tmp_path / "c.db", tampered)
        assert message in str(info.value) and "\n" not in str(info.value)
        assert not (tmp_path / "c.db").exists()


def test_an_llm_row_must_sum_to_one_within_two_hundredths():
    s = scene_from_data(scene_data(PROFILES))
    reply = {c: {"taro": 0.2, "hanako": 0.2, "jiro": 0.6} for c in s.classes}
    reply["Cup"] = {"taro": 0.21, "hanako": 0.2, "jiro": 0.6}  # 1.01: renormalised, kept
    reply["Toy Car"] = {"taro": 0.5, "hanako": 0.2, "jiro": 0.6}  # 1.3: that class falls back
    good, bad = pr.parse_prior_reply("```json\n" + json.dumps(reply) + "\n```", s)
    assert bad == ["Toy Car"]
    assert good["Cup"] == pytest.approx(
        {"taro": 0.21 / 1.01, "hanako": 0.2 / 1.01, "jiro": 0.6 / 1.01}
    )


# -- a log folds to the learner told in order ---------------------------------------------
@pytest.mark.parametrize(
    "settings",
    [
        Settings(particles=20),
        Settings(particles=20, weights="auto"),
        Settings(particles=20, weights="auto", update="incremental"),
        # the read-out recorded with each answer is the prior's then: the order shows
        Settings(particles=20, calibration="deviation"),
    ],
    ids=["paper", "auto-weights", "incremental", "calibrated"],
)
def test_a_log_with_profile_statements_folds_to_the_learner_told_in_order(tmp_path, settings):
    from actowl.app.config import StoreConfig
    from actowl.app.replay import rebuild_learner
    from actowl.app.store import Store
    from actowl.engine import snapshot

    scene = scene_from_data(scene_data({"taro": {"role": "nurse"}}))
    cfg = StoreConfig(settings=settings, preclassify=False)
    with Store.create(tmp_path / "a.db", scene, cfg, seed=4) as st:
        st.record_answer("cup-1", text="taro", responder=None, owner="taro", confidence=0.9,
                         effect="tell")  # fmt: skip
        first = st.record_profile("jiro", {"age_group": "child"})
        for oid, owner in [("s-1", "hanako"), ("c-1", "jiro")]:
            st.record_answer(oid, text=owner, responder="taro", owner=owner, confidence=0.9,
                             effect="tell")  # fmt: skip
        second = st.record_profile("hanako", {"role": "student"})
        st.record_answer("t-1", text="taro", responder=None, owner="taro", confidence=0.9,
                         effect="tell")  # fmt: skip
        events = st.events()
        stored = st.learner()
    folded = rebuild_learner(scene, cfg, 4, events)
    told = Learner(scene, settings, seed=4)
    told.set_profile_prior(pr.object_prior(scene, pr.rules_prior(scene)))
    told.tell("cup-1", "taro")
    told.set_profile_prior(pr.object_prior(scene, first.data["prior"]))
    told.tell("s-1", "hanako", responder="taro")
    told.tell("c-1", "jiro", responder="taro")
    told.set_profile_prior(pr.object_prior(scene, second.data["prior"]))
    told.tell("t-1", "taro")
    assert snapshot.dumps(folded.value) == snapshot.dumps(told.value)
    assert snapshot.dumps(stored.value) == snapshot.dumps(told.value)
    assert told.value.profile_rows is not None and not told.value.profile_rows.flags.writeable
    # the prior and its learned fraction are the state's, and a snapshot keeps them
    back = snapshot.loads(snapshot.dumps(told))
    np.testing.assert_array_equal(back.value.profile_rows, told.value.profile_rows)
    assert back.profile_fraction == told.profile_fraction
    assert np.array_equal(back.owner_probabilities(), told.owner_probabilities())


def test_the_prior_event_is_checked_and_an_empty_one_removes_the_prior():
    from actowl.engine import update as up

    s = scene_from_data(scene_data(PROFILES))
    learner = Learner(s, Settings(particles=20), seed=0)
    before = learner.value
    for bad, message in [
        ({"nope": {"taro": 1.0}}, "nope"),
        ({"s-1": {"bob": 1.0}}, "'bob' is not an owner"),
        ({"s-1": {"taro": float("nan")}}, "is not in [0, 1]"),
        ({"s-1": {"taro": 1.5}}, "is not in [0, 1]"),
        ({"s-1": {"taro": -0.1}}, "is not in [0, 1]"),
    ]:
        with pytest.raises(SceneError) as info:
            learner.update(up.ProfilePrior(bad))
        assert message in str(info.value)
        assert learner.value is before
    learner.set_profile_prior({"s-1": {"taro": 0.8, "hanako": 0.1, "jiro": 0.1}})
    assert learner.observations().evidence is not None
    learner.set_profile_prior({})
    assert learner.value.profile_rows is None and learner.observations().evidence is None


def test_an_answer_about_a_guessed_object_rebuilds_and_weight_zero_takes_no_prior():
    from actowl.engine import update as up
    from actowl.engine.snapshot import dumps

    s = scene_from_data(scene_data(PROFILES))
    learner = Learner(s, Settings(particles=20, update="incremental"), seed=1)
    pr.apply_profiles(learner)
    learner.tell("c-1", "jiro")  # a first answer, absorbed were it not for the guess
    assert learner.last_update.path == "rebuild"
    again = learner.folded([up.Refresh()])
    assert dumps(again.value) == dumps(learner.value)
    off = Learner(s, Settings(particles=20, profile_weight=0.0), seed=1)
    info = off.set_profile_prior({"s-1": {"taro": 0.8, "hanako": 0.1, "jiro": 0.1}})
    assert off.value.profile_rows is None and info.path == "none"

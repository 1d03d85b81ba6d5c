"""The ask/tell learner: determinism, answers, read-out, pre-classification."""

import copy

import numpy as np
import pytest

from actowl.engine.learner import Learner, LearnerConfig
from actowl.scenes.scene import SHARED, SceneError, load_scene


def test_cold_start_asks_and_reads_out(example_scene):
    learner = Learner(example_scene, seed=0)
    q = learner.ask()
    assert q is not None and q.object_id in learner.candidates()
    assert set(q.utilities) == set(learner.candidates())
    own = learner.ownership()
    for belief in own.values():
        assert sum(belief.probabilities.values()) == pytest.approx(1.0)
        assert set(belief.probabilities) == {*example_scene.owners, SHARED}


def test_before_any_answer_ig_is_tied_and_the_tie_is_broken_by_the_seed(example_scene):
    # With no answer at all every concept predicts answers uniformly: IG = 0 everywhere.
    picks = set()
    for seed in range(12):
        q = Learner(example_scene, LearnerConfig(selector="exact-ig"), seed=seed).ask()
        assert q.tied == len(example_scene.objects)
        assert q.utility == pytest.approx(0.0, abs=1e-9)
        picks.add(q.object_id)
    assert len(picks) > 3, "ties must be broken at random, not by position"


def test_same_seed_same_questions(example_scene):
    def run(seed):
        learner = Learner(example_scene, seed=seed)
        learner.preclassify({"Clock": 0.1, "Potted Plant": 0.1})
        truth = example_scene.ground_truth()
        seq = []
        while (q := learner.ask()) is not None:
            seq.append((q.object_id, round(q.utility, 12)))
            learner.tell(q.object_id, truth[q.object_id])
        return seq

    a, b = run(3), run(3)
    assert a == b and len(a) == len(example_scene.objects) - 2
    assert run(4) != a


@pytest.mark.parametrize("seed", range(5))
def test_told_owner_has_high_probability(example_scene, seed):
    """Every answer so far keeps its owner on top, even random answers that fight the scene.

    An answer alone in its concept reads (1 + β)/(1 + Wβ) = 0.971; a concept-mate with another
    answer costs e^-ω_answer, so with the default ω_answer = 5 no told owner falls below 0.95
    (with ω_answer = 1 they fall to about 0.83). The scene gives no weights: the default acts.
    """
    data = example_scene.to_dict()
    data["model"].pop("weights")
    learner = Learner(load_scene(data), seed=seed)
    rng = np.random.default_rng(seed)
    told = {}
    for oid in rng.permutation(example_scene.object_ids)[:5]:
        owner = example_scene.owners[rng.integers(len(example_scene.owners))]
        learner.tell(str(oid), owner)
        told[str(oid)] = owner
        own = learner.ownership()
        for o, u in told.items():
            assert own[o].owner == u
            assert own[o].probabilities[u] >= 0.95


def test_tell_validates(example_scene):
    learner = Learner(example_scene, seed=0)
    with pytest.raises(SceneError, match="unknown object"):
        learner.tell("nope", "taro")
    with pytest.raises(SceneError, match="not an owner"):
        learner.tell("cup-1", "saburo")
    learner.tell("cup-1", "Hanako")  # case-insensitive owner names
    assert learner.answers == {"cup-1": "hanako"}


def test_preclassification_adds_pseudo_answers_and_removes_candidates(example_scene):
    learner = Learner(example_scene, seed=0)
    shared = learner.preclassify({"Clock": 0.1, "Potted Plant": 0.2, "Cup": 0.9})
    assert shared == ["clock-1", "plant-1"]
    assert "clock-1" not in learner.candidates() and "cup-1" in learner.candidates()
    assert learner.pseudo_shared == ["clock-1", "plant-1"]
    assert learner.answers == {}
    # a pseudo-answer is the answer "shared" the robot gives itself: the model sees the same
    # observations as when a person says so (weight ω_answer, one count)
    told = Learner(example_scene, seed=0)
    told.tell("clock-1", SHARED)
    told.tell("plant-1", SHARED)
    mine, theirs = learner.observations(), told.observations()
    np.testing.assert_array_equal(mine.answers, theirs.answers)
    np.testing.assert_array_equal(mine.answer_weight, theirs.answer_weight)
    everyone = np.arange(len(example_scene.objects))
    np.testing.assert_array_equal(mine.counts(everyone), theirs.counts(everyone))
    # with no other answer, Shared alone in a concept reads (1 + β)/(1 + Wβ); with the other
    # shared object, more
    own = learner.ownership()
    W = len(example_scene.answer_words)
    assert own["clock-1"].owner == SHARED
    assert own["clock-1"].confidence >= (1 + 0.01) / (1 + W * 0.01) - 1e-12


def test_all_answers_give_perfect_accuracy_and_ari(example_scene):
    from actowl.experiments.metrics import owner_accuracy, ownership_ari

    learner = Learner(example_scene, seed=1)
    truth = example_scene.ground_truth()
    for oid, owner in truth.items():
        learner.tell(oid, owner)
    own = learner.ownership()
    assert owner_accuracy(truth, {o: b.owner for o, b in own.items()}) == 1.0
    assert ownership_ari(truth, example_scene.object_ids, learner.map_concepts()) == 1.0


def test_one_owner_one_particle():
    scene = load_scene(
        {
            "name": "solo",
            "environment": "household",
            "owners": ["ann"],
            "objects": [{"id": f"o{i}", "class": "Cup", "x": float(i), "y": 0.0} for i in range(4)],
        }
    )
    learner = Learner(scene, LearnerConfig(particles=1), seed=0)
    learner.tell("o0", "ann")
    assert learner.ownership()["o0"].owner == "ann"
    assert learner.ask() is not None


def latent_area_data(example_scene):
    """The example scene without its areas (position components latent), four concepts."""
    data = example_scene.to_dict()
    for obj in data["objects"]:
        obj.pop("area")
    for item in data.get("furniture", []):  # no areas: nothing may name one
        item.pop("area", None)
    data.pop("areas")
    data["model"] = {"concepts": 4}
    return data


#: What each ablation leaves the model: the attribute blocks, and whether it sees positions.
ABLATED = {
    None: ({"class", "color", "size", "shape"}, True),
    "color-only": ({"color"}, True),
    "position-only": (set(), True),
    "attribute-only": ({"class", "color", "size", "shape"}, False),
}


@pytest.mark.parametrize("ablation", list(ABLATED))
def test_an_ablation_ignores_exactly_what_it_drops(example_scene, ablation):
    """With latent areas, each ablation's beliefs do not move when the features it drops are
    shuffled among the objects, and do move when the ones it keeps are."""
    data = latent_area_data(example_scene)
    shuffle = np.random.default_rng(0).permutation(len(data["objects"]))
    features = {"color": ("color",), "attributes": ("class", "size", "shape"), "x": ("x", "y")}

    def shuffled(keys):
        out = copy.deepcopy(data)
        for key in keys:
            values = [data["objects"][i][key] for i in shuffle]
            for obj, value in zip(out["objects"], values, strict=True):
                obj[key] = value
        return load_scene(out)

    def beliefs(scene):
        learner = Learner(scene, LearnerConfig(ablation=ablation, particles=20), seed=0)
        learner.tell("cup-1", "hanako")
        learner.tell("cup-2", "jiro")
        return learner, learner.owner_probabilities()

    learner, base = beliefs(load_scene(data))
    blocks, positions = ABLATED[ablation]
    assert set(learner.features.blocks) == blocks and learner.spec.use_position is positions
    assert np.all(learner.current_observations.fixed_area == -1)  # no area is given
    assert learner.features.n_components == (4 if positions else 1)  # K = L without areas
    assert learner.ownership()["cup-1"].owner == "hanako"
    kept = {
        "color": "color" in blocks,
        "attributes": blocks >= {"class", "size", "shape"},
        "x": positions,
    }
    for name, keys in features.items():
        _, moved = beliefs(shuffled(keys))
        if kept[name]:
            assert np.abs(moved - base).max() > 0.01, (ablation, name)
        else:
            np.testing.assert_allclose(moved, base, rtol=0, atol=1e-12, err_msg=name)


def test_rejuvenation_keeps_statistics_consistent(example_scene):
    learner = Learner(example_scene, LearnerConfig(rejuvenation=2, particles=30), seed=0)
    learner.tell("cup-1", "hanako")
    s = learner.state
    for r in range(s.n_particles):
        assert np.array_equal(np.bincount(s.C[r], minlength=s.n_l.shape[1]), s.n_l[r])
    assert learner.ownership()["cup-1"].owner == "hanako"


def assert_word_counts_are_the_answers(learner):
    """Every particle's answer counts per concept are the sum of its objects' answers."""
    s, obs = learner.state, learner.current_observations
    vectors = obs.count_vectors(np.arange(s.C.shape[1]), s.n_lw.shape[2])
    for r in range(s.n_particles):
        for c in range(s.n_lw.shape[1]):
            np.testing.assert_allclose(s.n_lw[r, c], vectors[s.C[r] == c].sum(0), atol=1e-12)


@pytest.mark.parametrize("sharedness", ["hard", "soft"])
def test_an_answer_about_a_pre_classified_object_replaces_its_pseudo_answer(
    example_scene, sharedness
):
    """On the incremental path too (the one above 200 objects): the answer about an object
    the pre-classification called shared takes the pseudo-answer's place in the counts."""
    learner = Learner(
        example_scene, LearnerConfig(update="incremental", sharedness=sharedness), seed=0
    )
    assert learner.preclassify({"Clock": 0.1, "Potted Plant": 0.35}) == ["clock-1", "plant-1"]
    learner.tell("cup-1", "hanako")  # a first answer: absorbed incrementally
    learner.tell("plant-1", "hanako")  # the language was wrong about the plant
    assert_word_counts_are_the_answers(learner)
    words = example_scene.answer_words
    totals = learner.state.n_lw.sum(axis=1)  # (R, W): every particle counts each answer once
    clock = learner.current_observations.counts(np.array([example_scene.index_of("clock-1")]))
    expected = np.zeros(len(words))
    expected[words.index("hanako")] = 2.0
    expected[words.index(SHARED)] = clock[0]  # the clock's pseudo-answer only
    assert clock[0] == (1.0 if sharedness == "hard" else pytest.approx(0.4781648, abs=1e-6))
    np.testing.assert_allclose(totals, np.broadcast_to(expected, totals.shape), atol=1e-12)
    assert learner.ownership()["plant-1"].owner == "hanako"


@pytest.mark.parametrize("update", ["rebuild", "incremental"])
def test_both_update_modes_learn_the_example(example_scene, update):
    from actowl.experiments.metrics import owner_accuracy

    learner = Learner(example_scene, LearnerConfig(update=update), seed=2)
    learner.preclassify({"Clock": 0.1, "Potted Plant": 0.1, "Bottle": 0.2})
    truth = example_scene.ground_truth()
    for _ in range(4):
        q = learner.ask()
        learner.tell(q.object_id, truth[q.object_id])
        assert learner.ownership()[q.object_id].probabilities[truth[q.object_id]] >= 0.9
    own = learner.ownership()
    assert owner_accuracy(truth, {o: b.owner for o, b in own.items()}) >= 0.75


def test_soft_fraction_is_the_log_odds_ratio():
    from actowl.engine.learner import soft_fraction

    assert soft_fraction(0.5) == 0.0 and soft_fraction(0.3) == 0.0
    assert soft_fraction(0.99) == pytest.approx(1.0) and soft_fraction(0.999) == 1.0
    assert soft_fraction(0.9) == pytest.approx(np.log(9) / np.log(99))
    assert 0 < soft_fraction(0.65) < soft_fraction(0.9) < 1


def test_soft_sharedness_keeps_shared_leaning_objects_askable(example_scene):
    learner = Learner(example_scene, LearnerConfig(sharedness="soft"), seed=0)
    marked = learner.preclassify({"Clock": 0.05, "Potted Plant": 0.35, "Cup": 0.9})
    assert marked == ["clock-1", "plant-1"]
    assert {"clock-1", "plant-1"} <= set(learner.candidates())
    own = learner.ownership()
    assert own["clock-1"].probabilities["shared"] > own["plant-1"].probabilities["shared"]
    learner.tell("plant-1", "hanako")  # the language was wrong: the answer wins
    assert learner.ownership()["plant-1"].owner == "hanako"
    assert "plant-1" not in learner.candidates()


def test_elimination_prior_gives_an_unanswered_concept_the_unclaimed_owner():
    from actowl.core import filter as pf
    from actowl.core.model import Hyperparameters
    from actowl.core.predictive import word_probabilities

    spec = pf.ModelSpec(
        n_concepts=4,
        n_components=1,
        n_words=4,
        n_dims=0,
        hyper=Hyperparameters(),
        m0=np.zeros(2),
        v0=np.eye(2),
        elimination=5.0,
    )
    # words: taro, hanako, jiro, shared; concepts 1-3 claim hanako, jiro, shared; 0 has no answer
    counts = np.array([[0, 0, 0, 0], [0, 3, 0, 0], [0, 0, 2, 0], [0, 0, 1, 4]], dtype=float)
    p = word_probabilities(spec, counts)
    assert p[0, 0] > 0.95  # the last owner
    plain = word_probabilities(pf.ModelSpec(**{**spec.__dict__, "elimination": 0.0}), counts)
    np.testing.assert_allclose(plain[0], 0.25)
    np.testing.assert_allclose(p[1:], plain[1:], atol=0.01)  # answered concepts: the counts win
    np.testing.assert_allclose(p.sum(axis=1), 1.0)
    # an owner who owns nothing: with no claims at all nothing changes
    np.testing.assert_allclose(word_probabilities(spec, np.zeros((4, 4))), 0.25)


def test_elimination_moves_the_last_owner_up_in_the_read_out(example_scene):
    truth = example_scene.ground_truth()
    told = ["cup-1", "book-1", "cup-2", "book-2", "bottle-1", "clock-1"]  # hanako, jiro, shared
    results = {}
    for strength in (None, 5.0):
        learner = Learner(example_scene, LearnerConfig(elimination=strength), seed=0)
        for oid in told:
            learner.tell(oid, truth[oid])
        results[strength] = learner.ownership()
    for oid in ("cup-3", "laptop-1", "glasses-1"):  # taro's, never asked
        assert (
            results[5.0][oid].probabilities["taro"] > results[None][oid].probabilities["taro"] + 0.1
        )


def test_confident_stops_only_when_every_candidate_is_sure(example_scene):
    learner = Learner(example_scene, seed=0)
    assert not learner.confident(0.9)
    for oid, owner in example_scene.ground_truth().items():
        learner.tell(oid, owner)
    assert learner.confident(0.9)  # no candidate left


def test_lookahead_selector_runs_and_learns(example_scene):
    from actowl.experiments.metrics import owner_accuracy

    learner = Learner(example_scene, LearnerConfig(selector="lookahead"), seed=0)
    learner.preclassify({"Clock": 0.1, "Potted Plant": 0.1, "Bottle": 0.2})
    truth = example_scene.ground_truth()
    for _ in range(4):
        q = learner.ask()
        assert set(q.utilities) == set(learner.candidates())
        learner.tell(q.object_id, truth[q.object_id])
    own = learner.ownership()
    assert owner_accuracy(truth, {o: b.owner for o, b in own.items()}) >= 0.9


def test_reliability_fixed_combines_answers_and_flags_contradictions(example_scene):
    # the example's first three objects: once book-1 and bag-1 are answered, the
    # contradicted cup-1 is the only candidate, so the question is about it
    data = example_scene.to_dict()
    data["objects"] = data["objects"][:3]
    scene = load_scene(data)
    learner = Learner(scene, LearnerConfig(reliability="fixed", reliability_value=0.9), seed=0)
    learner.tell("book-1", "hanako", "hanako")
    learner.tell("bag-1", "hanako", "hanako")
    q = learner.ask()
    assert q.object_id == "cup-1" and q.avoid == ()  # nobody answered about it yet
    learner.tell("cup-1", "hanako", "hanako")
    learner.tell("cup-1", "jiro", "taro")  # a second, contradicting answer is kept, not replaced
    assert learner.answer_history["cup-1"] == [("hanako", "hanako"), ("jiro", "taro")]
    assert "cup-1" in learner.contradictions()
    assert learner.candidates() == ["cup-1"]  # may be asked once more, to someone else
    q = learner.ask()
    assert q.object_id == "cup-1"
    assert q.avoid == ("hanako", "taro")  # everyone who answered, oldest first
    learner.tell("cup-1", "hanako", "jiro")
    own = learner.ownership()["cup-1"]
    assert own.owner == "hanako"
    assert "cup-1" not in learner.candidates()  # three answers: the re-ask limit (2) is used up


def test_a_fixed_reliability_answer_is_right_or_any_word_at_random(example_scene):
    """L(z) = Π_answers P(answer | owner z), with P from the story: right with probability ρ,
    else one of the W words uniformly (the right one included); each row scaled to max 1."""
    rho = 0.9
    learner = Learner(
        example_scene, LearnerConfig(reliability="fixed", reliability_value=rho), seed=0
    )
    words = example_scene.answer_words
    W = len(words)

    def story(said, z):
        right = rho * (said == z)
        wrong = (1 - rho) * sum(1.0 / W for u in range(W) if u == said)
        return right + wrong

    def expected(answers):
        row = np.array([np.prod([story(words.index(a), z) for a in answers]) for z in range(W)])
        return row / row.max()

    learner.tell("cup-1", "hanako", "hanako")
    learner.tell("cup-2", "jiro", "jiro")
    learner.tell("cup-2", "taro", "taro")  # a contradicting second answer
    evidence = learner.observations().evidence
    for oid, answers in (("cup-1", ["hanako"]), ("cup-2", ["jiro", "taro"])):
        np.testing.assert_allclose(evidence[example_scene.index_of(oid)], expected(answers))
    # with W = 4 words: a lone answer leaves (1 - ρ)/W / (ρ + (1 - ρ)/W) = 1/37 to the others
    cup = evidence[example_scene.index_of("cup-1")]
    assert W == 4 and cup[words.index("hanako")] == 1.0
    np.testing.assert_allclose(np.delete(cup, words.index("hanako")), 1 / 37)
    assert np.all(evidence[example_scene.index_of("book-1")] == 1.0)  # not answered


def test_trust_replaces_and_never_reasks(example_scene):
    learner = Learner(example_scene, seed=0)
    learner.tell("cup-1", "hanako", "hanako")
    learner.tell("cup-1", "jiro", "taro")
    assert learner.answer_history["cup-1"] == [("jiro", "taro")]
    assert learner.ownership()["cup-1"].owner == "jiro"
    assert "cup-1" not in learner.candidates()


def test_an_answer_fighting_strong_evidence_is_flagged(example_scene):
    learner = Learner(example_scene, LearnerConfig(reliability="fixed"), seed=0)
    truth = example_scene.ground_truth()
    for oid in ("cup-1", "book-1", "cup-2", "book-2", "ball-1", "cup-3", "laptop-1", "glasses-1"):
        learner.tell(oid, truth[oid])
    learner.tell("bag-1", "jiro")  # hanako's red backpack among her things, said to be jiro's
    assert "bag-1" in learner.contradictions()
    assert "cup-1" not in learner.contradictions()


def test_learned_reliability_singles_out_the_unreliable_responder(example_scene):
    learner = Learner(example_scene, LearnerConfig(reliability="learn"), seed=0)
    truth = example_scene.ground_truth()
    wrong = {"hanako": "jiro", "jiro": "taro", "taro": "hanako", "shared": "taro"}
    for j, oid in enumerate(example_scene.object_ids):
        if j % 3 == 0:
            learner.tell(oid, wrong[truth[oid]], "liar")
        else:
            learner.tell(oid, truth[oid], "honest")
    rel = learner.reliabilities
    assert rel["liar"] < rel["honest"]


def test_dont_know_waits_then_may_be_asked_once_more(example_scene):
    learner = Learner(example_scene, LearnerConfig(skip_cooldown=2), seed=0)
    learner.skip("cup-1")
    assert "cup-1" not in learner.candidates()
    learner.tell("book-1", "hanako")
    assert "cup-1" not in learner.candidates()
    learner.tell("cup-2", "jiro")
    assert "cup-1" in learner.candidates()  # two questions later
    learner.skip("cup-1")
    learner.tell("book-2", "jiro")
    learner.tell("ball-1", "jiro")
    assert "cup-1" not in learner.candidates()  # only once more


def test_forget_makes_an_object_askable_again(example_scene):
    learner = Learner(example_scene, seed=0)
    learner.tell("cup-1", "hanako")
    learner.forget("cup-1")
    assert "cup-1" in learner.candidates() and learner.answers == {}


def test_observed_use_pulls_an_object_to_its_users_concept(example_scene):
    """An object between two owners' areas, seen used by hanako, leans to hanako."""
    data = example_scene.to_dict()
    for obj in data["objects"]:
        obj.pop("area", None)
    for item in data.get("furniture", []):  # no areas: nothing may name one
        item.pop("area", None)
    data.pop("areas")
    data["model"] = {"concepts": 4}
    data["objects"].append(
        {
            "id": "mug-x",
            "class": "Cup",
            "x": -3.0,
            "y": 0.0,
            "color": "white",
            "size": "small",
            "shape": "round",
            "seen": ["hanako", "hanako", "hanako"],
        }
    )
    for obj in data["objects"]:
        if obj["owner"] == "hanako" if "owner" in obj else False:
            obj["seen"] = ["hanako"]
        elif obj.get("owner") == "jiro":
            obj["seen"] = ["jiro"]
    truth = {o["id"]: o["owner"] for o in data["objects"] if "owner" in o}
    probs = {}
    for use in (True, False):
        learner = Learner(load_scene(data), LearnerConfig(use_observations=use), seed=0)
        for oid in ("cup-1", "book-1", "cup-2", "book-2"):
            learner.tell(oid, truth[oid])
        probs[use] = learner.ownership()["mug-x"].probabilities["hanako"]
    assert probs[True] > probs[False] + 0.1


def test_observe_use_counts_the_sightings_and_updates_the_particles(example_scene):
    learner = Learner(example_scene, seed=0)
    assert learner.observations().sightings is None  # the example records no sighting
    learner.observe_use("cup-1", "hanako", count=2)
    learner.observe_use("cup-1", "hanako")
    learner.observe_use("book-2", "jiro")
    expected = np.zeros((len(example_scene.objects), len(example_scene.owners)))
    hanako, jiro = example_scene.owners.index("hanako"), example_scene.owners.index("jiro")
    expected[example_scene.index_of("cup-1"), hanako] = 3
    expected[example_scene.index_of("book-2"), jiro] = 1
    np.testing.assert_array_equal(learner.observations().sightings, expected)
    # the particles were computed from them: each concept's sightings are its objects'
    np.testing.assert_array_equal(learner.current_observations.sightings, expected)
    s = learner.state
    for r in range(s.n_particles):
        for c in range(s.n_lu.shape[1]):
            np.testing.assert_array_equal(s.n_lu[r, c], expected[s.C[r] == c].sum(0))
    with pytest.raises(SceneError, match="not an owner"):
        learner.observe_use("cup-1", "saburo")
    np.testing.assert_array_equal(learner.observations().sightings, expected)  # unchanged


def test_seen_by_an_unknown_person_is_refused(example_scene):
    data = example_scene.to_dict()
    data["objects"][0]["seen"] = ["saburo"]
    with pytest.raises(SceneError, match=r"objects\[cup-1\]\.seen"):
        load_scene(data)


def test_relearn_due_after_an_answer_naming_an_owner_named_before():
    from actowl.engine.learner import relearn_due

    answers = {4: 0, 7: 1, 2: 0, 9: 2}  # object -> word, in answer order
    assert relearn_due(answers, 2) and relearn_due(answers, 4)  # word 0 twice
    assert not relearn_due(answers, 7) and not relearn_due(answers, 9)  # named once
    assert not relearn_due({3: 1}, 3)


@pytest.mark.parametrize(
    ("update", "refits"),
    [("incremental", [3, 5, 7, 8, 9]), ("rebuild", [2, 3, 4, 5, 6, 7, 8, 9])],
)
def test_weights_are_refitted_after_repeated_owners_only_on_the_incremental_path(
    update, refits, monkeypatch
):
    # the incremental path re-fits the weights after an answer naming an owner named before
    # (a change then costs a rebuild); a rebuilding update re-fits after every answer
    import actowl.policies.relevance as relevance
    from actowl.scenes.bundled import bundled_scene_path

    scene = load_scene(bundled_scene_path("exp2-small-house"))
    truth = scene.ground_truth()
    calls = []
    learn = relevance.learn_weights

    def counted(spec, state, obs, answered, **kw):
        calls.append(len(answered))
        return learn(spec, state, obs, answered, **kw)

    monkeypatch.setattr(relevance, "learn_weights", counted)
    learner = Learner(scene, LearnerConfig(weights="auto", update=update), seed=1)
    by_owner = {}
    for oid, owner in truth.items():
        by_owner.setdefault(owner, []).append(oid)
    # answers 3, 5, 7, 8 and 9 name an owner an earlier answer named
    plan = ["hanako", "jiro", "hanako", "taro", "jiro", "shared", "taro", "hanako", "shared"]
    for owner in plan:
        oid = by_owner[owner].pop(0)
        learner.tell(oid, truth[oid])
    assert calls == refits


def test_a_large_predictive_is_written_into_kept_memory(monkeypatch):
    """Above KEEP_PREDICTIVE numbers the candidates' predictive reuses the learner's memory
    from question to question; the questions and their utilities are the same bytes."""
    from actowl.engine import learner as learner_module
    from actowl.scenes.bundled import bundled_scene_path

    scene = load_scene(bundled_scene_path("exp3-laboratory"))
    truth = scene.ground_truth()

    def session(keep):
        monkeypatch.setattr(learner_module, "KEEP_PREDICTIVE", keep)
        learner = Learner(scene, LearnerConfig(selector="hybrid", elimination=3.0), seed=4)
        asked, memory = [], []
        for _ in range(5):
            q = learner.ask()
            asked.append((q.object_id, q.utility, sorted(q.utilities.items())))
            memory.append(learner._predictive_memory)
            learner.tell(q.object_id, truth[q.object_id])
        return asked, memory

    fresh, none = session(10**12)
    kept, memory = session(1)
    assert kept == fresh
    assert all(m is None for m in none)
    assert memory[0] is not None and all(m is memory[0] for m in memory)  # one allocation


def test_answer_predictive_into_given_memory():
    from actowl.core.predictive import answer_predictive
    from actowl.scenes.bundled import bundled_scene_path

    scene = load_scene(bundled_scene_path("exp1-small-house"))
    learner = Learner(scene, LearnerConfig(), seed=0)
    spec, state, obs = learner.spec, learner.state, learner.observations()
    idx = np.arange(len(scene.objects))
    want = answer_predictive(spec, state, obs, idx)
    out = np.full(want.shape, np.nan)
    assert answer_predictive(spec, state, obs, idx, out=out) is out
    np.testing.assert_array_equal(out, want)
    with pytest.raises(ValueError, match="shape"):
        answer_predictive(spec, state, obs, idx, out=np.empty(want.shape[::-1]))


def test_the_predictive_by_kind_is_written_into_kept_memory(monkeypatch):
    """Rows by kind (a household with alike candidates) reuse the kept memory too."""
    from actowl.core import predictive
    from actowl.engine import learner as learner_module
    from test_predictive import household_learner

    written = []
    by_kind = predictive.answer_predictive_by_kind

    def spy(*args, memory=None):
        got = by_kind(*args, memory=memory)
        written.append(memory is not None and np.shares_memory(got[0], memory))
        return got

    monkeypatch.setattr(learner_module, "answer_predictive_by_kind", spy)

    def session(keep):
        monkeypatch.setattr(learner_module, "KEEP_PREDICTIVE", keep)
        learner = household_learner()
        truth = learner.scene.ground_truth()
        asked, memory = [], []
        for _ in range(4):
            q = learner.ask("hybrid")
            asked.append((q.object_id, q.utility, q.tied, sorted(q.utilities.items())))
            memory.append(learner._predictive_memory)
            learner.tell(q.object_id, truth[q.object_id])
        return asked, memory

    fresh, _ = session(10**12)
    assert written == [False] * 4
    kept, memory = session(1)
    assert kept == fresh and written[4:] == [True] * 4
    assert memory[0] is not None and all(m is memory[0] for m in memory)
    bad = np.empty(3)  # too small: a fresh array
    learner = household_learner()
    idx = np.array([learner.scene.index_of(o) for o in learner.candidates()])
    pred, _ = by_kind(learner.spec, learner.state, learner.current_observations, idx, memory=bad)
    assert not np.shares_memory(pred, bad)

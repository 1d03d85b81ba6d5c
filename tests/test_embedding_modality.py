"""Visual embeddings as a modality: the projection, the NIW predictive per concept against exact
enumeration and plain loops, the weight, the scene field's validation, the generator."""

import itertools
from dataclasses import replace

import numpy as np
import pytest
from scipy.special import logsumexp

from actowl.core import filter as pf
from actowl.core.features import (
    EMBEDDING_COMPONENTS,
    build_features,
    project_embeddings,
    signal_rank,
)
from actowl.core.model import Hyperparameters, embedding_prior
from actowl.core.predictive import concept_posterior, embedding_term, owner_marginals
from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.policies.relevance import learn_weights, weight_vector, with_weights
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import MAX_EMBEDDING_DIM, SceneError, load_scene
from reference import log_joint, log_niw_marginal

H = Hyperparameters()


# -- a tiny problem with embeddings ----------------------------------------------------------
def tiny(seed=0, N=4, L=2, K=2, W=3, d=2, answers=None, fixed=None, missing=(), w_e=1.0):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(N, 2)) * 0.5
    group = rng.integers(0, 2, size=N)
    e = rng.normal(size=(N, d)) * 0.6 + group[:, None] * 1.5
    e[list(missing)] = np.nan
    D = 4
    o = np.zeros((N, D))
    for n in range(N):
        o[n, rng.choice(D, size=2, replace=False)] = 1
    w = np.full(N, -1) if answers is None else np.asarray(answers)
    fixed = np.full(N, -1) if fixed is None else np.asarray(fixed)
    spec = pf.ModelSpec(
        n_concepts=L,
        n_components=K,
        n_words=W,
        n_dims=D,
        hyper=H,
        m0=x.mean(0),
        v0=0.1 * np.eye(2),
        w_answer=1.0,
        embedding_dims=d,
        w_embedding=w_e,
    )
    active = np.full((N, 2), D)
    for n in range(N):
        nz = np.flatnonzero(o[n])
        active[n, : nz.size] = nz
    obs = pf.Observations(
        positions=x,
        active=active,
        n_tokens=o.sum(1).astype(int),
        fixed_area=fixed,
        answers=w,
        answer_weight=np.where(w >= 0, 1.0, 0.0),
        embeddings=e,
    )
    return spec, obs, x, o, w, fixed, e


def joint_with_embeddings(C, I, x, o, w, e, spec, fixed):
    """The reference joint plus w_e Σ_l log p(e of concept l) from the raw points; an object
    without an embedding gives no factor."""
    total = log_joint(
        C, I, x, list(o), list(w), L=spec.n_concepts, K=spec.n_components, W=spec.n_words,
        h=H, m0=spec.m0, v0=spec.v0, fixed=fixed,
    )  # fmt: skip
    m0, kappa0, v0, nu0 = embedding_prior(spec.embedding_dims)
    for l in range(spec.n_concepts):
        pts = np.array([e[n] for n in range(len(C)) if C[n] == l and np.isfinite(e[n, 0])])
        pts = pts.reshape(-1, spec.embedding_dims)
        total += spec.w_embedding * log_niw_marginal(pts, m0, kappa0, v0, nu0)
    return total


def enumerate_rows(spec, x, o, w, e, fixed):
    N = len(x)
    choices = [[fixed[n]] if fixed[n] >= 0 else list(range(spec.n_components)) for n in range(N)]
    rows = []
    for C in itertools.product(range(spec.n_concepts), repeat=N):
        for I in itertools.product(*choices):
            rows.append((C, I, joint_with_embeddings(C, I, x, o, w, e, spec, fixed)))
    lp = np.array([r[2] for r in rows])
    p = np.exp(lp - logsumexp(lp))
    return [(r[0], r[1], pi) for r, pi in zip(rows, p, strict=True)]


def exact_estimates(spec, x, o, w, e, fixed):
    N = len(x)
    co, own = np.zeros((N, N)), np.zeros((N, spec.n_words))
    for C, _I, p in enumerate_rows(spec, x, o, w, e, fixed):
        C = np.array(C)
        co += p * (C[:, None] == C[None, :])
        for n in range(N):
            counts = np.zeros(spec.n_words)
            for m in range(N):
                if C[m] == C[n] and w[m] >= 0:
                    counts[w[m]] += 1
            own[n] += p * (counts + H.beta) / (counts.sum() + spec.n_words * H.beta)
    return co, own


@pytest.mark.parametrize(
    "case",
    [
        dict(seed=0, answers=[0, -1, 1, -1]),
        dict(seed=1, answers=[2, -1, -1, 2], fixed=[0, 1, 0, -1], missing=(2,)),
        dict(seed=2, N=5, L=2, K=2, W=2, d=3, answers=[0, 1, -1, -1, -1], fixed=[0, 0, 1, 1, 0]),
        dict(seed=0, answers=[0, -1, 1, -1], w_e=0.3),
    ],
)
def test_filter_with_embeddings_matches_exact_enumeration(case):
    spec, obs, x, o, w, fixed, e = tiny(**case)
    co_exact, own_exact = exact_estimates(spec, x, o, w, e, fixed)
    co, own = [], []
    seeds = range(8)
    for s in seeds:
        state, _ = pf.run(np.random.default_rng(s), spec, obs, range(len(x)), 3000)
        wts = state.weights()
        co.append(np.einsum("r,rab->ab", wts, (state.C[:, :, None] == state.C[:, None, :])))
        own.append(owner_marginals(spec, state, obs))
    for est, exact in ((np.array(co), co_exact), (np.array(own), own_exact)):
        mean = est.mean(0)
        se = est.std(0, ddof=1) / np.sqrt(len(seeds))
        # 5 standard errors over independent filters, plus a floor for the O(1/R) bias
        assert np.all(np.abs(mean - exact) <= 5 * se + 0.01), np.max(np.abs(mean - exact))


def test_embeddings_move_the_exact_posterior():
    """The enumeration above can fail: with the embedding weight at 0 the exact co-clustering
    is another one, so the filter's agreement is the modality's, not a coincidence."""
    spec, _, x, o, w, fixed, e = tiny(seed=0, answers=[0, -1, 1, -1])
    co1, _ = exact_estimates(spec, x, o, w, e, fixed)
    co0, _ = exact_estimates(replace(spec, w_embedding=0.0), x, o, w, e, fixed)
    assert np.max(np.abs(co1 - co0)) > 0.05
    # and a weight between 0 and 1 is a posterior of its own (the weight case above)
    co3, _ = exact_estimates(replace(spec, w_embedding=0.3), x, o, w, e, fixed)
    assert np.max(np.abs(co1 - co3)) > 0.05 and np.max(np.abs(co0 - co3)) > 0.02


@pytest.mark.parametrize("fixed", [[0, 1, 0, 1, 1], [-1, -1, 0, -1, 1]])
def test_leave_one_out_conditional_is_exact(fixed):
    """p(C_a = l | every other assignment of the particle, x_a, o_a, e_a, w_a) against the
    reference joint with C_a set to each concept (summed over a latent i_a): no sampling."""
    spec, obs, x, o, w, fixed, e = tiny(
        seed=4, N=5, L=3, K=2, d=2, answers=[0, -1, 1, -1, 2], fixed=fixed, missing=(3,), w_e=0.7
    )
    state, _ = pf.run(np.random.default_rng(1), spec, obs, range(5), 6)
    q = concept_posterior(spec, state, obs, np.arange(5), with_answer=True)
    for r in range(state.n_particles):
        for a in range(5):
            logits = []
            for l in range(spec.n_concepts):
                ks = [fixed[a]] if fixed[a] >= 0 else range(spec.n_components)
                terms = []
                for k in ks:
                    C, I = state.C[r].copy(), state.I[r].copy()
                    C[a], I[a] = l, k
                    terms.append(joint_with_embeddings(C, I, x, o, w, e, spec, fixed))
                logits.append(logsumexp(terms))
            exact = np.exp(np.array(logits) - logsumexp(logits))
            np.testing.assert_allclose(q[r, a], exact, rtol=1e-9, atol=1e-12)


def test_embedding_term_equals_plain_loop():
    spec, obs, *_ = tiny(seed=5, N=7, L=3, d=3, answers=[0, 1, -1, 2, -1, 0, 1], missing=(1, 4))
    state, _ = pf.run(np.random.default_rng(2), spec, obs, range(7), 9)
    idx = np.arange(7)
    got = embedding_term(spec, state, obs, idx, state.C[:, idx])
    m0, kappa0, v0, nu0 = spec.embedding_prior
    e = obs.embeddings
    for r in range(state.n_particles):
        for a in idx:
            for l in range(spec.n_concepts):
                if not np.isfinite(e[a, 0]):
                    assert got[r, a, l] == 0.0
                    continue
                others = [
                    e[m] for m in range(7) if m != a and state.C[r, m] == l and np.isfinite(e[m, 0])
                ]
                pts = np.array(others).reshape(-1, 3)
                both = np.vstack([pts, e[a]])
                want = log_niw_marginal(both, m0, kappa0, v0, nu0) - log_niw_marginal(
                    pts, m0, kappa0, v0, nu0
                )
                np.testing.assert_allclose(got[r, a, l], want, rtol=1e-10, atol=1e-10)


def test_statistics_follow_the_assignments_and_the_marginal_column():
    spec, obs, *_ = tiny(seed=6, N=6, L=3, d=2, answers=[0, -1, 1, -1, 2, -1], missing=(0,))
    state, _ = pf.run(np.random.default_rng(3), spec, obs, range(6), 8)
    state = pf.gibbs_sweep(np.random.default_rng(4), spec, state, obs)
    e = obs.embeddings
    m0, kappa0, v0, nu0 = spec.embedding_prior
    column = pf.modality_log_marginals(spec, state)[:, -1]
    for r in range(8):
        total = 0.0
        for l in range(3):
            pts = np.array([e[m] for m in range(6) if state.C[r, m] == l and m != 0]).reshape(-1, 2)
            np.testing.assert_allclose(state.n_le[r, l], len(pts))
            np.testing.assert_allclose(state.se[r, l], pts.sum(0), atol=1e-12)
            np.testing.assert_allclose(state.see[r, l], pts.T @ pts, atol=1e-12)
            total += log_niw_marginal(pts, m0, kappa0, v0, nu0)
        np.testing.assert_allclose(column[r], total, rtol=1e-10)
    # a move of the embedding weight reweights by Δw times that column
    new = replace(spec, w_embedding=0.25)
    np.testing.assert_allclose(pf.weight_log_ratio(spec, new, state), -0.75 * column, rtol=1e-12)


def test_weight_zero_is_the_model_without_embeddings():
    spec, obs, *_ = tiny(seed=7, N=6, L=3, d=2, answers=[0, -1, 1, -1, 2, -1], w_e=0.0)
    plain_spec = replace(spec, embedding_dims=0)
    plain_obs = replace(obs, embeddings=None)
    a, _ = pf.run(np.random.default_rng(9), spec, obs, range(6), 20)
    b, _ = pf.run(np.random.default_rng(9), plain_spec, plain_obs, range(6), 20)
    np.testing.assert_array_equal(a.C, b.C)
    np.testing.assert_array_equal(a.log_w, b.log_w)
    assert b.n_le is None
    np.testing.assert_array_equal(
        owner_marginals(spec, a, obs), owner_marginals(plain_spec, b, plain_obs)
    )


# -- the projection ----------------------------------------------------------------------------
def test_projection_is_whitened_deterministic_and_scale_free():
    rng = np.random.default_rng(0)
    raw = 3.0 * rng.normal(size=(30, 6)) @ rng.normal(size=(6, 16)) + rng.normal(size=(30, 16))
    raw[[3, 7]] = np.nan
    z = project_embeddings(raw)
    assert z.shape == (30, EMBEDDING_COMPONENTS)
    assert np.all(np.isnan(z[[3, 7]]))
    kept = np.delete(z, [3, 7], axis=0)
    np.testing.assert_allclose(kept.mean(0), 0.0, atol=1e-12)
    np.testing.assert_allclose(kept.T @ kept / kept.shape[0], np.eye(4), atol=1e-10)
    # the encoder's scale and offset, and the order of the objects, change nothing
    np.testing.assert_allclose(project_embeddings(3.0 * raw + 5.0), z, atol=1e-9)
    order = rng.permutation(30)
    np.testing.assert_allclose(project_embeddings(raw[order]), z[order], atol=1e-9)
    # the sign rule: every direction's largest loading is positive, so -E flips nothing of it
    np.testing.assert_allclose(project_embeddings(-raw), -z, atol=1e-9)


def test_projection_dimension_is_capped_by_the_rank():
    rng = np.random.default_rng(1)
    raw = rng.normal(size=(10, 2)) @ rng.normal(size=(2, 8))  # rank 2
    assert project_embeddings(raw).shape == (10, 2)
    assert project_embeddings(raw, components=1).shape == (10, 1)
    assert project_embeddings(raw[:1]) is None
    assert project_embeddings(np.ones((5, 8))) is None
    # two or three points: no noise level to tell a direction from, so no direction
    assert project_embeddings(raw[:3]) is None and project_embeddings(raw[:2]) is None


@pytest.mark.parametrize("shape", [(60, 64), (60, 16), (30, 512), (200, 8)])
def test_white_noise_keeps_no_direction(shape):
    """Gavish-Donoho's threshold sits above white noise's largest singular value."""
    for seed in range(10):
        raw = np.random.default_rng(seed).normal(size=shape) * 7.0 + 3.0
        assert project_embeddings(raw) is None


@pytest.mark.parametrize("rank", [1, 2, 3, 6])
def test_a_planted_structure_is_found_to_the_cap(rank):
    rng = np.random.default_rng(rank)
    signal = 2.0 * rng.normal(size=(60, rank)) @ rng.normal(size=(rank, 64))
    z = project_embeddings(signal + rng.normal(size=(60, 64)))
    assert z.shape == (60, min(rank, EMBEDDING_COMPONENTS))


def test_signal_rank_threshold():
    """τ = ω(β) · median(S): at β = 1, ω = 0.56 − 0.95 + 1.82 + 1.43 = 2.86."""
    sv = np.array([10.0, 2.87, 2.85, 1.0, 1.0])  # median 2.85
    assert signal_rank(sv, (5, 5)) == 1  # τ = 2.86 × 2.85 = 8.15: only 10 above
    sv = np.array([3.0, 1.05, 1.0, 0.5, 0.2])  # τ = 2.86 × 1.0: only 3.0 above
    assert signal_rank(sv, (5, 5)) == 1
    assert signal_rank(np.array([2.85, 1.0, 0.5]), (3, 3)) == 0  # 2.85 < 2.86
    assert signal_rank(np.array([2.87, 1.0, 0.5]), (3, 3)) == 1
    # β = 0.5: ω = 0.07 − 0.2375 + 0.91 + 1.43 = 2.1725
    assert signal_rank(np.array([2.18, 1.0, 0.1]), (3, 6)) == 1
    assert signal_rank(np.array([2.17, 1.0, 0.1]), (3, 6)) == 0
    # only the first min(shape) values count
    assert signal_rank(np.array([2.87, 1.0, 0.5, 0.0, 0.0]), (3, 9)) == signal_rank(
        np.array([2.87, 1.0, 0.5]), (3, 9)
    )
    assert signal_rank(np.array([]), (0, 5)) == 0


# -- the scene field -----------------------------------------------------------------------------
def scene_data(embeddings):
    objects = [
        {"id": f"cup-{j}", "class": "Cup", "x": float(j), "y": 0.0, "owner": o}
        for j, o in enumerate(["a", "b", "a", "b"])
    ]
    for obj, emb in zip(objects, embeddings, strict=False):
        if emb is not None:
            obj["embedding"] = emb
    return {"name": "s", "environment": "household", "owners": ["a", "b"], "objects": objects}


@pytest.mark.parametrize(
    "embedding, message",
    [
        ([1.0, float("nan")], "objects[cup-0].embedding: entry 1 must be a finite number"),
        ([1.0, float("inf")], "objects[cup-0].embedding: entry 1 must be a finite number"),
        ([1.0, "2"], "objects[cup-0].embedding: entry 1 must be a number, not str '2'"),
        ([True, 2.0], "objects[cup-0].embedding: entry 0 must be a number, not bool True"),
        ([1.0, 1e7], "objects[cup-0].embedding: entry 1 must be within ±1e+06"),
        ([], "objects[cup-0].embedding: must hold 1 to 4096 numbers, not 0"),
        ([0.0] * (MAX_EMBEDDING_DIM + 1), "must hold 1 to 4096 numbers, not 4097"),
        ("abc", "objects[cup-0].embedding: must be a list of numbers, not str 'abc'"),
        ({"a": 1}, "objects[cup-0].embedding: must be a list of numbers, not dict"),
    ],
)
def test_a_bad_embedding_is_one_line(embedding, message):
    with pytest.raises(SceneError) as info:
        load_scene(scene_data([embedding, [1.0, 2.0]]))
    assert len(info.value.problems) == 1, info.value.problems
    assert message in info.value.problems[0]


def test_embeddings_of_one_scene_have_one_dimension():
    with pytest.raises(SceneError) as info:
        load_scene(scene_data([[1.0, 2.0], [1.0, 2.0, 3.0]]))
    assert info.value.problems == [
        "objects[cup-1].embedding: 3 numbers, but objects[cup-0].embedding has 2 "
        "(every embedding of a scene has one dimension)"
    ]


def test_a_partial_set_leaves_the_others_unobserved_and_round_trips():
    scene = load_scene(scene_data([[1.0, 2.0], None, [0.0, 1.0], [3.0, 1.0]]))
    assert scene.objects[1].embedding is None
    again = load_scene(scene.to_dict())
    assert again == scene
    assert "embedding" not in again.to_dict()["objects"][1]
    # three embeddings: too few to tell a direction from the noise, so no modality
    assert build_features(scene).embeddings is None
    data = generate_scene(
        "household", owners=3, objects=30, seed=1, embeddings="owner", embedding_signal=2.0
    )
    del data["objects"][4]["embedding"]
    f = build_features(load_scene(data))
    assert f.embeddings.shape[1] >= 1 and np.isnan(f.embeddings[4]).all()
    assert np.isfinite(np.delete(f.embeddings, 4, axis=0)).all()


def test_a_scene_without_embeddings_has_no_modality():
    scene = load_scene(scene_data([None] * 4))
    learner = Learner(scene, Settings(weights="auto"), seed=0)
    assert learner.features.embeddings is None
    assert learner.spec.embedding_dims == 0 and learner.state.n_le is None
    assert "embedding" not in learner.learned_weights
    assert "embedding" not in scene.to_dict().get("model", {}).get("weights", {})


def test_the_scene_and_the_settings_give_the_embedding_weight():
    data = scene_data([[1.0, 2.0], [0.0, 1.0], [1.0, 2.5], [0.5, 0.2]])
    data["model"] = {"weights": {"embedding": 0.3}}
    assert Learner(load_scene(data), seed=0).spec.w_embedding == 0.3
    learner = Learner(load_scene(data), Settings(weights={"embedding": 2.0}), seed=0)
    assert learner.spec.w_embedding == 2.0
    with pytest.raises(ValueError, match="embedding must be >= 0"):
        Settings(weights={"embedding": -1.0})


# -- learned weight ----------------------------------------------------------------------------
def test_the_embedding_weight_is_learned_with_the_others():
    data = generate_scene(
        "household", owners=3, objects=24, seed=5, color_strength=0.3, embeddings="owner",
        embedding_signal=2.0,
    )  # fmt: skip
    scene = load_scene(data)
    learner = Learner(scene, Settings(weights="auto", particles=30), seed=1)
    truth = scene.ground_truth()
    state, spec = learner.state, learner.spec
    vec = weight_vector(spec, state)
    assert vec.size == 2 + spec.block_weights.size and vec[-1] == spec.w_embedding
    moved = with_weights(spec, np.r_[vec[:-1], 0.3])
    assert moved.w_embedding == 0.3 and np.array_equal(moved.block_weights, spec.block_weights)
    for oid in scene.object_ids[:12]:
        learner.tell(oid, truth[oid])
    new, best = learn_weights(
        learner.spec, learner.state, learner.current_observations,
        np.arange(12), start=weight_vector(learner.spec, learner.state),
    )  # fmt: skip
    assert new.size == vec.size and np.isfinite(best)
    # strong owner styles: the leave-one-out score keeps the embeddings (never weight 0)
    assert new[-1] > 0
    assert learner.learned_weights["embedding"] == learner.spec.w_embedding


# -- the generator ---------------------------------------------------------------------------
def test_generated_embeddings_leave_the_rest_of_the_scene_alone():
    plain = generate_scene("household", owners=3, objects=20, seed=4)
    for kind in ("owner", "noise"):
        data = generate_scene("household", owners=3, objects=20, seed=4, embeddings=kind)
        assert data == generate_scene("household", owners=3, objects=20, seed=4, embeddings=kind)
        stripped = [{k: v for k, v in o.items() if k != "embedding"} for o in data["objects"]]
        assert {**data, "objects": stripped} == plain
        assert all(len(o["embedding"]) == 64 for o in data["objects"])
        load_scene(data)


def test_owner_embeddings_carry_the_owner_and_noise_does_not():
    def separation(kind):
        data = generate_scene(
            "household", owners=3, objects=60, seed=2, embeddings=kind, embedding_dim=16,
            embedding_signal=1.0 if kind == "owner" else None,
        )  # fmt: skip
        e = np.array([o["embedding"] for o in data["objects"]])
        owner = [str(o["owner"]) for o in data["objects"]]
        means = np.array([e[[w == u for w in owner]].mean(0) for u in sorted(set(owner))])
        return np.linalg.norm(means - means.mean(0), axis=1).mean()

    assert separation("owner") > 2.0 > 1.0 > separation("noise")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(embeddings="clip"), "embeddings must be one of owner, noise, not 'clip'"),
        (dict(embedding_dim=8), "embedding_dim needs embeddings"),
        (dict(embeddings="owner", embedding_dim=0), "embedding_dim must be in [1, 4096], not 0"),
        (dict(embeddings="noise", embedding_signal=1.0), "embedding_signal needs"),
        (dict(embeddings="owner", embedding_signal=-1.0), "embedding_signal must be a number in"),
    ],
)
def test_generator_refuses_bad_embedding_options(kwargs, message):
    with pytest.raises(SceneError) as info:
        generate_scene("household", owners=3, objects=10, seed=0, **kwargs)
    assert len(info.value.problems) == 1 and message in info.value.problems[0]


# -- the API -----------------------------------------------------------------------------------
@pytest.fixture
def client(tmp_path):
    import httpx

    from actowl.app.server import create_app, running
    from actowl.app.store import Store, StoreConfig

    db = tmp_path / "home.sqlite"
    data = scene_data([[1.0, 2.0], [0.0, 1.0], None, [0.5, 0.2]])
    Store.create(db, load_scene(data), StoreConfig(settings=Settings(particles=10)), seed=0).close()
    app = create_app(db)
    with running(app, timeout=10) as url, httpx.Client(base_url=url, timeout=10) as c:
        yield c
    app.state.store.close()


def test_the_api_adds_an_object_with_an_embedding(client):
    new = {"id": "cup-9", "class": "Cup", "x": 1.0, "y": 0.0, "embedding": [1, 0.5]}
    r = client.post("/api/objects", json=new)
    assert r.status_code == 201, r.text
    scene = client.get("/api/scene").json()
    added = [o for o in scene["objects"] if o["id"] == "cup-9"]
    assert added and added[0]["embedding"] == [1.0, 0.5]


@pytest.mark.parametrize(
    "embedding, status",
    [([1.0, 2.0, 3.0], 409), ([], 422), (["1", 2.0], 422), ([1.0, 1e7], 422), ("x", 422)],
)
def test_the_api_refuses_a_bad_embedding_and_stores_nothing(client, embedding, status):
    before = client.get("/api/scene").json()
    new = {"id": "cup-9", "class": "Cup", "x": 1.0, "y": 0.0, "embedding": embedding}
    r = client.post("/api/objects", json=new)
    assert r.status_code == status, r.text
    assert set(r.json()) >= {"error"}
    assert client.get("/api/scene").json() == before


@pytest.mark.parametrize("d", [1, 2, 4])
def test_the_embedding_prior_expects_the_scene_spread(d):
    m0, kappa0, v0, nu0 = embedding_prior(d)
    assert nu0 == d + 2 and kappa0 == 1.0 and not m0.any()
    # E[Σ] = V0 / (ν0 − d − 1) is the identity: the whitened scene's own covariance
    np.testing.assert_array_equal(v0 / (nu0 - d - 1), np.eye(d))


def test_the_noise_level_counts_the_centred_degrees_of_freedom():
    """n points centred span n − 1 directions: the n-th singular value is 0 by construction
    and must not pull the median (the noise level) down."""
    u = np.array([[1.0, -1.0, 0.0], [1.0, 1.0, -2.0]]).T / np.sqrt([2.0, 6.0])  # ⟂ ones
    v = np.eye(100)[:2]
    raw = 5.0 + u @ np.diag([2.0, 1.0]) @ v  # 3 points, singular values 2 and 1
    # over the two real values: τ = ω(0.02) · 1.5 ≈ 2.2 > 2, nothing stands out; with the
    # structural 0 as a third value the median would be 1 and the direction of 2 would
    assert signal_rank(np.array([2.0, 1.0]), (2, 100)) == 0
    assert signal_rank(np.array([2.0, 1.0, 0.0]), (3, 100)) == 1
    assert project_embeddings(raw) is None


def test_the_sweeps_leave_objects_with_an_embedding_and_the_pseudo_joint_weighs_them():
    """rejuvenation's sweeps and reinsertion carry no embedding term: they must not move an
    object with an embedding, and their log joint adds w_e times the embeddings' column."""
    from actowl.core.rejuvenation import pseudo_joint, sweepable

    fixed = [0, 1, 0, 1, 1, 0]
    spec, obs, *_ = tiny(seed=8, N=6, L=3, d=2, fixed=fixed, missing=(1, 4), w_e=0.5)
    spec = replace(spec, block_of_dim=np.zeros(spec.n_dims, dtype=int), block_weights=np.ones(1))
    state, _ = pf.run(np.random.default_rng(0), spec, obs, range(6), 5)
    assert list(sweepable(spec, obs, state)) == [1, 4]
    plain = replace(spec, embedding_dims=0)
    bare = replace(state, n_le=None, se=None, see=None)
    column = pf.modality_log_marginals(spec, state)[:, -1]
    np.testing.assert_allclose(
        pseudo_joint(spec, state, obs), pseudo_joint(plain, bare, obs) + 0.5 * column, rtol=1e-12
    )

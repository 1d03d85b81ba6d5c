"""The embedding extra on a tiny BERT the test writes (real loading code, small data).

The NumPy encoder is checked against a plain-loop BERT written here from the formulas; the
placement of an unknown class against the weighted mean of its neighbours; the backend's
modes and its one warning. (benchmarks/embedding_classes.py checks the real MiniLM against
its published embedding and measures the held-out accuracy.)
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from safetensors.numpy import save_file

from actowl.language import embedding
from actowl.language.embedding import ClassPlacer, MiniLM, find_model_dir
from actowl.language.rules import RulesBackend

H, HEADS, LAYERS, INTER = 8, 2, 2, 16
WORDS = ["cup", "mug", "clock", "fridge", "frobnicator", "tiny", "red", "plant", "book"]


def tokenizer_json(vocab: dict[str, int]) -> dict:
    """A ``tokenizer.json`` (the file format every tokenizers version reads, as the model ships
    it): word-level vocabulary, whitespace split, ``[CLS] $A [SEP]`` around each text."""
    special = {t: {"id": t, "ids": [vocab[t]], "tokens": [t]} for t in ("[CLS]", "[SEP]")}
    cls, sep = ({"SpecialToken": {"id": t, "type_id": 0}} for t in ("[CLS]", "[SEP]"))
    seq = [cls, {"Sequence": {"id": "A", "type_id": 0}}, sep]
    pair = [
        *seq,
        {"Sequence": {"id": "B", "type_id": 1}},
        {"SpecialToken": {"id": "[SEP]", "type_id": 1}},
    ]
    return {
        "version": "1.0", "truncation": None, "padding": None, "added_tokens": [],
        "normalizer": None, "pre_tokenizer": {"type": "Whitespace"},
        "post_processor": {"type": "TemplateProcessing", "single": seq, "pair": pair,
                           "special_tokens": special},
        "decoder": None, "model": {"type": "WordLevel", "vocab": vocab, "unk_token": "[UNK]"},
    }  # fmt: skip


@pytest.fixture(scope="module")
def model_dir(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("tiny-bert")
    vocab = {w: i for i, w in enumerate(["[PAD]", "[UNK]", "[CLS]", "[SEP]", *WORDS])}
    (path / "tokenizer.json").write_text(json.dumps(tokenizer_json(vocab)), encoding="utf-8")
    rng = np.random.default_rng(0)
    w: dict[str, np.ndarray] = {
        "embeddings.word_embeddings.weight": rng.normal(size=(len(vocab), H)),
        "embeddings.position_embeddings.weight": rng.normal(size=(16, H)),
        "embeddings.token_type_embeddings.weight": rng.normal(size=(2, H)),
        "embeddings.LayerNorm.weight": 1 + 0.1 * rng.normal(size=H),
        "embeddings.LayerNorm.bias": 0.1 * rng.normal(size=H),
    }
    shapes = {
        "attention.self.query": (H, H), "attention.self.key": (H, H),
        "attention.self.value": (H, H), "attention.output.dense": (H, H),
        "intermediate.dense": (INTER, H), "output.dense": (H, INTER),
    }  # fmt: skip
    for i in range(LAYERS):
        p = f"encoder.layer.{i}."
        for name, shape in shapes.items():
            w[p + name + ".weight"] = 0.5 * rng.normal(size=shape)
            w[p + name + ".bias"] = 0.1 * rng.normal(size=shape[0])
        for ln in ("attention.output.LayerNorm", "output.LayerNorm"):
            w[p + ln + ".weight"] = 1 + 0.1 * rng.normal(size=H)
            w[p + ln + ".bias"] = 0.1 * rng.normal(size=H)
    save_file({k: v.astype(np.float32) for k, v in w.items()}, str(path / "model.safetensors"))
    config = {"hidden_size": H, "num_attention_heads": HEADS, "num_hidden_layers": LAYERS,
              "intermediate_size": INTER, "layer_norm_eps": 1e-12}  # fmt: skip
    (path / "config.json").write_text(json.dumps(config), encoding="utf-8")
    return path


def _loop_bert(w: dict[str, np.ndarray], ids: list[int]) -> np.ndarray:
    """BERT from its formulas, one token and one head at a time (the reference)."""

    def ln(v, g, b):
        m = sum(v) / len(v)
        var = sum((x - m) ** 2 for x in v) / len(v)
        return [(x - m) / math.sqrt(var + 1e-12) * g[j] + b[j] for j, x in enumerate(v)]

    def lin(v, name):
        W, b = w[name + ".weight"], w[name + ".bias"]
        return [sum(W[o][j] * v[j] for j in range(len(v))) + b[o] for o in range(len(b))]

    x = [
        ln(
            [float(w["embeddings.word_embeddings.weight"][t][j]
                   + w["embeddings.position_embeddings.weight"][pos][j]
                   + w["embeddings.token_type_embeddings.weight"][0][j]) for j in range(H)],
            w["embeddings.LayerNorm.weight"], w["embeddings.LayerNorm.bias"],
        )
        for pos, t in enumerate(ids)
    ]  # fmt: skip
    d = H // HEADS
    for i in range(LAYERS):
        p = f"encoder.layer.{i}."
        q = [lin(v, p + "attention.self.query") for v in x]
        k = [lin(v, p + "attention.self.key") for v in x]
        val = [lin(v, p + "attention.self.value") for v in x]
        ctx = []
        for a in range(len(x)):
            row = []
            for h in range(HEADS):
                s = [sum(q[a][h * d + j] * k[c][h * d + j] for j in range(d)) / math.sqrt(d)
                     for c in range(len(x))]  # fmt: skip
                e = [math.exp(z - max(s)) for z in s]
                att = [z / sum(e) for z in e]
                row += [sum(att[c] * val[c][h * d + j] for c in range(len(x))) for j in range(d)]
            ctx.append(row)
        x = [
            ln([u + o for u, o in zip(x[a], lin(ctx[a], p + "attention.output.dense"))],
               w[p + "attention.output.LayerNorm.weight"], w[p + "attention.output.LayerNorm.bias"])
            for a in range(len(x))
        ]  # fmt: skip
        out = []
        for v in x:
            mid = [
                0.5 * z * (1 + math.erf(z / math.sqrt(2))) for z in lin(v, p + "intermediate.dense")
            ]
            out.append(ln([u + o for u, o in zip(v, lin(mid, p + "output.dense"))],
                          w[p + "output.LayerNorm.weight"], w[p + "output.LayerNorm.bias"]))  # fmt: skip
        x = out
    mean = np.mean(np.asarray(x), axis=0)
    return mean / np.linalg.norm(mean)


def test_numpy_encoder_equals_the_plain_loop(model_dir):
    m = MiniLM(model_dir)
    texts = ["cup", "tiny red cup", "frobnicator", "red plant book mug clock", "zzz unknown"]
    got = m.embed(texts)
    for text, vec in zip(texts, got):
        ids = m.tokenizer.encode(text).ids
        assert ids[0] == 2 and ids[-1] == 3
        np.testing.assert_allclose(vec, _loop_bert(m.w, ids), rtol=0, atol=1e-5)
    # batching by length never mixes sequences: each alone gives the same vector
    for text, vec in zip(texts, got):
        np.testing.assert_allclose(m.embed([text])[0], vec, atol=1e-12)


def test_tokenizer_truncates_to_the_model_length_without_padding(model_dir):
    """tokenizers 0.x and 1.x alike: long texts end at MAX_TOKENS ids, short ones are not padded."""
    m = MiniLM(model_dir)
    long_ids = m.tokenizer.encode("cup " * (3 * embedding.MAX_TOKENS)).ids
    assert len(long_ids) == embedding.MAX_TOKENS
    assert long_ids[0] == 2 and long_ids[-1] == 3
    assert m.tokenizer.encode("red cup").ids == [2, 4 + WORDS.index("red"), 4, 3]


TABLE = {
    "Cup": {"household": 0.8, "laboratory": 0.7, "phrase": "cup", "synonyms": ["mug"]},
    "Clock": {"household": 0.1, "laboratory": 0.1, "phrase": "clock"},
    "Refrigerator": {"household": 0.05, "laboratory": 0.1, "phrase": "fridge"},
    "Book": {"household": 0.9, "laboratory": 0.8, "phrase": "book"},
}


def test_placement_is_the_weighted_mean_of_the_neighbours(model_dir):
    placer = ClassPlacer(MiniLM(model_dir), TABLE, k=2)
    near = placer.neighbours("Frobnicator")
    assert len(near) == 2 and len({n for n, _ in near}) == 2
    enc = MiniLM(model_dir)
    sims = {}
    for name, entry in TABLE.items():
        texts = {name, entry["phrase"], *entry.get("synonyms", [])}
        sims[name] = max(float(enc.embed([t.lower()])[0] @ enc.embed(["frobnicator"])[0])
                         for t in texts)  # fmt: skip
    expected = sorted(sims, key=lambda n: -sims[n])[:2]
    assert [n for n, _ in near] == expected
    weights = [max(sims[n], 0) for n in expected]
    for env in ("household", "laboratory"):
        values = [TABLE[n][env] for n in expected]
        want = np.dot(weights, values) / sum(weights) if sum(weights) > 0 else np.mean(values)
        assert placer.p_owned("Frobnicator", env) == pytest.approx(want, abs=1e-6)


def test_backend_modes_and_one_warning(model_dir, monkeypatch, caplog):
    monkeypatch.setenv(embedding.MODEL_ENV, str(model_dir))
    assert find_model_dir() == model_dir
    table = {"fallback_p_owned": 0.5, "default_environment": "household",
             "environments": {"household": ["home"], "laboratory": ["lab"]}, "classes": TABLE}  # fmt: skip
    on = RulesBackend(table, embeddings="on")
    with caplog.at_level("WARNING", logger="actowl.language.rules"):
        first = on.classify(["Frobnicator", "Cup"], "household")
        again = on.classify(["Frobnicator"], "household")
    placer = ClassPlacer(MiniLM(model_dir), TABLE)
    assert first["Frobnicator"] == pytest.approx(placer.p_owned("Frobnicator", "household"))
    assert (
        first["Frobnicator"] != 0.5
        and first["Cup"] == 0.8
        and again == {"Frobnicator": first["Frobnicator"]}
    )
    assert len(caplog.records) == 1 and "nearest classes" in caplog.records[0].getMessage()
    assert RulesBackend(table, embeddings="off").classify(["Frobnicator"], "home") == {
        "Frobnicator": 0.5
    }
    with pytest.raises(ValueError, match="embeddings must be one of auto, on, off"):
        RulesBackend(embeddings="yes")


def test_without_a_model_auto_falls_back_and_on_refuses(tmp_path, monkeypatch):
    monkeypatch.setattr(embedding, "find_model_dir", lambda: None)
    assert RulesBackend(embeddings="auto").classify(["Frobnicator"], "home") == {"Frobnicator": 0.5}
    with pytest.raises(ValueError, match="needs the embeddings extra"):
        RulesBackend(embeddings="on").classify(["Frobnicator"], "home")


def test_model_directory_from_the_environment_must_hold_the_files(tmp_path, monkeypatch):
    monkeypatch.setenv(embedding.MODEL_ENV, str(tmp_path))
    with pytest.raises(ValueError, match=r"no config\.json and model\.safetensors"):
        find_model_dir()

"""How well the rules backend understands answers: the corpora and the simulated user.

Run:  python benchmarks/understanding.py [--rounds 1000] [--out docs/results/language/understanding.txt]

Prints the accuracy on each answer corpus of tests/data (the tuning corpora must be 100 %;
``answer_corpus_heldout.yaml`` was written before the rules that read it and never tuned on),
then, for every bundled scene, the share of simulated answers (``--rounds`` rounds over every
object, seed 0) understood as meant at typo rate 0 and 1, and the same with every speech style
at rate 1 (aliases: one per owner, its name capitalised with "-chan", so every scene has some),
with how many misses named a wrong owner (never allowed) rather than ``unknown``.
"""

from __future__ import annotations

import argparse
import glob
import importlib.util
import time
from pathlib import Path
from typing import Any

import numpy as np
from _table import emit

from actowl.experiments.user import SimulatedUser
from actowl.language.rules import RulesBackend
from actowl.scenes.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]


def _corpus_misses() -> Any:
    """The test suite's corpus scorer (tests/test_language_rules.py), loaded from its file, so
    the script counts a case right exactly when the test does."""
    spec = importlib.util.spec_from_file_location(
        "corpus_scoring", ROOT / "tests" / "test_language_rules.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.corpus_misses


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=1000)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    rules = RulesBackend(embeddings="off")
    corpus_misses = _corpus_misses()
    lines = ["| corpus | right | accuracy |", "|---|---|---|"]
    for name in ("answer_corpus", "answer_corpus_people", "answer_corpus_heldout"):
        wrong, n = corpus_misses(rules, ROOT / "tests" / "data" / f"{name}.yaml")
        lines.append(f"| {name}.yaml | {n - len(wrong)} / {n} | {(n - len(wrong)) / n:.1%} |")
    lines += ["", "| scene | user | answers | understood | wrong owner |", "|---|---|---|---|---|"]
    styles = {"pronoun_rate": 1.0, "alias_rate": 1.0, "japanese_rate": 1.0}
    start = time.perf_counter()
    count = 0
    for path in sorted(glob.glob(str(ROOT / "src/actowl/data/scenes/*.yaml"))):
        scene = load_scene(path)
        data = scene.to_dict()
        data["aliases"] = {o: [f"{o.capitalize()}-chan"] for o in scene.owners}
        aliased = load_scene(data)
        runs = [
            ("noise 0", scene, {}),
            ("typo 1", scene, {"typo_rate": 1.0}),
            ("styles 1", aliased, styles),
            ("styles 1 + typo 1", aliased, {**styles, "typo_rate": 1.0}),
        ]
        for label, sc, rates in runs:
            user = SimulatedUser(sc, np.random.default_rng(0), **rates)
            ok = wrong_owner = 0
            said = [user.answer(o.id) for _ in range(args.rounds) for o in sc.objects]
            for u in said:
                got = rules.understand(
                    "", u.text, u.responder, sc.owners, sc.relations, tuple(sc.group_labels),
                    sc.aliases,
                ).owner  # fmt: skip
                ok += got == u.said
                wrong_owner += got not in (u.said, "unknown")
            count += len(said)
            lines.append(
                f"| {Path(path).stem} | {label} | {len(said)} | {ok / len(said):.1%} | "
                f"{wrong_owner} |"
            )
    per = (time.perf_counter() - start) / count * 1000
    lines += ["", f"{per:.2f} ms per answer (simulated user and parser together)"]
    emit(lines, args.out)


if __name__ == "__main__":
    main()

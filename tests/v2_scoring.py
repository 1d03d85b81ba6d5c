"""Scoring of the answer corpora v2 and v3 (tests/data/answer_corpus_v*.yaml), shared by the tests
and benchmarks/understanding_v2.py, so that both count a case right in the same way.

Roles: both halves of v2 (``TUNE`` and ``TEST``) are tuning data (``TUNING``): the rules were
changed while reading them. ``HELDOUT`` (answer_corpus_v3_test.yaml, written by someone who has
not read the parser) is the held-out file, scored once.

A case is right when the understood owner is the expected one. An expected group label ``a+b``
is also right as ``unknown`` naming exactly those members when the scene declares no such
group (the understanding then asks to confirm the group, docs/language.md). A case with
``suggest`` also needs the suggested responder to be that owner.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

DATA = Path(__file__).resolve().parent / "data"
TUNE = DATA / "answer_corpus_v2_tune.yaml"
TEST = DATA / "answer_corpus_v2_test.yaml"
TUNING = (TUNE, TEST)
HELDOUT = DATA / "answer_corpus_v3_test.yaml"
PROBES = DATA / "answer_probes_lang.yaml"


@dataclass(frozen=True)
class Scored:
    case: dict[str, Any]
    owner: str
    confidence: float
    members: tuple[str, ...]
    suggest: str | None
    right: bool
    stored: bool  # an owner (not unknown) would be stored
    definite_wrong: bool  # stored and not the truth


def load(path: Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    return data["scenes"], data["cases"]


def score(backend: Any, path: Path) -> list[Scored]:
    scenes, cases = load(path)
    out = []
    for case in cases:
        scene = scenes[case["scene"]]
        owners = [str(o) for o in scene["owners"]]
        r = backend.understand(
            "Whose is this?",
            case["answer"],
            str(case["responder"]),
            owners,
            scene.get("relations") or {},
            tuple(scene.get("groups") or ()),
            scene.get("aliases"),
        )
        want = str(case["expected"])
        right = r.owner == want
        if not right and r.owner == "unknown" and "+" in want and r.members:
            right = set(r.members) == set(want.split("+"))
        suggest = getattr(r, "suggest", None)
        if "suggest" in case and suggest != case["suggest"]:
            right = False
        stored = r.owner != "unknown"
        out.append(
            Scored(case, r.owner, float(r.confidence), tuple(r.members), suggest, right,
                   stored, stored and r.owner != want)
        )  # fmt: skip
    return out

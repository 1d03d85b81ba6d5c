"""The answer corpus v2 (tests/data/answer_corpus_v2_*.yaml): accuracy per kind, language and
household, calibration of the confidence, and definite wrong owners before and after confirming.

Run:  python benchmarks/understanding_v2.py --half tune [--out docs/results/language/v2_tune.txt]
      python benchmarks/understanding_v2.py --half test  (the held-out half: scored once)

A case is right as tests/v2_scoring.py counts it. "Definite wrong" is an owner the backend would
store that is not the truth. Confirmation (``Interpretation.confirm``, below
``CONFIRM_THRESHOLD``) asks "So it's X's?" before storing: a person answers it truthfully, so
after confirmation a definite wrong owner is one stored at or above the threshold. Calibration:
the stored answers (owner not ``unknown``) in 10 equal-width confidence bins, each bin's mean
confidence against its share right (the reliability diagram as a table) and the expected
calibration error ECE = sum over bins of (bin size / n) x |share right - mean confidence|.
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

from _table import emit

from actowl.language.base import CONFIRM_THRESHOLD
from actowl.language.rules import RulesBackend

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from v2_scoring import TEST, TUNE, Scored, load, score  # noqa: E402

BINS = 10


def reliability(rows: list[Scored]) -> tuple[list[str], float]:
    """The reliability table of the stored answers and their ECE."""
    stored = [r for r in rows if r.stored]
    bins: dict[int, list[Scored]] = defaultdict(list)
    for r in stored:
        bins[min(int(r.confidence * BINS), BINS - 1)].append(r)
    lines = ["| confidence | answers | mean confidence | share right |", "|---|---|---|---|"]
    ece = 0.0
    for b in sorted(bins):
        group = bins[b]
        conf = sum(r.confidence for r in group) / len(group)
        acc = sum(r.case["expected"] == r.owner for r in group) / len(group)
        ece += len(group) / max(len(stored), 1) * abs(acc - conf)
        lines.append(
            f"| {b / BINS:.1f}-{(b + 1) / BINS:.1f} | {len(group)} | {conf:.3f} | {acc:.3f} |"
        )
    return lines, ece


def table(rows: list[Scored], key: str, households: dict[str, str]) -> list[str]:
    groups: dict[str, list[Scored]] = defaultdict(list)
    for r in rows:
        k = households[r.case["scene"]] if key == "household" else str(r.case[key])
        groups[k].append(r)
    lines = [f"| {key} | right | accuracy | definite wrong |", "|---|---|---|---|"]
    for k in sorted(groups):
        g = groups[k]
        right = sum(r.right for r in g)
        wrong = sum(r.definite_wrong for r in g)
        lines.append(f"| {k} | {right} / {len(g)} | {right / len(g):.1%} | {wrong} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--half", choices=("tune", "test"), default="tune")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    path = TUNE if args.half == "tune" else TEST
    scenes, _ = load(path)
    households = {name: str(s["household"]) for name, s in scenes.items()}
    rows = score(RulesBackend(embeddings="off"), path)
    right = sum(r.right for r in rows)
    before = [r for r in rows if r.definite_wrong]
    after = [r for r in before if r.confidence >= CONFIRM_THRESHOLD]
    asked = sum(r.stored and r.confidence < CONFIRM_THRESHOLD for r in rows)
    lines = [
        f"answer corpus v2, {args.half} half ({path.name}), rules backend",
        "",
        f"right: {right} / {len(rows)} ({right / len(rows):.1%})",
        f"confirmation threshold: {CONFIRM_THRESHOLD}; answers confirmed: {asked}",
        f"definite wrong owners before confirmation: {len(before)} "
        f"({len(before) / len(rows):.1%}) at confidences "
        f"{[round(r.confidence, 3) for r in before]}",
        f"definite wrong owners after confirmation: {len(after)} ({len(after) / len(rows):.1%})",
        "",
    ]
    for key in ("kind", "lang", "household"):
        lines += table(rows, key, households) + [""]
    rel, ece = reliability(rows)
    lines += ["reliability of the stored answers' confidence:", ""] + rel
    lines += ["", f"ECE ({BINS} bins): {ece:.3f}", "", "misses:"]
    for r in rows:
        if not r.right:
            lines.append(
                f"- {r.case['id']} ({r.case['responder']}): {r.case['answer']!r} -> {r.owner} "
                f"{r.confidence:.2f} members={list(r.members)} suggest={r.suggest}; "
                f"expected {r.case['expected']} suggest={r.case.get('suggest')}"
            )
    emit(lines, args.out)


if __name__ == "__main__":
    main()

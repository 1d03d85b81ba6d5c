"""Answer corpora v2 and v3: accuracy per kind, language and household, calibration of the
confidence, and definite wrong owners before and after confirming.

Run:  python benchmarks/understanding_v2.py --corpus tuning --fit --figure F.png --out F.txt
          (both v2 halves, the tuning data: fits the calibration map and the threshold)
      python benchmarks/understanding_v2.py --corpus heldout --figure F.png --out F.txt
          (tests/data/answer_corpus_v3_test.yaml, the held-out file: scored once)
      --half tune|test scores one v2 half.

A case is right as tests/v2_scoring.py counts it. "Definite wrong" is an owner the backend would
store that is not the truth. Confirmation (``Interpretation.confirm``, below
``CONFIRM_THRESHOLD``) asks "So it's X's?" before storing: a person answers it truthfully, so
after confirmation a definite wrong owner is one stored at or above the threshold. Calibration:
the stored answers (owner not ``unknown``) in 10 equal-width confidence bins, each bin's mean
confidence against its share right (the reliability diagram as a table, and as a figure with
``--figure``) and the expected calibration error ECE = sum over bins of (bin size / n) x |share
right - mean confidence|, for the raw confidence and for the calibration map
(actowl.language.calibration).

``--fit`` (tuning data only) fits the map: scikit-learn's isotonic regression of "right" on the
raw confidence of the stored answers, increasing, clipped to [0, 1], each knot shrunk towards the
raw confidence by PRIOR pseudo-answers, written with the threshold
to src/actowl/language/calibration.json. The threshold is the smallest multiple of 0.05 that (a)
has no definite wrong owner of the tuning data at or above it and (b) keeps below it every
reading the rules mark as a guess: the one-name fallback (0.6), a name one edit off in its slot
(0.5), a hedged story part (0.73). ``CONFIRM_THRESHOLD`` (base.py) must equal it
(tests/test_language_v2.py).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

from _table import emit

from actowl.language import calibration
from actowl.language.base import CONFIRM_THRESHOLD
from actowl.language.rules import RulesBackend

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from v2_scoring import HELDOUT, TEST, TUNE, TUNING, Scored, load, score  # noqa: E402

BINS = 10
#: Readings the rules mark as guesses, kept below the threshold (see the module docstring).
GUESSES = (0.5, 0.6, 0.95 * 0.9 * 0.85)
#: Pseudo-answers at the raw confidence added to each knot of the map (see fit).
PRIOR = 20


def reliability(
    rows: list[Scored], conf_of=lambda r: r.confidence
) -> tuple[list[str], float, list[tuple[float, float, int]]]:
    """The reliability table of the stored answers, their ECE and the points of the diagram."""
    stored = [r for r in rows if r.stored]
    bins: dict[int, list[Scored]] = defaultdict(list)
    for r in stored:
        bins[min(int(conf_of(r) * BINS), BINS - 1)].append(r)
    lines = ["| confidence | answers | mean confidence | share right |", "|---|---|---|---|"]
    ece = 0.0
    points = []
    for b in sorted(bins):
        group = bins[b]
        conf = sum(conf_of(r) for r in group) / len(group)
        acc = sum(r.case["expected"] == r.owner for r in group) / len(group)
        ece += len(group) / max(len(stored), 1) * abs(acc - conf)
        points.append((conf, acc, len(group)))
        lines.append(
            f"| {b / BINS:.1f}-{(b + 1) / BINS:.1f} | {len(group)} | {conf:.3f} | {acc:.3f} |"
        )
    return lines, ece, points


def fit(rows: list[Scored]) -> dict[str, object]:
    """The isotonic map and the threshold from the tuning rows (see the module docstring)."""
    from sklearn.isotonic import IsotonicRegression

    stored = [r for r in rows if r.stored]
    x = [r.confidence for r in stored]
    y = [float(not r.definite_wrong) for r in stored]
    iso = IsotonicRegression(y_min=0.0, y_max=1.0, increasing=True, out_of_bounds="clip")
    iso.fit(x, y)
    # Shrink each knot towards the raw confidence with PRIOR pseudo-answers: the tuning answers
    # were read while the rules were written, so their share right is optimistic where few
    # answers back a knot.
    counts = [sum(1 for c in x if abs(c - a) < 1e-9 or (lo < c <= a)) for lo, a in
              zip([-1.0, *iso.X_thresholds_[:-1]], iso.X_thresholds_, strict=True)]  # fmt: skip
    knots = [
        [round(float(a), 4), round(float((n * b + PRIOR * a) / (n + PRIOR)), 4)]
        for a, b, n in zip(iso.X_thresholds_, iso.y_thresholds_, counts, strict=True)
    ]
    wrong = [r.confidence for r in rows if r.definite_wrong]
    # The smallest step of 0.05 above every guess and every definite wrong owner.
    threshold = next(
        t / 100
        for t in range(5, 101, 5)
        if t / 100 > max(GUESSES) and all(w < t / 100 for w in wrong)
    )
    return {
        "source": "benchmarks/understanding_v2.py --corpus tuning --fit",
        "fitted_on": [p.name for p in TUNING],
        "stored_answers": len(stored),
        "prior_answers": PRIOR,
        "threshold": threshold,
        "knots": knots,
    }


def figure(
    panels: list[tuple[str, list[tuple[float, float, int]]]], path: Path, title: str
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    ax.plot([0, 1], [0, 1], color="grey", lw=1, ls="--", label="perfect calibration")
    for (label, points), marker in zip(panels, ("o", "s"), strict=False):
        xs, ys, _ = zip(*points, strict=True) if points else ((), (), ())
        ax.plot(xs, ys, marker=marker, label=label)
        for px, py, n in points:
            ax.annotate(str(n), (px, py), textcoords="offset points", xytext=(4, -10), fontsize=7)
    ax.axvline(
        CONFIRM_THRESHOLD, color="red", lw=1, ls=":", label=f"confirm below {CONFIRM_THRESHOLD}"
    )
    ax.set(
        xlim=(0, 1.02),
        ylim=(0, 1.05),
        xlabel="confidence (bin mean)",
        ylabel="share right",
        title=title,
    )
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, metadata={"Software": None})
    plt.close(fig)


def table(rows: list[Scored], key: str, households: dict[str, str]) -> list[str]:
    groups: dict[str, list[Scored]] = defaultdict(list)
    for r in rows:
        k = households[r.case["scene"]] if key == "household" else str(r.case.get(key, "-"))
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
    parser.add_argument("--corpus", choices=("tuning", "heldout"), default=None)
    parser.add_argument("--half", choices=("tune", "test"), default=None)
    parser.add_argument("--fit", action="store_true", help="fit calibration.json (tuning only)")
    parser.add_argument("--figure", type=Path, default=None)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    if args.corpus and args.half:
        parser.error("--corpus and --half name the same thing: give one")
    if args.fit and args.corpus != "tuning":
        parser.error("--fit needs --corpus tuning (the map is fitted on the tuning data only)")
    if args.half:
        paths = [TUNE if args.half == "tune" else TEST]
        name = f"v2 {args.half} half (tuning data)"
    elif args.corpus == "heldout":
        paths, name = [HELDOUT], "held-out v3"
    else:
        paths, name = list(TUNING), "tuning data (both v2 halves)"
    households: dict[str, str] = {}
    rows: list[Scored] = []
    backend = RulesBackend(embeddings="off")
    for path in paths:
        scenes, _ = load(path)
        households.update({n: str(s.get("household", "-")) for n, s in scenes.items()})
        rows += score(backend, path)
    if args.fit:
        fitted = fit(rows)
        calibration.PATH.write_text(json.dumps(fitted, indent=1) + "\n", encoding="utf-8")
        calibration.table.cache_clear()
    right = sum(r.right for r in rows)
    before = [r for r in rows if r.definite_wrong]
    after = [r for r in before if r.confidence >= CONFIRM_THRESHOLD]
    asked = sum(r.stored and r.confidence < CONFIRM_THRESHOLD for r in rows)
    lines = [
        f"answer corpus: {name} ({', '.join(p.name for p in paths)}), rules backend",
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
    rel, ece, points = reliability(rows)
    cal, cal_ece, cal_points = reliability(rows, lambda r: calibration.calibrated(r.confidence))
    lines += ["reliability of the stored answers' raw confidence:", ""] + rel
    lines += ["", f"ECE ({BINS} bins), raw confidence: {ece:.3f}", ""]
    lines += ["reliability of the calibrated confidence (calibration.json):", ""] + cal
    lines += ["", f"ECE ({BINS} bins), calibrated: {cal_ece:.3f}"]
    lines += [f"calibration map fitted on {calibration.table()['fitted_on']}, "
              f"threshold {calibration.table()['threshold']}", "", "misses:"]  # fmt: skip
    if args.figure is not None:
        figure([("raw", points), ("calibrated", cal_points)], args.figure, f"reliability: {name}")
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

"""Write a benchmark run: results.json, results.csv, the figures and report.md.

- ``results.json``: the whole document (:func:`actowl.experiments.benchmark.run_benchmark`), compact;
- ``results.csv``: tidy, one row per scene × variant × trial with the scene's parameters and
  the trial's numbers;
- ``profiles.csv`` (with the profile households): one row per household × variant × arm ×
  trial;
- ``figures/questions-to-0.9.png``: questions to owner accuracy 0.9 per family and variant;
- ``figures/reliability.png``: reliability diagram of the best variant and the paper's;
- ``report.md``: the targets with their verdicts, the overall, per-family, per-size and
  per-scene tables, calibration, the profile households (with and without profiles), and
  the suite. A hand-written section between
  ``<!-- notes:begin -->`` and ``<!-- notes:end -->`` of an existing report.md is kept.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from actowl.experiments.benchmark import (
    PAPER,
    TARGET_ECE,
    TARGET_SAVING,
    TARGET_STOP_SCENES,
    VARIANTS,
)
from actowl.experiments.harness import strip_timing
from actowl.experiments.report import NOTES_BEGIN, NOTES_END, _dumps, _read_notes, header_lines
from actowl.files import open_replacing, save_figure, write_text

DPI = 100
CSV_FIELDS = (
    "scene",
    "family",
    "kind",
    "color",
    "color_strength",
    "inconsistency",
    "owners",
    "objects",
    "band",
    "variant",
    "trial",
    "seed",
    "questions_to_0.9",
    "questions_to_1.0",
    "questions",
    "ari_after_u",
    "stop_questions",
    "stop_accuracy",
)
PROFILE_CSV_FIELDS = (
    "scene",
    "family",
    "profiles",
    "arm",
    "owners",
    "objects",
    "variant",
    "trial",
    "seed",
    "questions_to_0.9",
    "questions_to_1.0",
    "questions",
    "ari_after_u",
    "subset_accuracy_after_u",
)
STYLE = {
    "paper": ("tab:gray", "o"),
    "exact-ig": ("tab:blue", "v"),
    "lookahead": ("tab:orange", "^"),
    "soft": ("tab:green", "s"),
    "elimination": ("tab:purple", "D"),
    "auto-weights": ("tab:brown", "P"),
    "combined": ("tab:red", "*"),
    "calibrated": ("tab:pink", "X"),
    "ig-elimination": ("tab:cyan", "h"),
    "recommended": ("tab:olive", "p"),
}


def _fmt(x: float | None, digits: int = 2) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def _pct(x: float | None) -> str:
    return "–" if x is None else f"{100 * x:+.1f} %"


def _cell(x: Any) -> Any:
    return "" if x is None else x


# -- files ----------------------------------------------------------------------------------
def write_csv(doc: Mapping[str, Any], path: Path, *, timing: bool = True) -> Path:
    """One row per scene × variant × trial (tidy); ``seconds`` last when timing is kept."""
    scenes = {s["key"]: s for s in doc["suite"]}
    fields = CSV_FIELDS + (("seconds",) if timing else ())
    with open_replacing(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(fields)
        for r in doc["runs"]:
            s = scenes[r["scene"]]
            m = r["metrics"]
            row = [
                r["scene"],
                s["family"],
                s["kind"],
                s["color"],
                s["color_strength"],
                s["inconsistency"],
                s["owners"],
                s["objects"],
                s["band"],
                r["variant"],
                r["trial"],
                r["seed"],
                _cell(m["q_0.9"]),
                _cell(m["q_1.0"]),
                m["questions"],
                m["ari_after_u"],
                _cell(m["stop_questions"]),
                _cell(m["stop_accuracy"]),
            ]
            if timing:
                row.append((r.get("timing") or {}).get("seconds", ""))
            w.writerow(row)
    return path


def write_profiles_csv(doc: Mapping[str, Any], path: Path) -> Path:
    """One row per profile household × variant × arm × trial (tidy)."""
    scenes = {s["key"]: s for s in doc["profile_suite"]}
    with open_replacing(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(PROFILE_CSV_FIELDS)
        for r in doc["profile_runs"]:
            s = scenes[r["scene"]]
            m = r["metrics"]
            w.writerow(
                [r["scene"], s["family"], s["profiles"], r["arm"], s["owners"], s["objects"],
                 r["variant"], r["trial"], r["seed"], _cell(m["q_0.9"]), _cell(m["q_1.0"]),
                 m["questions"], m["ari_after_u"], m["subset_after_u"]]
            )  # fmt: skip
    return path


# -- figures --------------------------------------------------------------------------------
def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def figure_questions(
    summary: Mapping[str, Any], variants: Sequence[str], path: Path
) -> Path | None:
    """Grouped bars: mean questions to owner accuracy 0.9 per family (and overall) per variant."""
    fams = list(summary["families"])
    if not fams:
        return None
    groups = [*fams, "all scenes"]
    tables = [summary["families"][f] for f in fams] + [summary["overall"]]
    shown = [v for v in variants if any(v in t for t in tables)]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.0, 3.8))
    width = 0.8 / max(len(shown), 1)
    for j, v in enumerate(shown):
        xs = [g + (j - (len(shown) - 1) / 2) * width for g in range(len(groups))]
        ys = [t[v]["qc_0.9"] if v in t and t[v]["qc_0.9"] is not None else 0.0 for t in tables]
        ax.bar(xs, ys, width, label=v, color=STYLE.get(v, ("black", "."))[0])
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([g.replace(" · ", "\n") for g in groups], fontsize=7)
    ax.set_ylabel("questions to owner accuracy 0.9")
    ax.set_title("Questions to owner accuracy 0.9 (mean over the family's scenes)", fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=7, ncol=min(len(shown), 4))
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        save_figure(fig, path, dpi=DPI)
    finally:
        plt.close(fig)
    return path


def figure_reliability(
    calibration: Mapping[str, Mapping[str, Any]], variants: Sequence[str], path: Path
) -> Path | None:
    """Reliability diagram (observed accuracy against mean top probability per bin)."""
    shown = [v for v in variants if v in calibration and calibration[v]["bins"]]
    if not shown:
        return None
    plt = _pyplot()
    fig, (ax, hist) = plt.subplots(
        2, 1, figsize=(5.0, 5.0), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    ax.plot([0, 1], [0, 1], color="black", linewidth=0.8, linestyle="--", label="calibrated")
    for j, v in enumerate(shown):
        bins = calibration[v]["bins"]
        color, marker = STYLE.get(v, ("black", "."))
        ece = calibration[v]["ece"]
        ax.plot(
            [b["confidence"] for b in bins],
            [b["accuracy"] for b in bins],
            marker=marker,
            color=color,
            label=f"{v} (ECE {_fmt(ece, 3)})",
        )
        width = 0.1 / len(shown)
        hist.bar(
            [(b["low"] + b["high"]) / 2 + (j - (len(shown) - 1) / 2) * width for b in bins],
            [b["count"] for b in bins],
            width,
            color=color,
        )
    ax.set_ylabel("observed accuracy")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Calibration of the remaining candidates' top owner", fontsize=10)
    hist.set_xlabel("probability of the most probable owner")
    hist.set_ylabel("beliefs")
    hist.set_yscale("log")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        save_figure(fig, path, dpi=DPI)
    finally:
        plt.close(fig)
    return path


def make_figures(doc: Mapping[str, Any], fig_dir: Path) -> dict[str, Path]:
    summary = doc["summary"]
    variants = doc["config"]["variants"]
    best = summary["best"]
    made = {
        "questions": figure_questions(summary, variants, fig_dir / "questions-to-0.9.png"),
        "reliability": figure_reliability(
            summary["calibration"],
            [v for v in (best, PAPER) if v is not None],
            fig_dir / "reliability.png",
        ),
    }
    return {k: p for k, p in made.items() if p is not None}


# -- report.md ------------------------------------------------------------------------------
def _verdict(met: bool | None) -> str:
    return "not measured" if met is None else "**met**" if met else "**not met**"


def _table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    return [
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
        *("| " + " | ".join(r) + " |" for r in rows),
    ]


def overall_table(summary: Mapping[str, Any], variants: Sequence[str]) -> list[str]:
    calib = summary["calibration"]
    rows = []
    for v in variants:
        g = summary["overall"].get(v)
        if g is None:
            continue
        name = f"**{v}**" if v == summary["best"] else v
        rows.append(
            [
                name,
                _fmt(g["qc_0.9"], 1),
                "–" if v == PAPER else _pct(g["saving_0.9"]),
                _fmt(g["qc_1.0"], 1),
                f"{g['never_0.9']} / {g['never_1.0']}",
                _fmt(g["ari_after_u"], 3),
                _fmt(g["stop_questions"], 1),
                _fmt(g["stop_accuracy"], 3),
                "–" if g["stop_ok_scenes"] is None else f"{100 * g['stop_ok_scenes']:.0f} %",
                _fmt(calib.get(v, {}).get("ece"), 3),
            ]
        )
    return _table(
        [
            "variant",
            "q → 0.9",
            "saving vs paper",
            "q → 1.0",
            "never 0.9 / 1.0",
            "ARI after U",
            "q at stop",
            "accuracy at stop",
            "scenes with stop accuracy ≥ 0.9",
            "ECE",
        ],
        rows,
    )


def effort_table(summary: Mapping[str, Any], variants: Sequence[str]) -> list[str]:
    """Effort per variant over every scene: person-seconds, kinds, the conformal stop."""
    rows = []
    for v in variants:
        g = summary["overall"].get(v)
        if g is None or g.get("seconds_0.9") is None:
            continue
        kinds = ", ".join(f"{k} {n:.1f}" for k, n in g.get("kinds", {}).items()) or "–"
        rows.append(
            [
                v,
                _fmt(g["qc_0.9"], 1),
                _fmt(g["seconds_0.9"], 1),
                kinds,
                _fmt(g["level_questions"], 1),
                _fmt(g["level_seconds"], 1),
                _fmt(g["level_accuracy"], 3),
                "–" if g.get("level_ok") is None else f"{100 * g['level_ok']:.0f} %",
                _fmt(g["level_set_accuracy"], 3),
                _fmt(g["level_jaccard"], 3),
                _fmt(g.get("coverage"), 3),
            ]
        )
    return _table(
        [
            "variant",
            "q → 0.9",
            "person-s → 0.9",
            "questions per trial by kind",
            "q at conformal stop",
            "person-s at stop",
            "accuracy at stop",
            "scenes with stop accuracy ≥ 0.95",
            "subset accuracy at stop",
            "Jaccard at stop",
            "coverage of the sets",
        ],
        rows,
    )


def group_table(
    groups: Mapping[str, Mapping[str, Mapping[str, Any]]],
    variants: Sequence[str],
    field: str,
    digits: int,
    *,
    saving: bool = False,
) -> list[str]:
    shown = [v for v in variants if any(v in t for t in groups.values())]
    rows = []
    for name, table in groups.items():
        cells = [name, str(next(iter(table.values()))["scenes"]) if table else "0"]
        for v in shown:
            g = table.get(v)
            if g is None:
                cells.append("–")
                continue
            text = _fmt(g[field], digits)
            if saving and v != PAPER and g.get("saving_0.9") is not None:
                text += f" ({_pct(g['saving_0.9'])})"
            cells.append(text)
        rows.append(cells)
    return _table(["group", "scenes", *shown], rows)


def scene_table(doc: Mapping[str, Any], variants: Sequence[str]) -> list[str]:
    per = doc["summary"]["scenes"]
    rows = []
    for s in doc["suite"]:
        row = per.get(s["key"])
        if not row:
            continue
        cells = [
            s["key"],
            s["kind"],
            f"{s['color']} ({s['color_strength']:g})",
            f"{s['inconsistency']:g}",
            str(s["owners"]),
            str(s["objects"]),
        ]
        for v in variants:
            r = row.get(v)
            if r is None:
                cells.append("–")
                continue
            never = f" [{r['never_0.9']}]" if r["never_0.9"] else ""
            cells.append(f"{_fmt(r['qc_0.9'], 1)}{never} / {_fmt(r['stop_accuracy'], 2)}")
        rows.append(cells)
    return _table(["scene", "kind", "colour", "inconsistency", "U", "N", *variants], rows)


def profile_table(profiles: Mapping[str, Any], variants: Sequence[str]) -> list[str]:
    """Per kind × variant: questions to 0.9, ARI and subset accuracy after U, without → with."""
    rows = []
    for kind, table in profiles.items():
        for v in variants:
            g = table.get(v)
            if g is None:
                continue
            a, b = g["without"], g["with"]
            se = "" if g["se_0.9"] is None else f", ±{g['se_0.9']:.2f} q"
            rows.append(
                [
                    kind,
                    v,
                    str(g["households"]),
                    f"{a['qc_0.9']:.2f} → {b['qc_0.9']:.2f} ({_pct(g['change_0.9'])}{se})",
                    f"{a['ari_after_u']:.3f} → {b['ari_after_u']:.3f}",
                    f"{a['subset_after_u']:.3f} → {b['subset_after_u']:.3f}",
                ]
            )
    return _table(
        [
            "household",
            "variant",
            "households",
            "q → 0.9 without → with (change)",
            "ARI after U",
            "subset accuracy after U",
        ],
        rows,
    )


def profile_suite_text(doc: Mapping[str, Any]) -> str:
    specs = doc["profile_suite"]
    if not specs:
        return "no profile household"
    s = specs[0]
    kinds = list(dict.fromkeys(x["profiles"] for x in specs))
    return (
        f"{len(specs)} households ({len(specs) // max(len(kinds), 1)} per kind: "
        f"{', '.join(kinds)}), {s['owners']} owners, {s['objects']} objects, colour "
        f"{s['color']} ({s['color_strength']:g}), inconsistency {s['inconsistency']:g}, a share "
        f"{s['profile_break']:g} of owned objects breaking the pattern; each run with and "
        f"without its profiles, {doc['config'].get('trials') or s['trials']} trial(s) each"
    )


def suite_text(doc: Mapping[str, Any]) -> list[str]:
    suite = doc["suite"]
    kinds = sorted({s["kind"] for s in suite})
    owners = [s["owners"] for s in suite]
    objects = [s["objects"] for s in suite]
    return [
        f"{len(suite)} generated scenes ({', '.join(kinds)}), {min(owners)}–{max(owners)} owners, "
        f"{min(objects)}–{max(objects)} objects, colour strength "
        + ", ".join(f"{c:g}" for c in sorted({s["color_strength"] for s in suite}, reverse=True))
        + ", inconsistency "
        + ", ".join(f"{c:g}" for c in sorted({s["inconsistency"] for s in suite}))
        + f"; {sum(s['trials'] for s in suite)} trials per variant in all."
    ]


def render_report(
    doc: Mapping[str, Any],
    figures: Mapping[str, Path],
    out_dir: Path,
    *,
    command: str,
    notes: str | None = None,
    files: Sequence[str] = (),
) -> str:
    cfg = doc["config"]
    summary = doc["summary"]
    variants = [v for v in cfg["variants"] if v in summary["overall"]]
    best = summary["best"]
    details = [
        "suite: " + suite_text(doc)[0],
        f"variants: {', '.join(cfg['variants'])}; master seed {cfg['seed']} (every variant "
        f"gets the same trial seeds); particles {cfg['particles']}; τ = {cfg['tau']:g}",
    ]
    if cfg.get("unavailable"):
        details.append(
            "not run (this engine lacks them): "
            + "; ".join(f"{v}: {why}" for v, why in cfg["unavailable"].items())
        )
    lines = header_lines("Benchmark: fewer questions than the paper?", command, details, doc)
    if not doc["complete"]:
        lines.append(
            f"- **incomplete run**: {doc['finished']} of {doc['expected']} tasks finished; the "
            "numbers below cover the scenes where the paper's variant finished"
        )
    if not doc["beliefs"]:
        lines.append(
            "- the engine did not record per-step beliefs: the stop and calibration columns are "
            "empty"
        )
    if files:
        lines.append("- files: " + ", ".join(f"[{f}]({f})" for f in files))
    lines += [
        "",
        "Every trial asks until no candidate is left; the simulated user answers from the "
        "ground truth. *q → 0.9* / *q → 1.0*: questions until owner accuracy (the fraction of "
        "all objects whose most probable owner is right) first reaches 0.9 / 1.0, mean over "
        "trials then over scenes; a trial that never gets there counts all its questions "
        "(*never* counts those trials). *saving vs paper*: mean over scenes of 1 − q / q_paper "
        "for q → 0.9. *ARI after U*: adjusted Rand index after as many questions as owners. "
        f"*q at stop*, *accuracy at stop*: where the confidence stop (τ = {cfg['tau']:g}: every "
        "remaining candidate's most probable owner has probability ≥ τ) ends the session. "
        "*ECE*: expected calibration error of the remaining candidates' most probable owner, "
        "over every step of every trial (10 equal-width bins).",
        "",
        "## Targets",
        "",
    ]
    crit = {
        "saving": f"best variant ≥ {100 * TARGET_SAVING:.0f} % fewer questions to accuracy 0.9 "
        "than the paper's (mean over the suite), never more on any family",
        "stop": f"with τ = {cfg['tau']:g} the best variant stops with accuracy ≥ 0.9 on ≥ "
        f"{100 * TARGET_STOP_SCENES:.0f} % of the scenes",
        "ece": f"ECE of the best variant ≤ {TARGET_ECE:g}",
    }
    lines.append(f"Best variant (largest mean saving to accuracy 0.9): **{best or '–'}**.")
    lines.append("")
    lines += _table(
        ["target", "verdict", "measured"],
        [[crit[t["target"]], _verdict(t["met"]), t["detail"]] for t in summary["targets"]],
    )
    lines += ["", "## Discussion", "", NOTES_BEGIN, notes or "_No notes yet._", NOTES_END, ""]
    lines += ["## All scenes", "", *overall_table(summary, variants), ""]
    if "questions" in figures:
        rel = Path(figures["questions"]).relative_to(out_dir).as_posix()
        lines += [f"![questions to owner accuracy 0.9 per family and variant]({rel})", ""]
    effort = effort_table(summary, variants)
    if len(effort) > 2:
        level = cfg.get("level", 0.9)
        lines += [
            "## Effort",
            "",
            f"Person-seconds from each kind's cost (docs/kinds.md); the conformal stop ends a "
            f"session when every candidate's owner set at level {level:g} is one owner; the "
            f"coverage is how often those sets hold the true owner of an object not yet "
            f"answered, over every step.",
            "",
            *effort,
            "",
            "Person-seconds to owner accuracy 0.9 per family:",
            "",
            *group_table(summary["families"], variants, "seconds_0.9", 1),
            "",
            "Questions at the conformal stop per family:",
            "",
            *group_table(summary["families"], variants, "level_questions", 1),
            "",
            "Accuracy at the conformal stop per family:",
            "",
            *group_table(summary["families"], variants, "level_accuracy", 3),
            "",
        ]
    lines += [
        "## Per family",
        "",
        "Questions to owner accuracy 0.9 (saving against the paper's in brackets):",
        "",
        *group_table(summary["families"], variants, "qc_0.9", 1, saving=True),
        "",
        "Questions to owner accuracy 1.0:",
        "",
        *group_table(summary["families"], variants, "qc_1.0", 1),
        "",
        "ARI after U questions:",
        "",
        *group_table(summary["families"], variants, "ari_after_u", 3),
        "",
        f"Accuracy at the stop (τ = {cfg['tau']:g}):",
        "",
        *group_table(summary["families"], variants, "stop_accuracy", 3),
        "",
        "Questions at the stop:",
        "",
        *group_table(summary["families"], variants, "stop_questions", 1),
        "",
        "## Per size band",
        "",
        "Questions to owner accuracy 0.9 (small ≤ 30 objects, medium 31–80, large > 80):",
        "",
        *group_table(summary["bands"], variants, "qc_0.9", 1, saving=True),
        "",
    ]
    if "profiles" in summary:
        lines += [
            "## Owner profiles",
            "",
            f"Households whose owners have profiles (docs/profiles.md): "
            f"{profile_suite_text(doc)}. *informative*: an owner's objects follow their own "
            "role; *uninformative*: any role of the household; *misleading*: the next "
            "owner's role. *without*: the same household with its profiles removed; the "
            "change is with / without − 1, ± the standard error of the paired per-trial "
            "difference. ARI and subset accuracy (the fraction of objects whose most probable "
            "owner set is exactly right) after U questions. These households do not enter the "
            "tables above.",
            "",
            *profile_table(summary["profiles"], variants),
            "",
        ]
    lines += [
        "## Calibration",
        "",
    ]
    if "reliability" in figures:
        rel = Path(figures["reliability"]).relative_to(out_dir).as_posix()
        lines += [f"![reliability diagram]({rel})", ""]
    calib = summary["calibration"]
    lines += _table(
        ["variant", "candidate beliefs", "ECE", "ECE over every object (answered included)"],
        [
            [
                v,
                str(int(sum(calib[v]["counts"]["count"]))),
                _fmt(calib[v]["ece"], 4),
                _fmt(calib[v].get("ece_all"), 4),
            ]
            for v in variants
            if v in calib
        ],
    )
    for v in dict.fromkeys(x for x in (best, PAPER) if x is not None):
        bins = calib.get(v, {}).get("bins") or []
        if not bins:
            continue
        lines += ["", f"Reliability of {v}:", ""]
        lines += _table(
            ["bin", "beliefs", "mean probability", "observed accuracy"],
            [
                [
                    f"[{b['low']:.1f}, {b['high']:.1f})",
                    str(b["count"]),
                    f"{b['confidence']:.3f}",
                    f"{b['accuracy']:.3f}",
                ]
                for b in bins
            ],
        )
    lines += [
        "",
        "## Per scene",
        "",
        "Each cell: questions to owner accuracy 0.9 [trials that never got there] / accuracy at "
        "the stop.",
        "",
        *scene_table(doc, variants),
        "",
        "## Variants",
        "",
        *_table(
            ["variant", "what changes", "LearnerConfig"],
            [
                [
                    v,
                    VARIANTS[v].description,
                    ", ".join(f"{k}={val!r}" for k, val in VARIANTS[v].config) or "defaults",
                ]
                for v in cfg["variants"]
                if v in VARIANTS
            ],
        ),
    ]
    timing = _timing(doc)
    if timing:
        lines += ["", "Mean wall time per trial:", ""]
        lines += _table(["variant", "s / trial"], [[v, f"{t:.2f}"] for v, t in timing.items()])
    return "\n".join(lines).rstrip() + "\n"


def _timing(doc: Mapping[str, Any]) -> dict[str, float]:
    out: dict[str, list[float]] = {}
    for r in doc["runs"]:
        t = r.get("timing")
        if t:
            out.setdefault(r["variant"], []).append(t["seconds"])
    return {v: sum(s) / len(s) for v, s in out.items()}


def write_outputs(
    doc: Mapping[str, Any],
    out_dir: Path,
    *,
    command: str,
    timing: bool = True,
    json: bool = True,
) -> dict[str, Path]:
    """Write results.json, results.csv, figures/ and report.md into ``out_dir``.

    ``timing=False`` leaves out every wall-clock field (the files are then identical for the
    same seed on any machine, backend and number of workers). ``json=False`` skips
    results.json (a few MB for the full suite), e.g. to re-render a committed report from a
    results document kept elsewhere.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = doc if timing else strip_timing(doc)
    written: dict[str, Path] = {}
    if json:
        written["json"] = write_text(out_dir / "results.json", _dumps(data))
    written["csv"] = write_csv(data, out_dir / "results.csv", timing=timing)
    if "profile_runs" in data:
        written["profiles-csv"] = write_profiles_csv(data, out_dir / "profiles.csv")
    figures = make_figures(data, out_dir / "figures")
    notes = _read_notes(out_dir / "report.md")
    names = [p.name for p in written.values()]
    report = render_report(data, figures, out_dir, command=command, notes=notes, files=names)
    written["report"] = write_text(out_dir / "report.md", report)
    written.update({f"figure-{k}": p for k, p in figures.items()})
    return written

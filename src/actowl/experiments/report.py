"""Write an experiment run: results.json, results.csv, the figures and report.md.

report.md holds the run's configuration and total time, the paper's qualitative claims with
the verdict this run gives each (computed from the numbers, with the criterion and the
evidence), and per experiment the figures, the learning-efficiency tables and the timings.
A hand-written section between ``<!-- notes:begin -->`` and ``<!-- notes:end -->`` in an
existing report.md is kept when the report is regenerated.
"""

from __future__ import annotations

import csv
import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from actowl.experiments.figures import LABELS, make_figures
from actowl.experiments.harness import (
    ABLATION_VARIANTS,
    COMPARISON,
    THRESHOLDS,
    strip_timing,
    threshold_label,
)
from actowl.files import open_replacing, write_text

NOTES_BEGIN = "<!-- notes:begin -->"
NOTES_END = "<!-- notes:end -->"
CSV_FIELDS = (
    "experiment",
    "scene",
    "method",
    "base_method",
    "ablation",
    "trial",
    "seed",
    "step",
    "asked",
    "ari",
    "accuracy",
    "object_id",
    "answer",
    "ig",
    "utility",
    "tied",
)
CSV_TIMING = ("select_seconds", "update_seconds")
#: Convergence: the first step from which ActOwL's mean ARI stays within this of its last value.
CONVERGENCE_TOLERANCE = 0.01


# -- files ----------------------------------------------------------------------------------
#: results.json larger than this is not written by the command (results.csv holds every step).
JSON_LIMIT = 2_000_000


def _dumps(data: Any) -> str:
    """Compact JSON (the full paper run is about 1.4 MB this way, 2.3 MB indented)."""
    return json.dumps(data, separators=(",", ":"), ensure_ascii=False) + "\n"


def write_json(doc: Mapping[str, Any], path: Path, *, timing: bool = True) -> Path:
    data = doc if timing else strip_timing(doc)
    return write_text(path, _dumps(data))


def write_csv(doc: Mapping[str, Any], path: Path, *, timing: bool = True) -> Path:
    """One row per experiment × trial × method × step."""
    fields = CSV_FIELDS + (CSV_TIMING if timing else ())
    with open_replacing(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(fields)
        for key, exp in doc["experiments"].items():
            for run in exp["runs"]:
                t = run.get("timing") or {}
                for j, s in enumerate(run["steps"]):
                    row = [
                        key,
                        exp["scene"],
                        run["variant"],
                        run["method"],
                        run["ablation"] or "",
                        run["trial"],
                        run["seed"],
                        s["step"],
                        s["asked"],
                        s["ari"],
                        s["accuracy"],
                        s["object_id"] or "",
                        s["answer"] or "",
                        "" if s["ig"] is None else s["ig"],
                        "" if s["utility"] is None else s["utility"],
                        "" if s["tied"] is None else s["tied"],
                    ]
                    if timing:
                        row += [t["select_seconds"][j], t["update_seconds"][j]]
                    w.writerow(row)
    return path


# -- claims ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class Claim:
    """One qualitative claim of the paper and what this run says about it."""

    experiment: str
    claim: str
    criterion: str
    verdict: str  # held | partly held | did not hold | not run
    evidence: str


def _curve(summary: Mapping[str, Any], variant: str, last: int, key: str = "ari") -> list[float]:
    """Mean per step 1..last, the final value carried forward after a method stops."""
    rows = {r["step"]: r[f"{key}_mean"] for r in summary[variant]}
    out, prev = [], rows.get(0, rows.get(-1, 0.0))
    for t in range(1, last + 1):
        prev = rows.get(t, prev)
        out.append(float(prev))
    return out


def _last_step(summary: Mapping[str, Any], variants: Sequence[str]) -> int:
    return max(max(r["step"] for r in summary[v]) for v in variants)


#: How the claims' "mean ARI over steps 1..T" chooses T (one T per experiment, so that a
#: method's mean ARI is the same number in every row of the experiment).
AUC_HORIZON = (
    "the longest run of any method of the experiment, the same in every row; a method that "
    "ran out of questions earlier keeps its last value"
)


def _horizon(summary: Mapping[str, Any]) -> int:
    """T of the claims' mean ARI: the last step of any variant of the experiment."""
    return _last_step(summary, list(summary))


def _auc(summary: Mapping[str, Any], variant: str, last: int) -> float:
    c = _curve(summary, variant, last)
    return sum(c) / len(c) if c else float("nan")


def convergence_step(summary: Mapping[str, Any], variant: str = "actowl") -> tuple[int, float]:
    """(first step from which the mean ARI stays within the tolerance of its last value, last)."""
    rows = [r for r in summary[variant] if r["step"] >= 0]
    final = rows[-1]["ari_mean"]
    step = rows[-1]["step"]
    for r in reversed(rows):
        if abs(r["ari_mean"] - final) > CONVERGENCE_TOLERANCE:
            break
        step = r["step"]
    return step, final


def _fmt(x: float | None, digits: int = 3) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def _verdict(goods: Sequence[bool]) -> str:
    if all(goods):
        return "held"
    if any(goods):
        return "partly held"
    return "did not hold"


def _q(exp: Mapping[str, Any], variant: str, th: str = "≥0.9") -> str:
    row = exp["efficiency"]["ari"][variant][th]
    never = f", {row['stay_never']} never" if row["stay_never"] else ""
    return f"{_fmt(row['stay_mean'], 1)}{never}"


def _auc_claim(
    key: str,
    exp: Mapping[str, Any],
    claim: str,
    better: str,
    worse: Sequence[str],
) -> Claim:
    summary = exp["summary"]
    need = [better, *worse]
    missing = [v for v in need if v not in summary]
    crit = (
        f"mean ARI over steps 1..T (T = {AUC_HORIZON}) of "
        f"{LABELS[better]} above that of {', '.join(LABELS[w] for w in worse)}"
    )
    if missing:
        return Claim(key, claim, crit, "not run", f"missing: {', '.join(missing)}")
    last = _horizon(summary)
    a = {v: _auc(summary, v, last) for v in need}
    goods = [a[better] > a[w] for w in worse]
    ev = "; ".join(f"{LABELS[v]} {a[v]:.3f}" for v in need) + f" (T = {last})"
    ev += "; questions to stay at ARI ≥ 0.9: " + ", ".join(
        f"{LABELS[v]} {_q(exp, v)}" for v in need
    )
    return Claim(key, claim, crit, _verdict(goods), ev)


def _every_step_claim(key: str, exp: Mapping[str, Any]) -> Claim:
    summary = exp["summary"]
    claim = "ActOwL has the highest ARI at every step"
    crit = "ActOwL's mean ARI ≥ every other method's at every step t ≥ 1"
    others = [v for v in COMPARISON if v != "actowl"]
    if any(v not in summary for v in COMPARISON):
        return Claim(key, claim, crit, "not run", "needs all five methods")
    last = _last_step(summary, COMPARISON)
    mine = _curve(summary, "actowl", last)
    curves = {v: _curve(summary, v, last) for v in others}
    wins = [all(mine[t] >= curves[v][t] - 1e-9 for v in others) for t in range(last)]
    lost = [t + 1 for t, ok in enumerate(wins) if not ok]
    ev = f"highest at {sum(wins)} of {last} steps"
    if lost:
        beaten = []
        for t in lost[:6]:
            top = max(others, key=lambda v: curves[v][t - 1])
            beaten.append(f"t={t}: {LABELS[top]} {curves[top][t - 1]:.3f} > {mine[t - 1]:.3f}")
        ev += "; not at " + "; ".join(beaten) + (" …" if len(lost) > 6 else "")
    verdict = "held" if not lost else ("partly held" if sum(wins) >= last / 2 else "did not hold")
    return Claim(key, claim, crit, verdict, ev)


def _convergence_claim(key: str, exp: Mapping[str, Any]) -> Claim:
    paper = exp["paper_convergence_step"]
    claim = f"the curves converge by step {paper}"
    crit = (
        f"first step from which ActOwL's mean ARI stays within {CONVERGENCE_TOLERANCE} of its "
        f"final value is ≤ {paper}"
    )
    if "actowl" not in exp["summary"]:
        return Claim(key, claim, crit, "not run", "needs actowl")
    step, final = convergence_step(exp["summary"])
    ev = f"ActOwL converges at step {step} to mean ARI {final:.3f}"
    return Claim(key, claim, crit, "held" if step <= paper else "did not hold", ev)


def _final_claim(key: str, exp: Mapping[str, Any], better: str, worse: str, claim: str) -> Claim:
    summary = exp["summary"]
    crit = (
        f"{LABELS[better]} above {LABELS[worse]} both in mean ARI over the steps and in the "
        f"final mean ARI (partly: one of the two)"
    )
    if better not in summary or worse not in summary:
        return Claim(key, claim, crit, "not run", f"needs {better} and {worse}")
    last = _horizon(summary)
    a_b, a_w = _auc(summary, better, last), _auc(summary, worse, last)
    f_b = _curve(summary, better, last)[-1]
    f_w = _curve(summary, worse, last)[-1]
    ev = (
        f"mean ARI over steps 1..{last}: {LABELS[better]} {a_b:.3f}, {LABELS[worse]} {a_w:.3f}; "
        f"final: {LABELS[better]} {f_b:.3f}, {LABELS[worse]} {f_w:.3f}; questions to stay at "
        f"ARI ≥ 0.9: {LABELS[better]} {_q(exp, better)}, {LABELS[worse]} {_q(exp, worse)}"
    )
    return Claim(key, claim, crit, _verdict([a_b > a_w, f_b > f_w]), ev)


def evaluate_claims(doc: Mapping[str, Any]) -> list[Claim]:
    """The paper's qualitative claims (docs/method.md) checked against this run's numbers."""
    exps = doc["experiments"]
    claims: list[Claim] = []
    if "exp1" in exps:
        e = exps["exp1"]
        claims += [
            _every_step_claim("exp1", e),
            _auc_claim("exp1", e, "No-LLM learns more slowly than ActOwL", "actowl", ["no-llm"]),
            _auc_claim("exp1", e, "LLM-only is limited (below ActOwL)", "actowl", ["llm-only"]),
            _auc_claim(
                "exp1",
                e,
                "colour-only is the best ablation, above ActOwL (colours are consistent)",
                "color-only",
                ["actowl", "position-only", "attribute-only"],
            ),
            _auc_claim(
                "exp1",
                e,
                "position-only and attribute-only are below ActOwL",
                "actowl",
                ["position-only", "attribute-only"],
            ),
            _convergence_claim("exp1", e),
        ]
    if "exp2" in exps:
        e = exps["exp2"]
        claims += [
            _final_claim(
                "exp2", e, "no-llm", "actowl", "No-LLM beats ActOwL (the owned Box is excluded)"
            ),
            _auc_claim("exp2", e, "ActOwL beats Random and IG-min", "actowl", ["random", "ig-min"]),
            _convergence_claim("exp2", e),
        ]
    if "exp3" in exps:
        e = exps["exp3"]
        claims += [
            _auc_claim(
                "exp3", e, "ActOwL slightly above IG-min and Random", "actowl", ["ig-min", "random"]
            ),
            _auc_claim(
                "exp3", e, "ActOwL above No-LLM and LLM-only", "actowl", ["no-llm", "llm-only"]
            ),
            _convergence_claim("exp3", e),
        ]
    return claims


# -- report.md ------------------------------------------------------------------------------
def _eff_cell(row: Mapping[str, Any], kind: str) -> str:
    mean, never = row[f"{kind}_mean"], row[f"{kind}_never"]
    return f"{_fmt(mean, 2)} ({never})"


def efficiency_table(exp: Mapping[str, Any], metric: str) -> list[str]:
    name = "ARI" if metric == "ari" else "accuracy"
    labels = [threshold_label(t) for t in THRESHOLDS]
    head = ["method"]
    for lab in labels:
        head += [f"{name} {lab}: first", f"{name} {lab}: stays"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for v, table in exp["efficiency"][metric].items():
        cells = [LABELS.get(v, v)]
        for lab in labels:
            cells += [_eff_cell(table[lab], "first"), _eff_cell(table[lab], "stay")]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _read_notes(path: Path) -> str | None:
    if not path.exists():
        return None
    m = re.search(
        re.escape(NOTES_BEGIN) + r"(.*?)" + re.escape(NOTES_END),
        path.read_text(encoding="utf-8"),
        re.S,
    )
    return m.group(1).strip("\n") if m else None


def _ms(x: float | None) -> str:
    return "–" if x is None else f"{1000 * x:.2f}"


def header_lines(
    title: str, command: str, details: Sequence[str], doc: Mapping[str, Any]
) -> list[str]:
    """The head of a run's report: title, the command that regenerates it, what was run
    (``details``, one bullet each), the versions and how long it took (wall and CPU time).

    Shared by the reproduction's report and the benchmark's.
    """
    lines = [f"# {title}", "", "Regenerate this report (and every file beside it) with:", ""]
    lines += ["```", command, "```", ""]
    lines += [f"- {d}" for d in details]
    lines.append("- versions: " + ", ".join(f"{k} {v}" for k, v in doc["versions"].items()))
    ex = doc.get("execution")
    if ex is None:
        lines.append("- wall time: not recorded (`--no-timing`)")
        return lines
    cpu = ex.get("cpu_seconds")
    cpu_text = "" if cpu is None else f", {cpu:.1f} CPU-s"
    lines.append(
        f"- wall time: **{ex['total_seconds']:.1f} s**{cpu_text} for {ex['tasks']} tasks "
        f"(backend {ex['backend']}, {ex['workers']} worker(s), {ex['processor_count']} CPU(s))"
    )
    return lines


def render_report(
    doc: Mapping[str, Any],
    figures: Mapping[str, Mapping[str, Path]],
    out_dir: Path,
    *,
    command: str,
    notes: str | None = None,
    files: Sequence[str] = (),
) -> str:
    cfg = doc["config"]
    lines = header_lines(
        "Reproduction of the paper's experiments",
        command,
        [
            f"experiments: {', '.join(cfg['experiments'])}; trials: "
            + ", ".join(f"{k} {n}" for k, n in cfg["trials"].items())
            + f"; master seed {cfg['seed']} (every method gets the same trial seeds); particles "
            f"{cfg['particles']}; max questions "
            f"{cfg['max_questions'] or 'none (until no candidate is left)'}",
            f"methods: {', '.join(cfg['methods'])}",
        ],
        doc,
    )
    if not doc["complete"]:
        fin = sum(e["finished"] for e in doc["experiments"].values())
        exp_total = sum(e["expected"] for e in doc["experiments"].values())
        lines.append(
            f"- **incomplete run**: interrupted after {fin} of {exp_total} trials; the numbers "
            "below cover the finished trials only"
        )
    if files:
        lines.append("- files: " + ", ".join(f"[{f}]({f})" for f in files))
    lines += [
        "",
        "Steps: −1 after exploration only, 0 after the shared/owned pre-classification, t after "
        "t questions. ARI is the adjusted Rand index of the concepts of the particle whose assignment has the highest joint probability "
        "against the true owners (each owner one label, shared one label); accuracy is the "
        "fraction of objects whose most probable owner is right. IG is the exact information "
        "gain (nats) of the object that was asked.",
        "",
        "## The paper's claims",
        "",
        "| experiment | claim | verdict | criterion | evidence |",
        "|---|---|---|---|---|",
    ]
    for c in evaluate_claims(doc):
        lines.append(
            f"| {c.experiment} | {c.claim} | **{c.verdict}** | {c.criterion} | {c.evidence} |"
        )
    lines += ["", "## Discussion", "", NOTES_BEGIN, notes or "_No notes yet._", NOTES_END, ""]
    for key, exp in doc["experiments"].items():
        lines += [f"## {exp['title']}", ""]
        lines.append(
            f"Scene `{exp['scene']}` ({exp['owners']} owners, {exp['objects']} objects), "
            f"{exp['trials']} trials; {exp['finished']} of {exp['expected']} method × trial runs "
            "finished."
        )
        lines.append("")
        for kind, caption in (
            ("ari", "ARI per step, mean ± std over trials"),
            ("ablation", "ablations: ARI per step"),
            ("ig", "exact IG of the asked object per step"),
            ("accuracy", "owner accuracy per step"),
        ):
            p = figures.get(key, {}).get(kind)
            if p is not None:
                rel = Path(p).relative_to(out_dir).as_posix()
                lines += [f"![{exp['title']}: {caption}]({rel})", ""]
        lines += [
            "Learning efficiency: questions needed, mean over the trials that get there (in "
            "brackets: trials that never do). *first*: the first step at or above the "
            "threshold; *stays*: the first step from which it stays at or above it.",
            "",
            *efficiency_table(exp, "ari"),
            "",
            *efficiency_table(exp, "accuracy"),
            "",
        ]
        summary = exp["summary"]
        if summary:
            lines += [
                "Mean ARI by step:",
                "",
                "| step | " + " | ".join(LABELS.get(v, v) for v in summary) + " |",
                "|---|" + "---|" * len(summary),
            ]
            longest = max(len(rows) for rows in summary.values())
            for j in range(longest):
                cells = []
                step = None
                for rows in summary.values():
                    r = rows[min(j, len(rows) - 1)]
                    step = j - 1
                    cells.append(_fmt(r["ari_mean"]) if j < len(rows) else "")
                lines.append(f"| {step} | " + " | ".join(cells) + " |")
            lines.append("")
        if exp.get("timing"):
            lines += [
                "Time per question (median over all questions of all trials):",
                "",
                "| method | select (ms) | update (ms) | trial (s) |",
                "|---|---|---|---|",
            ]
            for v, t in exp["timing"].items():
                trial = (
                    "–" if t["trial_median_seconds"] is None else f"{t['trial_median_seconds']:.2f}"
                )
                lines.append(
                    f"| {LABELS.get(v, v)} | {_ms(t['select_median_seconds'])} | "
                    f"{_ms(t['update_median_seconds'])} | {trial} |"
                )
            lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def write_outputs(
    doc: Mapping[str, Any],
    out_dir: Path,
    *,
    command: str,
    timing: bool = True,
    json_limit: int | None = None,
) -> dict[str, Path]:
    """Write results.json, results.csv, the figures and report.md into ``out_dir``.

    Parameters
    ----------
    timing : bool
        False leaves every wall-clock field out (the files are then identical for the same
        seed on any machine, backend and number of workers).
    json_limit : int, optional
        Skip results.json when it would be larger than this many bytes (the CSV holds every
        step anyway).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = doc if timing else strip_timing(doc)
    written: dict[str, Path] = {}
    text = _dumps(data)
    if json_limit is None or len(text.encode()) <= json_limit:
        written["json"] = write_text(out_dir / "results.json", text)
    elif (out_dir / "results.json").exists():
        (out_dir / "results.json").unlink()
    written["csv"] = write_csv(data, out_dir / "results.csv", timing=timing)
    figures = make_figures(data, out_dir / "figures")
    notes = _read_notes(out_dir / "report.md")
    names = [p.name for p in written.values()]
    report = render_report(data, figures, out_dir, command=command, notes=notes, files=names)
    written["report"] = write_text(out_dir / "report.md", report)
    return written


__all__ = [
    "ABLATION_VARIANTS",
    "Claim",
    "evaluate_claims",
    "render_report",
    "write_csv",
    "write_json",
    "write_outputs",
]

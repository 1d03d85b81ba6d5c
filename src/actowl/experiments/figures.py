"""The paper's figures, rebuilt from a results document (matplotlib, Agg, small PNGs).

Per experiment:

- ``<exp>-ari.png``: ARI per step, mean and a ± std band over trials (clipped to the range
  of the quantity: no band above ARI 1), for every compared method (the
  paper's main figure of each experiment);
- ``<exp>-ig.png``: exact IG (nats) of the object each method chose, mean ± std per step;
- ``<exp>-accuracy.png``: owner accuracy per step;
- ``<exp>-ablation.png``: ARI of ActOwL and its three ablations (the paper shows it for Exp 1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from actowl.experiments.harness import ABLATION_VARIANTS, COMPARISON
from actowl.files import save_figure

DPI = 100
#: The adjusted Rand index lies in [−0.5, 1] for any two labelings.
ARI_BOUNDS = (-0.5, 1.0)
LABELS = {
    "actowl": "ActOwL",
    "ig-min": "IG-min",
    "random": "Random",
    "no-llm": "No-LLM",
    "llm-only": "LLM-only",
    "color-only": "colour-only",
    "position-only": "position-only",
    "attribute-only": "attribute-only",
}
STYLE = {
    "actowl": ("tab:red", "o"),
    "ig-min": ("tab:blue", "v"),
    "random": ("tab:gray", "s"),
    "no-llm": ("tab:green", "^"),
    "llm-only": ("tab:purple", "D"),
    "color-only": ("tab:orange", "P"),
    "position-only": ("tab:cyan", "X"),
    "attribute-only": ("tab:brown", "*"),
}


#: The x-axis label for curves that start at step −1 and for curves of questions only.
STEP_LABEL = "step (−1: exploration only, 0: after pre-classification, t: t questions)"
QUESTION_LABEL = "questions asked"


def band(mean: float, std: float | None, bounds: tuple[float, float] | None) -> tuple[float, float]:
    """mean ± std, clipped to the quantity's range (ARI ≤ 1, accuracy in [0, 1])."""
    lo, hi = mean - (std or 0.0), mean + (std or 0.0)
    if bounds is not None:
        lo, hi = max(lo, bounds[0]), min(hi, bounds[1])
    return lo, hi


def figure(
    summary: Mapping[str, Sequence[Mapping[str, Any]]],
    variants: Sequence[str],
    key: str,
    ylabel: str,
    title: str,
    *,
    min_step: int = -1,
    ylim: tuple[float, float] | None = None,
    bounds: tuple[float, float] | None = None,
) -> Any:
    """One figure: a line per variant at the integer steps, mean ± std as a shaded band
    clipped to ``bounds`` (no band reaches beyond what the quantity can be). None when no
    variant is in ``summary``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown = [v for v in variants if v in summary]
    if not shown:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for v in shown:
        rows = [r for r in summary[v] if r["step"] >= min_step and r[f"{key}_mean"] is not None]
        if not rows:
            continue
        xs = [r["step"] for r in rows]
        means = [r[f"{key}_mean"] for r in rows]
        lows, highs = zip(*(band(r[f"{key}_mean"], r[f"{key}_std"], bounds) for r in rows))
        color, marker = STYLE.get(v, ("black", "."))
        ax.fill_between(xs, lows, highs, color=color, alpha=0.12, linewidth=0)
        ax.plot(xs, means, label=LABELS.get(v, v), color=color, marker=marker, markersize=3.5,
                linewidth=1.2)  # fmt: skip
    ax.set_xlabel(STEP_LABEL if min_step < 1 else QUESTION_LABEL)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    return fig


def _plot(
    summary: Mapping[str, Sequence[Mapping[str, Any]]],
    variants: Sequence[str],
    key: str,
    ylabel: str,
    title: str,
    path: Path,
    **options: Any,
) -> Path | None:
    import matplotlib.pyplot as plt

    fig = figure(summary, variants, key, ylabel, title, **options)
    if fig is None:
        return None
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        save_figure(fig, path, dpi=DPI)
    finally:
        plt.close(fig)
    return path


def make_figures(doc: Mapping[str, Any], out_dir: Path) -> dict[str, dict[str, Path]]:
    """Write every figure of every experiment in ``doc``; return {exp: {kind: path}}."""
    out: dict[str, dict[str, Path]] = {}
    for key, exp in doc["experiments"].items():
        summary = exp["summary"]
        n = exp["trials"]
        figs: dict[str, Path] = {}
        made = {
            "ari": _plot(
                summary,
                COMPARISON,
                "ari",
                "ARI (mean ± std)",
                f"{exp['title']} — ARI, {n} trials",
                out_dir / f"{key}-ari.png",
                ylim=(-0.1, 1.05),
                bounds=ARI_BOUNDS,
            ),
            "ig": _plot(
                summary,
                [v for v in COMPARISON if v != "llm-only"],
                "ig",
                "exact IG of the chosen object (nats)",
                f"{exp['title']} — IG of the asked object",
                out_dir / f"{key}-ig.png",
                min_step=1,
                bounds=(0.0, float("inf")),
            ),
            "accuracy": _plot(
                summary,
                COMPARISON,
                "accuracy",
                "owner accuracy (mean ± std)",
                f"{exp['title']} — owner accuracy",
                out_dir / f"{key}-accuracy.png",
                ylim=(-0.05, 1.05),
                bounds=(0.0, 1.0),
            ),
            "ablation": None
            if not any(v in summary for v in ABLATION_VARIANTS[1:])
            else _plot(
                summary,
                ABLATION_VARIANTS,
                "ari",
                "ARI (mean ± std)",
                f"{exp['title']} — ablations",
                out_dir / f"{key}-ablation.png",
                ylim=(-0.1, 1.05),
                bounds=ARI_BOUNDS,
            ),
        }
        figs = {k: p for k, p in made.items() if p is not None}
        out[key] = figs
    return out

"""The paper's figures, rebuilt from a results document (matplotlib, Agg, small PNGs).

Per experiment:

- ``<exp>-ari.png``: ARI per step, mean ± std over trials, for every compared method (the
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

DPI = 100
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


def _plot(
    summary: Mapping[str, Sequence[Mapping[str, Any]]],
    variants: Sequence[str],
    key: str,
    ylabel: str,
    title: str,
    path: Path,
    *,
    min_step: int = -1,
    ylim: tuple[float, float] | None = None,
) -> Path | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown = [v for v in variants if v in summary]
    if not shown:
        return None
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    width = 0.3
    for j, v in enumerate(shown):
        rows = [r for r in summary[v] if r["step"] >= min_step and r[f"{key}_mean"] is not None]
        if not rows:
            continue
        dx = (j - (len(shown) - 1) / 2) * width / max(len(shown) - 1, 1)
        xs = [r["step"] + dx for r in rows]
        color, marker = STYLE.get(v, ("black", "."))
        ax.errorbar(
            xs,
            [r[f"{key}_mean"] for r in rows],
            yerr=[r[f"{key}_std"] or 0.0 for r in rows],
            label=LABELS.get(v, v),
            color=color,
            marker=marker,
            markersize=3.5,
            linewidth=1.2,
            elinewidth=0.7,
            capsize=1.5,
        )
    ax.set_xlabel("step (−1: exploration only, 0: after pre-classification, t: t questions)")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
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
            ),
            "ig": _plot(
                summary,
                [v for v in COMPARISON if v != "llm-only"],
                "ig",
                "exact IG of the chosen object (nats)",
                f"{exp['title']} — IG of the asked object",
                out_dir / f"{key}-ig.png",
                min_step=1,
            ),
            "accuracy": _plot(
                summary,
                COMPARISON,
                "accuracy",
                "owner accuracy (mean ± std)",
                f"{exp['title']} — owner accuracy",
                out_dir / f"{key}-accuracy.png",
                ylim=(-0.05, 1.05),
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
            ),
        }
        figs = {k: p for k, p in made.items() if p is not None}
        out[key] = figs
    return out

"""The ownership map as an image (``actowl plot``): areas, furniture, and the objects as markers
coloured by their most probable owner, with opacity by confidence. The page served by
``actowl serve`` draws the same map in SVG with the same colours (:func:`owner_colors`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from actowl.scenes.scene import SHARED, Scene

#: Owner colours, in owner order (colour-blind-safe Okabe-Ito palette, then tab10 tones).
PALETTE = (
    "#e69f00", "#56b4e9", "#009e73", "#cc79a7", "#0072b2", "#d55e00", "#f0e442",
    "#8c564b", "#17becf", "#bcbd22", "#7f7f7f", "#9467bd",
)  # fmt: skip
#: Colour of ``shared``.
SHARED_COLOR = "#555555"
#: Lowest marker opacity (confidence 0 would make a marker invisible).
MIN_ALPHA = 0.15


def owner_colors(scene: Scene) -> dict[str, str]:
    """Owner (and ``shared``) → hex colour."""
    colors = {o: PALETTE[i % len(PALETTE)] for i, o in enumerate(scene.owners)}
    colors[SHARED] = SHARED_COLOR
    return colors


def probabilities(belief: Any) -> dict[str, float]:
    """A belief's label probabilities (a Belief, or already a mapping)."""
    return dict(getattr(belief, "probabilities", belief))


def marker_style(belief: Any, colors: Mapping[str, str]) -> tuple[str, str, float]:
    """(most probable label, its colour, opacity) of one object's marker."""
    probs = probabilities(belief)
    owner = max(probs, key=lambda k: probs[k])
    conf = float(probs[owner])
    return owner, colors.get(owner, SHARED_COLOR), MIN_ALPHA + (1.0 - MIN_ALPHA) * conf


def plot_map(
    scene: Scene,
    beliefs: Mapping[str, Any],
    path: str | Path,
    *,
    highlight: str | None = None,
    title: str | None = None,
) -> Path:
    """Draw the map and save it (format from the file suffix: png, pdf, svg).

    Parameters
    ----------
    scene : Scene
    beliefs : mapping of object id -> Belief or {label: probability}
    path : path of the image
    highlight : object id to ring, optional
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    colors = owner_colors(scene)
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=150)
    for area in scene.areas:
        xmin, ymin, xmax, ymax = area.box
        ax.add_patch(
            Rectangle(
                (xmin, ymin), xmax - xmin, ymax - ymin, facecolor="#f4f1ea", edgecolor="#999999"
            )
        )
        ax.text(
            xmin + 0.15, ymax - 0.15, area.name.replace("_", " "), va="top", fontsize=8,
            color="#666666",
        )  # fmt: skip
    for item in scene.furniture:
        ax.plot(item.x, item.y, marker="s", color="#b9a88c", markersize=9, zorder=2)
        ax.annotate(item.name, (item.x, item.y), xytext=(0, -10), textcoords="offset points",
                    ha="center", va="top", fontsize=6, color="#8a7a60")  # fmt: skip
    for obj in scene.objects:
        _, color, alpha = marker_style(beliefs[obj.id], colors)
        ax.scatter(obj.x, obj.y, s=90, color=color, alpha=alpha, edgecolors="black",
                   linewidths=0.6, zorder=3)  # fmt: skip
        ax.annotate(obj.id, (obj.x, obj.y), xytext=(6, 4), textcoords="offset points",
                    fontsize=6.5, zorder=4)  # fmt: skip
        if obj.id == highlight:
            ax.scatter(obj.x, obj.y, s=380, facecolors="none", edgecolors="red", linewidths=2,
                       zorder=5)  # fmt: skip
    handles = [
        Line2D([], [], marker="o", linestyle="", color=c, markeredgecolor="black", label=o)
        for o, c in colors.items()
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
              title="most probable owner\n(opacity = confidence)", title_fontsize=7)  # fmt: skip
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.margins(0.05)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or scene.name)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out

"""The ownership map as an image (``actowl plot``): areas, furniture, and the objects as markers
coloured by their most probable owner, with opacity by confidence. The page served by
``actowl serve`` draws the same map in SVG with the same colours (:func:`owner_colors`), the
same label places (:func:`label_layout`) and, for its first paint, the SVG of :func:`map_svg`.

Labels are placed so that none overlaps another label or a marker and none leaves the map
(:func:`place_labels`: the first free place among positions around the point, at growing
distance).
"""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence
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


#: Label font size in map units (metres), as the page's CSS draws them.
LABEL_SIZE = 0.22
#: Width of one character relative to the font size (a sans-serif font's average, generous).
CHAR_WIDTH = 0.6
#: Marker radius (metres) on the page; labels keep clear of every marker.
MARKER_RADIUS = 0.2
#: Margin around the scene's extent (metres).
MAP_PAD = 0.6

Box = tuple[float, float, float, float]  # x0, y0, x1, y1 with y up


def map_bounds(scene: Scene) -> Box:
    """The map's extent: areas, furniture and objects, with :data:`MAP_PAD` around."""
    xs: list[float] = []
    ys: list[float] = []
    for a in scene.areas:
        xs += [a.box[0], a.box[2]]
        ys += [a.box[1], a.box[3]]
    for f in scene.furniture:
        xs.append(f.x)
        ys.append(f.y)
    for o in scene.objects:
        xs.append(o.x)
        ys.append(o.y)
    return (min(xs) - MAP_PAD, min(ys) - MAP_PAD, max(xs) + MAP_PAD, max(ys) + MAP_PAD)


def _overlap(a: Box, b: Box) -> float:
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0.0


def place_labels(
    points: Sequence[tuple[str, float, float, str]],
    bounds: Box,
    *,
    size: float = LABEL_SIZE,
    char_width: float = CHAR_WIDTH,
    radius: float = MARKER_RADIUS,
    obstacles: Sequence[Box] = (),
) -> dict[str, Box]:
    """A box for every label, none overlapping another, a marker or ``obstacles`` when a free
    place exists, and every box inside ``bounds``.

    Parameters
    ----------
    points : sequence of (key, x, y, text)
        What to label and where (map units, y up); placed in this order.
    bounds : (x0, y0, x1, y1)
    size : float
        Font size (map units); a label is ``size`` high and ``len(text) * char_width * size``
        wide.

    Returns
    -------
    dict of key -> (x0, y0, x1, y1)
        The label's box; text drawn from its left end on its bottom line.
    """
    markers = [(x - radius, y - radius, x + radius, y + radius) for _, x, y, _ in points]
    placed: list[Box] = list(obstacles)
    out: dict[str, Box] = {}
    gap = radius + 0.05
    for key, x, y, text in points:
        w, h = len(text) * char_width * size, size
        best: tuple[float, Box] | None = None
        for ring in (1.0, 1.8, 2.8, 4.0):
            d = gap * ring
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, 1), (1, -1), (-1, -1)):
                cx = x + dx * d + (w / 2 if dx > 0 else -w / 2 if dx < 0 else 0.0)
                cy = y + dy * d + (h / 2 if dy > 0 else -h / 2 if dy < 0 else 0.0)
                x0 = min(max(cx - w / 2, bounds[0]), bounds[2] - w)
                y0 = min(max(cy - h / 2, bounds[1]), bounds[3] - h)
                box = (x0, y0, x0 + w, y0 + h)
                cost = sum(_overlap(box, b) for b in placed) + sum(
                    _overlap(box, m) for m in markers
                )
                if best is None or cost < best[0] - 1e-12:
                    best = (cost, box)
                if cost == 0.0:
                    break
            if best is not None and best[0] == 0.0:
                break
        assert best is not None
        out[key] = best[1]
        placed.append(best[1])
    return out


def label_layout(scene: Scene, size: float = LABEL_SIZE) -> dict[str, dict[str, Box]]:
    """Label boxes of the map: ``{"areas": ..., "objects": ..., "furniture": ...}``.

    Area names sit in their area's top-left corner; object labels are placed first (they
    matter most), then furniture labels, each clear of the others and of every marker.
    """
    bounds = map_bounds(scene)
    areas: dict[str, Box] = {}
    for a in scene.areas:
        text = a.name.replace("_", " ")
        w = len(text) * CHAR_WIDTH * size * 1.45
        x0, y1 = a.box[0] + 0.12, a.box[3] - 0.1
        areas[a.name] = (x0, y1 - size * 1.45, x0 + w, y1)
    furniture_marks = [(f.x - 0.15, f.y - 0.15, f.x + 0.15, f.y + 0.15) for f in scene.furniture]
    objects = place_labels(
        [(o.id, o.x, o.y, o.id) for o in scene.objects],
        bounds,
        size=size,
        obstacles=[*areas.values(), *furniture_marks],
    )
    markers = [
        (o.x - MARKER_RADIUS, o.y - MARKER_RADIUS, o.x + MARKER_RADIUS, o.y + MARKER_RADIUS)
        for o in scene.objects
    ]
    furniture = place_labels(
        [(f.name, f.x, f.y, f.name) for f in scene.furniture],
        bounds,
        size=size,
        radius=0.15,
        obstacles=[*areas.values(), *objects.values(), *markers],
    )
    return {"areas": areas, "objects": objects, "furniture": furniture}


def map_svg(
    scene: Scene,
    beliefs: Mapping[str, Any],
    *,
    question: str | None = None,
    layout: Mapping[str, Mapping[str, Box]] | None = None,
) -> str:
    """The page's map as SVG markup (the same elements, ids and classes ``app.js`` draws), so
    that the page's first paint shows it before any script has run."""
    colors = owner_colors(scene)
    lay = layout or label_layout(scene)
    x0, y0, x1, y1 = map_bounds(scene)

    def X(x: float) -> str:
        return f"{x - x0:.3f}"

    def Y(y: float) -> str:
        return f"{y1 - y:.3f}"

    esc = html.escape
    parts = [
        f'<svg id="map" role="img" aria-label="map of the objects, coloured by their most '
        f'probable owner" viewBox="0 0 {x1 - x0:.3f} {y1 - y0:.3f}" '
        f'xmlns="http://www.w3.org/2000/svg">'
    ]
    for a in scene.areas:
        bx0, by0, bx1, by1 = a.box
        parts.append(f'<rect class="area" x="{X(bx0)}" y="{Y(by1)}" width="{bx1 - bx0:.3f}" '
                     f'height="{by1 - by0:.3f}"></rect>')  # fmt: skip
        lb = lay["areas"][a.name]
        parts.append(f'<text class="area-label" x="{X(lb[0])}" y="{Y(lb[1])}">'
                     f"{esc(a.name.replace('_', ' '))}</text>")  # fmt: skip
    for f in scene.furniture:
        parts.append(f'<rect class="furniture" x="{X(f.x - 0.15)}" y="{Y(f.y + 0.15)}" '
                     'width="0.3" height="0.3"></rect>')  # fmt: skip
        lb = lay["furniture"][f.name]
        parts.append(f'<text class="furniture-label" x="{X(lb[0])}" y="{Y(lb[1])}">'
                     f"{esc(f.name)}</text>")  # fmt: skip
    for o in scene.objects:
        owner, color, alpha = marker_style(beliefs[o.id], colors)
        probs = probabilities(beliefs[o.id])
        title = ", ".join(f"{k} {v:.2f}" for k, v in probs.items())
        what = f"{o.class_}{', ' + o.color if o.color else ''}"
        parts.append(
            f'<circle id="marker-{esc(o.id)}" class="marker" cx="{X(o.x)}" cy="{Y(o.y)}" '
            f'r="{MARKER_RADIUS}" fill="{color}" fill-opacity="{alpha:.3f}" '
            f'data-object="{esc(o.id)}" data-owner="{esc(owner)}" '
            f'data-confidence="{probs[owner]:.3f}"><title>{esc(o.id)} ({esc(what)}): '
            f"{esc(title)}</title></circle>"
        )
        lb = lay["objects"][o.id]
        parts.append(f'<text class="marker-label" x="{X(lb[0])}" y="{Y(lb[1])}">'
                     f"{esc(o.id)}</text>")  # fmt: skip
        if o.id == question:
            parts.append(f'<circle class="ring question" cx="{X(o.x)}" cy="{Y(o.y)}" '
                         'r="0.35"></circle>')  # fmt: skip
    parts.append("</svg>")
    return "".join(parts)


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
    import matplotlib.pyplot as plt

    from actowl.files import save_figure

    fig = map_figure(scene, beliefs, highlight=highlight, title=title)
    try:  # written beside the target and renamed over it when whole: a failure leaves it
        return save_figure(fig, path)
    finally:
        plt.close(fig)


def map_figure(
    scene: Scene,
    beliefs: Mapping[str, Any],
    *,
    highlight: str | None = None,
    title: str | None = None,
) -> Any:
    """The map as a matplotlib figure; every label is a text with a ``gid`` of the form
    ``object-label:<id>``, ``furniture-label:<name>`` or ``area-label:<name>``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    colors = owner_colors(scene)
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=150)
    bx0, by0, bx1, by1 = map_bounds(scene)
    ax.set_xlim(bx0, bx1)
    ax.set_ylim(by0, by1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or scene.name)
    handles = [
        Line2D([], [], marker="o", linestyle="", color=c, markeredgecolor="black", label=o)
        for o, c in colors.items()
    ]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
              title="most probable owner\n(opacity = confidence)", title_fontsize=7)  # fmt: skip
    fig.tight_layout()
    # font size in points for labels LABEL_SIZE metres high, at the drawn scale
    extent = ax.get_window_extent()
    scale = min(extent.width / (bx1 - bx0), extent.height / (by1 - by0)) * 72.0 / fig.dpi
    points = LABEL_SIZE * scale
    marker_pt = 2 * MARKER_RADIUS * scale  # marker diameter in points
    lay = label_layout(scene)
    for area in scene.areas:
        xmin, ymin, xmax, ymax = area.box
        ax.add_patch(
            Rectangle(
                (xmin, ymin), xmax - xmin, ymax - ymin, facecolor="#f4f1ea", edgecolor="#999999"
            )
        )
        lb = lay["areas"][area.name]
        ax.text(lb[0], lb[1], area.name.replace("_", " "), va="bottom", ha="left",
                fontsize=points * 1.45, color="#666666", gid=f"area-label:{area.name}")  # fmt: skip
    for item in scene.furniture:
        ax.plot(item.x, item.y, marker="s", color="#b9a88c", markersize=0.3 * scale, zorder=2)
        lb = lay["furniture"][item.name]
        ax.text(lb[0], lb[1], item.name, ha="left", va="bottom", fontsize=points,
                color="#8a7a60", gid=f"furniture-label:{item.name}")  # fmt: skip
    for obj in scene.objects:
        _, color, alpha = marker_style(beliefs[obj.id], colors)
        ax.scatter(obj.x, obj.y, s=marker_pt**2, color=color, alpha=alpha, edgecolors="black",
                   linewidths=0.6, zorder=3)  # fmt: skip
        lb = lay["objects"][obj.id]
        ax.text(lb[0], lb[1], obj.id, ha="left", va="bottom", fontsize=points, zorder=4,
                gid=f"object-label:{obj.id}")  # fmt: skip
        if obj.id == highlight:
            ax.scatter(obj.x, obj.y, s=(2.2 * marker_pt) ** 2, facecolors="none",
                       edgecolors="red", linewidths=2, zorder=5)  # fmt: skip
    return fig

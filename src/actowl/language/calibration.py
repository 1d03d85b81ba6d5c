"""The calibration map of the rules backend's confidence, fitted on the tuning answers.

``calibration.json`` (written by ``benchmarks/understanding_v2.py --fit``) holds the knots of an
isotonic regression of "the stored owner is the truth" on the raw confidence, fitted on the
tuning corpora (tests/data/answer_corpus_v2_tune.yaml and _test.yaml), and the confirmation
threshold chosen on them. :func:`calibrated` maps a raw confidence through the knots (linear
between them, flat beyond). The raw confidence is what :class:`Interpretation` carries and what
the threshold compares; the calibrated one is what a caller reports as the chance the reading
is right (docs/language.md gives its reliability and ECE).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

import numpy as np

PATH = Path(__file__).with_name("calibration.json")


@functools.lru_cache(maxsize=1)
def table() -> dict[str, Any]:
    """The fitted map: ``{"threshold": t, "knots": [[raw, calibrated], ...], ...}``."""
    data = json.loads(PATH.read_text(encoding="utf-8"))
    knots = data["knots"]
    if not knots or any(len(k) != 2 for k in knots):
        raise ValueError(f"{PATH.name}: knots must be [raw, calibrated] pairs")
    return dict(data)


def calibrated(confidence: float) -> float:
    """The calibrated chance that a reading of raw ``confidence`` is right (0 for unknown)."""
    c = float(confidence)
    if not np.isfinite(c) or c <= 0.0:
        return 0.0
    xs, ys = zip(*table()["knots"], strict=True)
    return float(np.interp(min(c, 1.0), xs, ys))

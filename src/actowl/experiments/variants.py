"""The benchmark's variants: the learner settings compared on the suite, and its τ.

Plain Python, no numpy, so that ``actowl benchmark --help`` lists them without loading the
maths; :mod:`actowl.experiments.benchmark` runs them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from actowl.engine.settings import Settings

#: The confidence stop's default τ.
TAU = 0.9


@dataclass(frozen=True)
class Variant:
    """A learner configuration compared on the suite.

    Attributes
    ----------
    name : str
    description : str
    config : tuple of (field, value)
        :class:`actowl.engine.learner.LearnerConfig` fields that differ from the paper's defaults.
    method : str
        The ``run_trial`` method (always ``actowl``: the pre-classification, then IG).
    """

    name: str
    description: str
    config: tuple[tuple[str, Any], ...] = ()
    method: str = "actowl"

    def settings(self, particles: int = 100) -> Settings:
        """The variant's learner settings (validated when the variant is defined)."""
        return Settings(particles=particles, **dict(self.config))

    learner_config = settings

    def __post_init__(self) -> None:
        self.settings()  # a combination that cannot work is refused here, with its reason

    @property
    def sharedness(self) -> str:
        return str(dict(self.config).get("sharedness", "hard"))


PAPER = "paper"
VARIANTS: dict[str, Variant] = {
    v.name: v
    for v in (
        Variant(PAPER, "the paper's ActOwL: hard pre-classification, the paper's IG estimator"),
        Variant("exact-ig", "IG enumerated over the answers", (("selector", "exact-ig"),)),
        Variant(
            "lookahead",
            "expected reduction of the entropy of every owner marginal",
            (("selector", "lookahead"),),
        ),
        Variant(
            "soft",
            "P(owned) as a soft prior; pre-classified objects stay candidates",
            (("sharedness", "soft"),),
        ),
        Variant(
            "elimination",
            "concept → owner matching prior in the read-out (strength 3)",
            (("elimination", 3.0),),
        ),
        Variant(
            "auto-weights",
            "per-block modality weights learned from the answers",
            (("weights", "auto"),),
        ),
        Variant(
            "combined",
            "lookahead + soft + elimination + auto weights",
            (
                ("selector", "lookahead"),
                ("sharedness", "soft"),
                ("elimination", 3.0),
                ("weights", "auto"),
            ),
        ),
        Variant(
            "calibrated",
            "auto weights + the deviation calibration of the read-out",
            (("weights", "auto"), ("calibration", "deviation")),
        ),
        Variant(
            "ig-elimination",
            "exact IG + auto weights + elimination + the deviation calibration",
            (
                ("selector", "exact-ig"),
                ("weights", "auto"),
                ("elimination", 3.0),
                ("calibration", "deviation"),
            ),
        ),
        Variant(
            "kinds",
            "every question kind, EPIG per person-second (+ recommended's model settings)",
            (
                ("selector", "epig"),
                ("weights", "auto"),
                ("elimination", 3.0),
                ("calibration", "deviation"),
                ("kinds", "whose,confirm-owner,which-mine,same-owner"),
            ),
        ),
        Variant(
            "recommended",
            "hybrid selector + auto weights + elimination + the deviation calibration",
            (
                ("selector", "hybrid"),
                ("weights", "auto"),
                ("elimination", 3.0),
                ("calibration", "deviation"),
            ),
        ),
    )
}

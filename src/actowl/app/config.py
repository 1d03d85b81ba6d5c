"""A store's configuration: how its learner is built and how its answers go stale.

:class:`StoreConfig` holds the learner's :class:`~actowl.engine.settings.Settings` whole, the
pre-classification and its stored class priors, the language backend's name and the
staleness rule (``forget_moved``, ``move_distance``, ``max_age_days``; the rule itself is
:mod:`actowl.app.staleness`). :func:`check_store_config` keeps the limits of the store's own
part; the settings keep theirs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from actowl.app.errors import StoreError
from actowl.engine.settings import Settings
from actowl.scenes.scene import MAX_COORDINATE, check_number

#: Default distance (metres) an object may move within its area before its answers are stale.
MOVE_DISTANCE = 1.5


@dataclass(frozen=True)
class StoreConfig:
    """How the learner of a store is built, and how answers go stale.

    Attributes
    ----------
    settings : Settings
        The learner's settings, kept whole (:class:`~actowl.engine.settings.Settings`).
    preclassify : bool
        Apply the shared/owned pre-classification (the ``actowl`` method).
    priors : mapping of class -> P(owned)
        The language backend's answer to Prompt 1 at creation time, stored so that rebuilding
        never depends on a backend that may have changed since.
    backend : str
        Name of the language backend used for questions and answers.
    forget_moved : bool
        A move to another area, or further than ``move_distance``, since an object's last
        answer makes its answers stale (False: answers are trusted wherever the object goes).
    move_distance : float
        Metres, see ``forget_moved``.
    max_age_days : float or None
        Answers seen longer ago than this are stale (None: answers do not age).
    """

    settings: Settings = field(default_factory=Settings)
    preclassify: bool = True
    priors: Mapping[str, float] = field(default_factory=dict)
    backend: str = "rules"
    forget_moved: bool = True
    move_distance: float = MOVE_DISTANCE
    max_age_days: float | None = None

    def __post_init__(self) -> None:
        if not self.move_distance >= 0.0:
            raise StoreError("move distance must be >= 0 metres")
        if self.max_age_days is not None and not self.max_age_days > 0.0:
            raise StoreError("max age must be > 0 days")

    def to_json(self) -> dict[str, Any]:
        """The stored form: the policy, and the learner's settings whole under ``settings``."""
        return {
            "settings": self.settings.to_json(),
            "preclassify": self.preclassify,
            "priors": dict(self.priors),
            "backend": self.backend,
            "forget_moved": self.forget_moved,
            "move_distance": self.move_distance,
            "max_age_days": self.max_age_days,
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> StoreConfig:
        """The inverse of :meth:`to_json`; a store written before the settings were kept whole
        gives its flat keys (the rest take their defaults)."""
        try:
            if "settings" in data:
                settings = Settings.from_json(data["settings"])
            else:
                settings = Settings.from_json({k: data[k] for k in LEGACY_SETTINGS if k in data})
            return cls(
                settings=settings,
                preclassify=bool(data.get("preclassify", True)),
                priors={str(k): float(v) for k, v in dict(data.get("priors", {})).items()},
                backend=str(data.get("backend", "rules")),
                forget_moved=bool(data.get("forget_moved", True)),
                move_distance=float(data.get("move_distance", MOVE_DISTANCE)),
                max_age_days=(
                    None if data.get("max_age_days") is None else float(data["max_age_days"])
                ),
            )
        except (TypeError, ValueError, AttributeError) as exc:
            raise StoreError(f"store configuration is malformed ({exc})") from None


#: Learner settings that stores written before the settings were kept whole had as flat keys.
LEGACY_SETTINGS = (
    "particles", "selector", "reliability", "sharedness", "weights", "elimination", "calibration"
)  # fmt: skip


#: The keys of a store's configuration (:meth:`StoreConfig.to_json`, and the flat settings of
#: stores written before the settings were kept whole).
CONFIG_FIELDS = (
    "settings", "preclassify", "priors", "backend", "forget_moved", "move_distance",
    "max_age_days", *LEGACY_SETTINGS,
)  # fmt: skip


def check_store_config(config: StoreConfig) -> None:
    """The limits a store's policy must keep (priors, distances); the learner's settings
    keep their own (:class:`~actowl.engine.settings.Settings`)."""
    for cls_, p in dict(config.priors).items():
        try:
            value = check_number(p, limit=1.0)
        except ValueError as exc:
            raise StoreError(f"priors[{cls_}]: {exc}") from None
        if value < 0:
            raise StoreError(f"priors[{cls_}]: must be in [0, 1]")
    if not config.move_distance <= MAX_COORDINATE:
        raise StoreError(f"move distance must be at most {MAX_COORDINATE:g} metres")
    if config.max_age_days is not None and not math.isfinite(config.max_age_days):
        raise StoreError("max age must be a finite number of days")

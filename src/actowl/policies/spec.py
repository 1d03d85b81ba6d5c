"""The policies' names and parameters, without their maths.

Plain Python, no numpy: the settings (:mod:`actowl.engine.settings`) validate against these
and the command line's ``--help`` lists them without loading the arrays.
:mod:`actowl.policies.selection` and :mod:`actowl.policies.calibration` use them from here.
"""

from __future__ import annotations

#: The built-in selectors, in the order :func:`actowl.policies.selection.available_selectors`
#: lists them (installed plugins add more: read only when a name is not one of these).
SELECTORS = (
    "paper-ig",
    "exact-ig",
    "ig-min",
    "random",
    "lookahead",
    "expected-accuracy",
    "hybrid",
    "epig",
)
#: The question kinds (:mod:`actowl.policies.kinds`, docs/kinds.md).
KINDS = ("whose", "confirm-owner", "which-mine", "same-owner")
#: The read-out calibrations (:mod:`actowl.policies.calibration`).
CALIBRATIONS = ("none", "deviation")
#: Prior mean and strength (in answers) of ε: one object in ten departs from the pattern,
#: worth ten answers — weak enough that a session of a dozen answers can move it.
DEVIATION_PRIOR = (0.1, 10.0)


def check_prior(prior: tuple[float, float]) -> None:
    """Raise ValueError unless ``prior`` is (mean in (0, 1), strength > 0)."""
    mean, strength = prior
    if not 0.0 < mean < 1.0 or strength <= 0.0:
        raise ValueError("the deviation prior needs a mean in (0, 1) and a positive strength")

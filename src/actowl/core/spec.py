"""What the model is told before any array exists: its hyperparameters and the feature ablations.

Plain Python, no numpy: the settings (:mod:`actowl.engine.settings`) and the command line's
``--help`` read these without loading the maths. :mod:`actowl.core.model` and
:mod:`actowl.core.features` use them from here.
"""

from __future__ import annotations

from dataclasses import dataclass

#: The feature ablations of the paper's Exp. 3 (:func:`actowl.core.features.build_features`).
ABLATIONS = ("color-only", "position-only", "attribute-only")


@dataclass(frozen=True)
class Hyperparameters:
    """Hyperparameters h = {α, β, γ, λ, m0, κ0, V0, ν0} (paper §Exp. 1; docs/method.md).

    Attributes
    ----------
    gamma : float
        Concentration of the weak-limit Dirichlet prior over concepts C_n (paper: 5).
    lam : float
        Concentration of the truncated DP over position components per concept (λ; the
        paper gives no value, docs/method.md fixes 1).
    alpha : float
        Dirichlet parameter per attribute dimension (paper: 1).
    beta : float
        Dirichlet parameter per answer word (paper: 0.01).
    kappa0, nu0 : float
        NIW prior strength and degrees of freedom (paper: 1 and 5).
    v0 : float
        NIW prior scale matrix V0 = v0 · I (paper: diag(0.1, 0.1)).
    m0 : tuple of float or None
        NIW prior mean; None means the mean position of the scene (docs/method.md).
    """

    gamma: float = 5.0
    lam: float = 1.0
    alpha: float = 1.0
    beta: float = 0.01
    kappa0: float = 1.0
    nu0: float = 5.0
    v0: float = 0.1
    m0: tuple[float, float] | None = None

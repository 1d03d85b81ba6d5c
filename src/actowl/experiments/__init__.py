"""Reproduction of the paper's three experiments (``actowl experiment``).

- :mod:`actowl.experiments.harness`: the tasks (experiment × method × trial), their parallel
  execution (joblib/loky or Dask) and the results document;
- :mod:`actowl.experiments.figures`: the paper's figures rebuilt from the results;
- :mod:`actowl.experiments.report`: results.csv, results.json and report.md, with the paper's
  qualitative claims checked against the numbers;
- :mod:`actowl.cli.experiment`: the ``actowl experiment`` command.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from actowl.experiments.harness import (
        EXPERIMENTS,
        VARIANTS,
        efficiency,
        questions_to_reach,
        run_experiments,
        run_task,
        strip_timing,
    )

__all__ = [
    "EXPERIMENTS",
    "VARIANTS",
    "efficiency",
    "questions_to_reach",
    "run_experiments",
    "run_task",
    "strip_timing",
]


def __getattr__(name: str) -> Any:
    """The harness's names on first use, so that a light module of the package (the
    benchmark's variants) loads without the harness and numpy (PEP 562)."""
    if name in __all__:
        from actowl.experiments import harness

        return getattr(harness, name)
    raise AttributeError(f"module 'actowl.experiments' has no attribute {name!r}")

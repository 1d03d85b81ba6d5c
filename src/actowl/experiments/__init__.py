"""Reproduction of the paper's three experiments (``actowl experiment``).

- :mod:`actowl.experiments.harness`: the tasks (experiment × method × trial), their parallel
  execution (joblib/loky or Dask) and the results document;
- :mod:`actowl.experiments.figures`: the paper's figures rebuilt from the results;
- :mod:`actowl.experiments.report`: results.csv, results.json and report.md, with the paper's
  qualitative claims checked against the numbers;
- :mod:`actowl.cli.experiment`: the ``actowl experiment`` command.
"""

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

"""The ``actowl`` command line (the only place that knows typer)."""

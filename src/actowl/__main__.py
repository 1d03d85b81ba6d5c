"""``python -m actowl``: the ``actowl`` command (as ``python -m actowl.cli``)."""

from actowl.cli.main import main

main()

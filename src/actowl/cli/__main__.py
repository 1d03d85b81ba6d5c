"""``python -m actowl.cli``: the ``actowl`` command."""

from actowl.cli.main import main

main()

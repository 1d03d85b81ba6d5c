"""How much freed memory the process keeps between questions (glibc's malloc only).

A question's work arrays (the look-ahead's products, the answer predictive, the read-out)
take a few to tens of MB and are freed when it is chosen. glibc's allocator hands such
memory back to the system when the free space at the top of its heap passes a trim
threshold (twice the largest block it has freed so far) and maps every block above its
mmap threshold afresh; the next question then touches the same amount of new pages and
the kernel zero-fills each one. At the paper's size that is 600–3 000 minor page faults and
a fifth of the CPU time of a look-ahead question (``benchmarks/bench_engine.py`` prints the
``faults`` and ``sys`` columns).

:func:`keep_freed_memory` pins both thresholds once per process, so freed work arrays stay
in the heap for the next question. It is a process-wide setting, so it is the application's
to make, never the library's: the ``actowl`` command makes it for every subcommand (``serve``
included), and the experiment and benchmark task runners in their worker processes; a
program that embeds the learner calls it itself if it wants it (nothing in
:mod:`actowl.engine` or :mod:`actowl.core` does). The thresholds:

- the mmap threshold at 32 MiB, the ceiling glibc's own adaptive rule may raise it to on
  64-bit systems: blocks up to that size come from the heap and are reused; larger ones
  (a building's predictive, which the learner keeps itself) are still mapped;
- the trim threshold at 64 MiB, twice the mmap threshold as glibc's adaptive rule sets it:
  the process holds at most that much freed memory beyond what it uses.

A process whose environment already configures the allocator (``MALLOC_TRIM_THRESHOLD_``,
``MALLOC_MMAP_THRESHOLD_``, ``MALLOC_TOP_PAD_``, ``MALLOC_MMAP_MAX_`` or a ``glibc.malloc``
entry of ``GLIBC_TUNABLES``) keeps its own settings; to keep glibc's defaults, set one of
them to its default value (``MALLOC_TRIM_THRESHOLD_=131072``). Other C libraries are left
alone.
"""

from __future__ import annotations

import os

#: glibc's ``mallopt`` parameters (malloc.h).
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3

#: Blocks up to this size come from the heap (glibc's DEFAULT_MMAP_THRESHOLD_MAX, 64-bit).
MMAP_THRESHOLD = 32 << 20
#: Freed memory at the top of the heap up to this size is kept (2 × the mmap threshold).
TRIM_THRESHOLD = 2 * MMAP_THRESHOLD

_ALLOCATOR_VARIABLES = (
    "MALLOC_TRIM_THRESHOLD_",
    "MALLOC_MMAP_THRESHOLD_",
    "MALLOC_TOP_PAD_",
    "MALLOC_MMAP_MAX_",
)

_decided: str | None = None


def _glibc() -> bool:
    try:
        return os.confstr("CS_GNU_LIBC_VERSION") is not None
    except (AttributeError, ValueError, OSError):  # not a POSIX confstr, or not glibc
        return False


def _configured_by_environment() -> bool:
    if any(name in os.environ for name in _ALLOCATOR_VARIABLES):
        return True
    return "glibc.malloc." in os.environ.get("GLIBC_TUNABLES", "")


def keep_freed_memory() -> str:
    """Pin glibc's trim and mmap thresholds (once per process) and say what was done.

    Returns one of ``"set"`` (both thresholds pinned), ``"environment"`` (the environment
    configures the allocator, left as it is), ``"not glibc"`` or ``"refused"`` (``mallopt``
    rejected a value). Later calls return the first call's answer.
    """
    global _decided
    if _decided is not None:
        return _decided
    if not _glibc():
        _decided = "not glibc"
    elif _configured_by_environment():
        _decided = "environment"
    else:
        import ctypes

        libc = ctypes.CDLL(None)
        ok = libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1
        ok = libc.mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1 and ok
        _decided = "set" if ok else "refused"
    return _decided

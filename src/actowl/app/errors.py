"""The errors of the store: one kind of :class:`ValueError` for every way a store cannot be used.

Every module of the store raises these (:mod:`actowl.app.store` re-exports them): a store that
is missing or not a store, a log event or an export the rules refuse (:class:`StoreError`),
another process holding the write lock (:class:`StoreBusy`), a read-only or damaged file
(:class:`StoreUnavailable`), a write the disk cannot take (:class:`StoreFull`) and an
idempotency key given again for another request (:class:`IdempotencyConflict`).
"""

from __future__ import annotations


class StoreError(ValueError):
    """A store that cannot be used (missing, not a store, newer schema, bad import)."""


class StoreBusy(StoreError):
    """Another process holds the store's write lock longer than the busy timeout."""


class StoreUnavailable(StoreError):
    """The store cannot take writes or reads now: read-only, damaged, or a disk error."""


class StoreFull(StoreUnavailable):
    """A write the disk cannot take: it is full, a file-size limit is reached, or it failed
    to write (an I/O error). The write is rolled back whole; what was committed before stays.
    ``cause`` is the system's or SQLite's own words ("disk I/O error")."""

    def __init__(self, message: str, cause: str = ""):
        super().__init__(message)
        self.cause = cause


class IdempotencyConflict(StoreError):
    """An idempotency key given again for a different request."""


#: What :class:`StoreFull` says happened.
NO_ROOM = "the disk is full, a file-size limit is reached or the disk failed"

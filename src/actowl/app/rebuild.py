"""The background rebuild of an open store's learner: answers go on while it runs.

A store opened with :func:`open_background` (``actowl serve``; a :class:`Rebuilder` attached
with :meth:`~actowl.app.store.Store.attach_worker`) leaves the rebuild from the log that an event needs pending
(:mod:`actowl.app.live`): the event is committed at once and the store serves a provisional
state. One worker thread per store (:class:`Rebuilder`) then makes it whole:

1. the base: the replay of the log up to the pending seq, made from

   * the stored snapshot, when it is at or after that seq and valid for the log
     (:meth:`~actowl.app.live.LiveState.from_snapshot`): another process made it;
   * else, while another process has claimed this very rebuild (the
     :data:`~actowl.app.store.REBUILD_CLAIM` row it commits with its event, ``actowl edit``
     and ``actowl ask`` among them) and is still running, the snapshot it writes when done
     (looked for every :data:`POLL` seconds, for at most :data:`CLAIM_WAIT`);
   * else a rebuild here (:meth:`~actowl.app.live.LiveState.build`), on a copy of the log as
     read, with no lock held: writes and reads go on;

2. under the store's lock, the events committed since (the answers queued behind the
   rebuild, one batch) are applied to the base (:meth:`~actowl.app.live.LiveState.settled`),
   and the result replaces the live state and is saved as the snapshot.

When the log was rewritten again meanwhile (the pending seq moved on) the base is of no use
and the worker starts over at the new seq; so the state served is whole again at the first
quiet moment after the last such event. A rebuild that fails is logged and not tried again
until the next event; the store keeps serving the provisional state.
"""

from __future__ import annotations

import logging
import os
import socket
import threading
import time
from pathlib import Path
from typing import Any

from actowl.app.live import LiveState
from actowl.app.store import Store

log = logging.getLogger(__name__)

#: How often the worker looks for the snapshot of a rebuild another process claimed (s).
POLL = 0.2
#: How long at most it waits for that snapshot before it rebuilds itself (s).
CLAIM_WAIT = 600.0
#: Attempts at one pending seq before the worker waits for the next event.
ATTEMPTS = 3


def open_background(path: str | Path, *, busy_timeout: float | None = None) -> Store:
    """Open the store at ``path`` for writing (:meth:`Store.open`) with a :class:`Rebuilder`
    attached: rebuilds from the log run in its thread while the store serves the provisional
    state, and a rebuild another process claimed is waited for and its snapshot adopted."""
    store = Store.open(path, busy_timeout=busy_timeout)
    worker = Rebuilder(store)
    try:
        store.attach_worker(worker)
    except BaseException:
        worker.stop()
        store.close()
        raise
    return store


class Rebuilder:
    """The worker thread that makes a store's provisional live state whole.

    Attributes
    ----------
    built : int
        Rebuilds from the log made here.
    adopted : int
        Snapshots of other processes used instead of a rebuild.
    failures : list of str
        Why rebuilds failed (the last ones; also logged).
    """

    def __init__(self, store: Store):
        self.store = store
        self.built = 0
        self.adopted = 0
        self.failures: list[str] = []
        self._wake = threading.Event()
        self._stopped = threading.Event()
        self._refused: set[tuple[int, str]] = set()  # snapshots that did not lead to the log
        self._thread = threading.Thread(target=self._run, name="actowl-rebuild", daemon=True)
        self._thread.start()

    def kick(self) -> None:
        """A rebuild may be due: look."""
        self._wake.set()

    def stop(self) -> None:
        """Stop (a rebuild under way runs to its end in the daemon thread, and is dropped)."""
        self._stopped.set()
        self._wake.set()

    def _run(self) -> None:
        while not self._stopped.is_set():
            self._wake.wait()
            self._wake.clear()
            attempts = 0
            while not self._stopped.is_set() and attempts < ATTEMPTS:
                try:
                    again = self._step()
                except Exception as exc:  # the store stays provisional; logged, not raised
                    why = f"{type(exc).__name__}: {exc}".splitlines()[0][:300]
                    self.failures = [*self.failures[-9:], why]
                    log.warning("actowl: the learner of %s was not rebuilt: %s",
                                self.store.path, why)  # fmt: skip
                    break
                if again is None:
                    attempts = 0  # the log was rewritten meanwhile: a new rebuild is due
                elif again:
                    attempts += 1
                else:
                    break

    def _step(self) -> bool | None:
        """One attempt at making the live state whole: False when there is nothing (more)
        to do, True when the attempt failed and may be tried again, None when the pending
        seq moved on meanwhile."""
        live = self.store.latest()
        if live is None or live.pending is None or self._stopped.is_set():
            return False
        target = live.pending
        base = self._adopted(live)
        if base is None:
            base = self._claimed(live)
        if self._stopped.is_set():
            return False
        if base is None:
            now = self.store.latest()
            if now is not None and now.pending is not None and now.pending != target:
                return None
            base = LiveState.build(self.store, [e for e in live.events if e.seq <= target],
                                   live.now)  # fmt: skip
            self.built += 1
        done = self._swap(base)
        if done is None:
            return None
        return not done

    def _swap(self, base: LiveState) -> bool | None:
        """Make the live state whole from ``base`` and serve it: True when done (or nothing
        is left to do), False when ``base`` does not lead to it, None when the pending seq
        moved on past ``base``."""
        store = self.store
        with store._lock:
            live = store._live
            if store._closed or live is None or live.pending is None:
                return True
            if live.pending > base.seq:
                return None
            whole = live.settled(base)
            if whole is None:
                return False
            store._install(whole)
        return True

    def _adopted(self, live: LiveState) -> LiveState | None:
        """The base from the stored snapshot, when another process saved one at or after
        the pending seq (and not past the log as read) that is valid for the log."""
        store = self.store
        with store._lock:
            if store._closed:
                return None
            snap = store.read_snapshot()
        if snap is None or live.pending is None:
            return None
        seq, digest = snap[0], snap[3]
        if not live.pending <= seq <= live.seq or (seq, digest) in self._refused:
            return None
        base = LiveState.from_snapshot(store, list(live.events), snap, live.now)
        if base is None or not live.leads(base):
            self._refused.add((seq, digest))
            return None
        self.adopted += 1
        return base

    def _claimed(self, live: LiveState) -> LiveState | None:
        """While another process that claimed this rebuild runs: wait for its snapshot and
        adopt it. None when nobody else claimed it, the claimant is gone without a usable
        snapshot, :data:`CLAIM_WAIT` passed, or the pending seq moved on."""
        store = self.store
        deadline = time.monotonic() + CLAIM_WAIT
        while not self._stopped.is_set():
            with store._lock:
                claim = None if store._closed else store.rebuild_claim()
            if claim is None or not self._other(claim, live.pending):
                return self._adopted(live)  # it may have finished just now
            if time.monotonic() > deadline:
                return None
            self._stopped.wait(POLL)
            now = store.latest()
            if now is None or now.pending != live.pending:
                return None
            base = self._adopted(live)
            if base is not None:
                return base
        return None

    def _other(self, claim: dict[str, Any], seq: int | None) -> bool:
        """Whether ``claim`` is another store's, for ``seq``, by a process still running."""
        if claim.get("token") == self.store._token or claim.get("seq") != seq:
            return False
        if claim.get("host") != socket.gethostname():
            return True  # another machine: waited for at most CLAIM_WAIT
        pid = claim.get("pid")
        if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0:
            return False
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True

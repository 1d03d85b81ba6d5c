"""CPU per write as a store's log grows: does an answer cost the same at 400 events as at 10?

A generated 60-object home (4 owners), the settings of ``--preset`` (default ``paper``) with
``--particles`` (default 100), trusted answers. One log is filled with answers (objects in
turn, owners at random); at each size a copy of the store is kept. Then ``--rounds`` rounds
time ``--writes`` more answers on every copy in turn (interleaved, so a change in the
machine's load hits every size alike), one by one, in CPU time of this process: the store's
check, the one update on a copy of the live learner, the commit with its snapshot. The
figure per size is the median over every timed write; the part of it spent in the model's
UPDATE-MODEL (the same work whatever the log's length) and the rest (the store's own work)
are shown too. Also timed per size: opening the store again (from the snapshot), a full
rebuild from the log, and an edit that rewrites the past (an answered object moved to
another area: its answers go stale and the learner is rebuilt from the log).

    python benchmarks/write_cost.py                 # sizes 10 and 400
    python benchmarks/write_cost.py --sizes 10 50 100 200 400
    python benchmarks/write_cost.py --sizes 10 400 --preset recommended

Prints one row per size and the ratio of the largest size's cost to the smallest's, against
the target (at most 2).
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from actowl.app.store import Store, StoreConfig, rebuild_learner, valid_log
from actowl.engine.settings import PRESETS
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import scene_from_data

#: The target: CPU per write at the largest size at most this many times that at the smallest.
TARGET = 2.0


class UpdateClock:
    """CPU seconds spent in UPDATE-MODEL (``actowl.engine.update._update_model``, wrapped
    while the benchmark runs)."""

    def __init__(self) -> None:
        from actowl.engine import update as engine_update

        self.seconds = 0.0
        self._inner = engine_update._update_model
        clock = self

        def timed(work, *args, **kwargs):
            start = time.process_time()
            try:
                return clock._inner(work, *args, **kwargs)
            finally:
                clock.seconds += time.process_time() - start

        engine_update._update_model = timed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 400])
    parser.add_argument("--writes", type=int, default=8, help="Timed writes per size per round.")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--objects", type=int, default=60)
    parser.add_argument("--particles", type=int, default=100)
    parser.add_argument("--preset", choices=sorted(PRESETS), default="paper")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if not (1 <= args.writes <= 1000 and 1 <= args.rounds <= 100):
        parser.error("--writes in 1..1000 and --rounds in 1..100")
    if not all(1 <= s <= 5000 for s in args.sizes):
        parser.error("--sizes in 1..5000")
    sizes = sorted(set(args.sizes))
    scene = scene_from_data(
        generate_scene("household", owners=4, objects=args.objects, seed=args.seed)
    )
    settings = replace(PRESETS[args.preset], particles=args.particles)
    rng = np.random.default_rng(args.seed)
    ids, owners = scene.object_ids, list(scene.owners)
    updates = UpdateClock()

    def answer(store: Store) -> None:
        n = store.last_seq()
        who = owners[int(rng.integers(len(owners)))]
        store.record_answer(ids[n % len(ids)], text=who, responder=None, owner=who,
                            confidence=1.0, effect="tell")  # fmt: skip

    with tempfile.TemporaryDirectory() as tmp:
        fill = Path(tmp) / "fill.sqlite"
        store = Store.create(fill, scene, StoreConfig(settings=settings), seed=args.seed)
        copies: dict[int, Path] = {}
        for size in sizes:
            while store.last_seq() < size:
                answer(store)
            store.close()
            copies[size] = Path(tmp) / f"at-{size}.sqlite"
            for suffix in ("", "-wal"):
                if os.path.exists(str(fill) + suffix):
                    shutil.copy(str(fill) + suffix, str(copies[size]) + suffix)
            store = Store.open(fill)
        store.close()
        stores = {size: Store.open(p) for size, p in copies.items()}
        for s in stores.values():
            s.live()
        total: dict[int, list[float]] = {size: [] for size in sizes}
        model: dict[int, list[float]] = {size: [] for size in sizes}
        for _ in range(args.rounds):
            for size in sizes:
                for _ in range(args.writes):
                    before = updates.seconds
                    start = time.process_time()
                    answer(stores[size])
                    total[size].append(time.process_time() - start)
                    model[size].append(updates.seconds - before)
        rows = []
        for size in sizes:
            stores[size].close()
            start = time.process_time()
            store = Store.open(copies[size])
            live = store.live()
            open_cpu = time.process_time() - start
            kept, _ = valid_log(store.base_scene, store.events())
            start = time.process_time()
            rebuild_learner(store.base_scene, store.config, store.seed, kept)
            rebuild_cpu = time.process_time() - start
            oid = ids[(store.last_seq() - 1) % len(ids)]  # answered by the last write
            here = live.scene.object(oid)
            away = next(a for a in scene.areas if a.name != here.area)
            x, y = away.center
            start = time.process_time()
            store.move_object(oid, x, y, away.name)
            edit_cpu = time.process_time() - start
            assert store.live().rebuilds > live.rebuilds, "the move did not rewrite the past"
            in_effect = sum(1 for s in live.states if s.status == "in-effect")
            rows.append((size, float(np.median(total[size])), float(np.median(model[size])),
                         float(np.median(np.subtract(total[size], model[size]))), open_cpu,
                         live.source, rebuild_cpu, edit_cpu, in_effect))  # fmt: skip
            store.close()
    n = args.rounds * args.writes
    print(f"{args.objects}-object home, preset {args.preset}, {args.particles} particles, "
          f"{n} timed writes per size ({args.rounds} interleaved rounds of {args.writes}); "
          "CPU seconds of this process")  # fmt: skip
    print(f"{'events':>7} {'per write':>10} {'model':>8} {'rest':>8} {'open':>7} {'from':>9} "
          f"{'rebuild':>8} {'edit':>8} {'in effect':>10}")  # fmt: skip
    for size, med, mod, rest, open_cpu, source, rebuild_cpu, edit_cpu, in_effect in rows:
        print(f"{size:>7} {med:>10.4f} {mod:>8.4f} {rest:>8.4f} {open_cpu:>7.3f} {source:>9} "
              f"{rebuild_cpu:>8.3f} {edit_cpu:>8.3f} {in_effect:>10}")  # fmt: skip
    first, last = rows[0], rows[-1]
    ratio = last[1] / first[1]
    verdict = "met" if ratio <= TARGET else "NOT met"
    print(
        f"CPU per write at {last[0]} events / at {first[0]} events: {ratio:.2f} (median; "
        f"target ≤ {TARGET:g}: {verdict}); the rest: {last[3] / first[3]:.2f}"
    )
    print(f"load average at the end {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")


if __name__ == "__main__":
    main()

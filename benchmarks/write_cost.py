"""CPU per write as a store's log grows: does an answer cost the same at 400 events as at 10?

A generated 60-object home (4 owners), the default settings (100 particles, trusted
answers). The log is filled with answers (objects in turn, owners at random) up to each
size; then ``--writes`` more answers are timed one by one (CPU time of this process: the
store's check, the one update on a copy of the live learner, the commit with its snapshot).
Also timed: opening the store again (from the snapshot) and a full rebuild from the log.

    python benchmarks/write_cost.py                 # sizes 10 and 400, 20 writes each
    python benchmarks/write_cost.py --sizes 10 50 100 200 400

Prints one row per size and the ratio of the largest size's cost to the smallest's.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from actowl.app.store import Store, StoreConfig, rebuild_learner, valid_log
from actowl.engine.settings import Settings
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import scene_from_data


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 400])
    parser.add_argument("--writes", type=int, default=20)
    parser.add_argument("--objects", type=int, default=60)
    parser.add_argument("--particles", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if not (1 <= args.writes <= 1000 and all(1 <= s <= 5000 for s in args.sizes)):
        parser.error("--writes in 1..1000 and --sizes in 1..5000")
    scene = scene_from_data(
        generate_scene("household", owners=4, objects=args.objects, seed=args.seed)
    )
    rng = np.random.default_rng(args.seed)
    ids, owners = scene.object_ids, list(scene.owners)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "home.sqlite"
        store = Store.create(
            db, scene, StoreConfig(settings=Settings(particles=args.particles)), seed=args.seed
        )
        n = 0

        def answer() -> None:
            nonlocal n
            oid = ids[n % len(ids)]
            who = owners[int(rng.integers(len(owners)))]
            store.record_answer(oid, text=who, responder=None, owner=who, confidence=1.0,
                                effect="tell")  # fmt: skip
            n += 1

        for size in sorted(args.sizes):
            while n < size:
                answer()
            times = []
            for _ in range(args.writes):
                start = time.process_time()
                answer()
                times.append(time.process_time() - start)
            store.close()
            start = time.process_time()
            store = Store.open(db)
            live = store.live()
            open_cpu = time.process_time() - start
            kept, _ = valid_log(store.base_scene, store.events())
            start = time.process_time()
            rebuild_learner(store.base_scene, store.config, store.seed, kept)
            rebuild_cpu = time.process_time() - start
            rows.append((size, float(np.median(times)), float(np.mean(times)), open_cpu,
                         live.source, rebuild_cpu))  # fmt: skip
            n = store.last_seq()
        store.close()
    print(f"{args.objects}-object home, {args.particles} particles, {args.writes} timed writes "
          "per size (CPU seconds of this process)")  # fmt: skip
    print(f"{'events':>7} {'median/write':>13} {'mean/write':>11} {'open':>8} {'from':>9} "
          f"{'rebuild':>8}")  # fmt: skip
    for size, med, mean, open_cpu, source, rebuild_cpu in rows:
        print(f"{size:>7} {med:>13.4f} {mean:>11.4f} {open_cpu:>8.3f} {source:>9} "
              f"{rebuild_cpu:>8.3f}")  # fmt: skip
    first, last = rows[0], rows[-1]
    print(f"CPU per write at {last[0]} events / at {first[0]} events: {last[1] / first[1]:.2f} "
          "(median)")  # fmt: skip


if __name__ == "__main__":
    main()

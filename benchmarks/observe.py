"""actowl observe's targets, over simulated robot passes through generated homes.

Association (library level, :class:`~actowl.observe.association.Associator`): a home of N
objects, three passes of a simulated robot (sigma 0.1 m, 5 % misses, 2 % false positives,
``actowl.observe.simulate``); before passes 2 and 3, 10 % of the objects are carried to
another area. Reported per home size, with and without appearance embeddings:

* ``associated``: of all true detections, the share credited to the right object (a
  detection of a moved object counts once its track is found to be that object);
* ``moved kept id``: moved objects found as moves of their own id, and wrong moves;
* ``false objects``: new objects that were false positives, after each pass.

Throughput (the whole command path, :func:`actowl.observe.apply.observe` on a store): a
JSON-lines stream of P passes through the 1 000-object home, read, checked, associated and
committed; detections per second (read, checked and associated, the events made but not
committed: ``--dry-run``) and the peak of traced memory (tracemalloc) of a second, committed
run, at two stream lengths, which should be the same.

    python benchmarks/observe.py             # both homes, 3 passes; throughput at 2 and 6 passes
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
import tracemalloc
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from actowl.observe.association import Associator, Known
from actowl.observe.simulate import PASS_GAP, START, Sensor, World, one_pass, without_embeddings


def association(n: int, seed: int, embeddings: bool) -> list[dict]:
    from actowl.scenes.generate import generate_scene

    data = generate_scene("household", owners=5, objects=n, seed=seed)
    rng = np.random.default_rng(seed)
    world = World.of(data, rng, 32)
    where = {i: tuple(world.xy[i]) for i in range(n)}
    rows = []
    for p in range(3):
        moved = world.move(rng, 0.1) if p else []
        known = [Known(world.ids[i], world.classes[i], *where[i], **world.attrs[i],
                       embedding=world.appearance[i] if embeddings else None)
                 for i in range(n)]  # fmt: skip
        a = Associator(known)
        right = total = 0
        per_track: dict[int, Counter] = defaultdict(Counter)
        for frame, truth in one_pass(world, rng, Sensor(), START + p * PASS_GAP):
            if not embeddings:
                frame = without_embeddings(frame)
            for label, true in zip(a.step(frame), truth):
                if true is None:
                    if label is not None and label[0] == "track":
                        per_track[label[1]][None] += 1
                    continue
                total += 1
                if label is None:
                    continue
                if label[0] == "known":
                    right += label[1] == true
                else:
                    per_track[label[1]][true] += 1
        out = a.finish()
        index = {oid: i for i, oid in enumerate(world.ids)}
        for s, serial in out.moved:  # a moved object's detections, credited once found
            right += per_track[serial][index[s.id]]
        moved_ids = {world.ids[i] for i in moved}
        found = {s.id for s, _ in out.moved}
        false_new = sum(1 for o in out.added if per_track[o.serial].most_common(1)[0][0] is None)
        rows.append({"pass": p + 1, "associated": right / total, "moved": len(moved_ids),
                     "kept": len(found & moved_ids), "wrong moves": len(found - moved_ids),
                     "new": len(out.added), "false objects": false_new})  # fmt: skip
        for s, _ in out.moved:
            where[index[s.id]] = (s.x, s.y)
    return rows


def throughput(passes: int, seed: int, folder: Path) -> tuple[float, int, int, int]:
    """(detections per second, detections, peak traced bytes of a dry run and of a committed
    run) of observe on a store."""
    from actowl.app.config import StoreConfig
    from actowl.app.store import Store
    from actowl.engine.settings import PRESETS
    from actowl.observe.apply import observe
    from actowl.observe.sources import open_source
    from actowl.observe.writers import write_json_lines
    from actowl.scenes.generate import generate_scene
    from actowl.scenes.scene import scene_from_data

    data = generate_scene("household", owners=5, objects=1000, seed=seed)
    rng = np.random.default_rng(seed)
    world = World.of(data, rng, 0)
    stream = folder / f"run-{passes}.jsonl"
    with stream.open("w") as handle:
        for p in range(passes):
            write_json_lines(handle, (f for f, _ in one_pass(world, rng, Sensor(),
                                                            START + p * PASS_GAP)))  # fmt: skip
    db = folder / f"home-{passes}.sqlite"
    config = StoreConfig(settings=PRESETS["recommended"], priors={})
    store = Store.create(db, scene_from_data(data), config, seed)
    peaks = []
    try:
        t0 = time.perf_counter()
        report = observe(store, open_source(stream), source=str(stream), dry_run=True)
        elapsed = time.perf_counter() - t0
        for dry in (True, False):  # traced apart: tracing slows Python down
            tracemalloc.start()
            observe(store, open_source(stream), source=str(stream), dry_run=dry)
            peaks.append(tracemalloc.get_traced_memory()[1])
            tracemalloc.stop()
    finally:
        store.close()
    n = report.outcome.counts["detections"]
    return n / elapsed, n, peaks[0], peaks[1]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[60, 1000])
    parser.add_argument("--lengths", type=int, nargs=2, default=[2, 6], help="passes")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    print(
        "association (sigma 0.1 m, 5 % misses, 2 % false positives, 10 % moved before passes 2, 3)"
    )
    for n in args.sizes:
        for embeddings in (True, False):
            for row in association(n, args.seed, embeddings):
                print(f"  {n:5d} objects, embeddings {'yes' if embeddings else 'no ':3s} "
                      f"pass {row['pass']}: associated {100 * row['associated']:.2f} %, "
                      f"moved kept id {row['kept']}/{row['moved']} ({row['wrong moves']} wrong "
                      f"moves), new objects {row['new']} ({row['false objects']} false)")  # fmt: skip
            sys.stdout.flush()
    print("throughput: observe on a 1000-object store, JSON lines")
    with tempfile.TemporaryDirectory() as tmp:
        for passes in args.lengths:
            rate, n, dry, committed = throughput(passes, args.seed, Path(tmp))
            print(
                f"  {passes} passes, {n} detections: {rate:,.0f} detections/s (a dry run); "
                f"peak traced memory {dry / 1e6:.2f} MB dry, {committed / 1e6:.2f} MB "
                "committed"
            )
            sys.stdout.flush()


if __name__ == "__main__":
    main()

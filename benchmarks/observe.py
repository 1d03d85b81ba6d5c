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
from scipy.spatial import cKDTree

from actowl.observe.association import Associator, Gate, Known
from actowl.observe.simulate import PASS_GAP, START, Sensor, World, one_pass, without_embeddings


def association(
    n: int, seed: int, embeddings: bool, sigma: float = 0.1, looks: str = "scene", passes: int = 3
) -> list[dict]:
    """Per pass, the association's figures (see the module) on a home of ``n`` objects; the
    known objects are kept as a store keeps them: a sighting's mean is the next run's place,
    a move's track its new place, a new object is known from the next run on."""
    from actowl.scenes.generate import generate_scene

    data = generate_scene("household", owners=5, objects=n, seed=seed)
    rng = np.random.default_rng(seed)
    world = World.of(data, rng, 32)
    if looks == "class":  # a detector that gives the class only
        world.attrs = [{} for _ in world.attrs]
    areas = [tuple(a["box"]) for a in data["areas"]]
    sensor = Sensor(sigma=sigma)
    gate = Gate(sigma=sigma)
    look = [(c, tuple(sorted(a.items()))) for c, a in zip(world.classes, world.attrs)]
    # the store's objects: (id, class, x, y, attributes, embedding, the true object or None)
    store = [(world.ids[i], world.classes[i], *world.xy[i], world.attrs[i],
              world.appearance[i] if embeddings else None, i) for i in range(n)]  # fmt: skip
    false_objects = 0
    moved_ever: set[int] = set()
    rows = []
    for p in range(passes):
        moved = world.move(rng, 0.1) if p else []
        moved_ever |= set(moved)
        known = [Known(oid, c, x, y, **attrs, embedding=emb)
                 for oid, c, x, y, attrs, emb, _ in store]  # fmt: skip
        truth_of = [row[6] for row in store]
        index = {row[0]: k for k, row in enumerate(store)}
        a = Associator(known, gate, areas)
        right = total = right_still = total_still = nearest_right = 0
        per_track: dict[int, Counter] = defaultdict(Counter)
        still_track: dict[int, int] = defaultdict(int)
        tree = cKDTree(world.xy)
        for frame, truth in one_pass(world, rng, sensor, START + p * PASS_GAP):
            if not embeddings:
                frame = without_embeddings(frame)
            for det, label, true in zip(frame.detections, a.step(frame), truth):
                if true is None:
                    if label is not None and label[0] == "track":
                        per_track[label[1]][None] += 1
                    continue
                still = true not in moved_ever
                total += 1
                total_still += still
                if still:  # the ceiling: the nearest object of its look, at the true places
                    near = [j for j in tree.query([det.x, det.y], k=min(8, n))[1]
                            if look[j] == look[true]]  # fmt: skip
                    nearest_right += bool(near) and near[0] == true
                if label is None:
                    continue
                if label[0] == "known":
                    ok = truth_of[label[1]] == true and index.get(world.ids[true]) == label[1]
                    right += ok
                    right_still += ok and still
                else:
                    per_track[label[1]][true] += 1
                    if still:
                        still_track[label[1]] += 1
        out = a.finish()
        for s, serial in out.moved:  # a moved object's detections, credited once found
            k = index[s.id]
            if truth_of[k] is not None and store[k][0] == world.ids[truth_of[k]]:
                right += per_track[serial][truth_of[k]]
                right_still += (
                    per_track[serial][truth_of[k]] if truth_of[k] not in moved_ever else 0
                )
        truly = {world.ids[i] for i in moved}
        found = {s.id for s, _ in out.moved}
        unique = sum(1 for i in moved if sum(look[j] == look[i] for j in moved) == 1)
        for s, _ in out.moved:
            k = index[s.id]
            store[k] = (*store[k][:2], s.x, s.y, *store[k][4:])
        for s in out.seen:
            k = index[s.id]
            store[k] = (*store[k][:2], s.x, s.y, *store[k][4:])
        new_false = 0
        for o in out.added:
            who = per_track[o.serial].most_common(1)[0][0]
            new_false += who is None
            attrs = {k: v for k, v in (("color", o.color), ("size", o.size),
                                       ("shape", o.shape)) if v}  # fmt: skip
            emb = None if o.embedding is None else np.array(o.embedding)
            store.append((f"new-{p}-{o.serial}", o.class_, o.x, o.y, attrs, emb, who))
        false_objects += new_false
        rows.append({
            "pass": p + 1, "associated": right / total,
            "unmoved": right_still / max(total_still, 1),
            "ceiling": nearest_right / max(total_still, 1),
            "moved": len(truly), "kept": len(found & truly), "wrong moves": len(found - truly),
            "identifiable": unique if not embeddings else len(moved),
            "new": len(out.added), "false objects": false_objects,
        })  # fmt: skip
    return rows


def throughput(passes: int, seed: int, folder: Path) -> tuple[float, int, int, int, int]:
    """(detections per second, detections, peak traced bytes of a dry run and of a committed
    run, the committed run's events) of observe on a store."""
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
            events = len(observe(store, open_source(stream), source=str(stream),
                                 dry_run=dry).appends)  # fmt: skip
            peaks.append(tracemalloc.get_traced_memory()[1])
            tracemalloc.stop()
    finally:
        store.close()
    n = report.outcome.counts["detections"]
    return n / elapsed, n, peaks[0], peaks[1], events


def _print_association(n: int, seed: int, embeddings: bool, sigma: float, looks: str) -> None:
    for row in association(n, seed, embeddings, sigma, looks):
        print(f"  {n:5d} objects, sigma {sigma:.2f} m, looks {looks:5s}, embeddings "
              f"{'yes' if embeddings else 'no ':3s} pass {row['pass']}: associated "
              f"{100 * row['associated']:.2f} % (unmoved {100 * row['unmoved']:.2f} %, "
              f"nearest-look ceiling {100 * row['ceiling']:.2f} %), moved kept id "
              f"{row['kept']}/{row['moved']} ({row['identifiable']} identifiable, "
              f"{row['wrong moves']} wrong moves), new objects {row['new']}, false objects "
              f"{row['false objects']}")  # fmt: skip
    sys.stdout.flush()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[60, 1000])
    parser.add_argument("--lengths", type=int, nargs=2, default=[2, 6], help="passes")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-sweep", action="store_true",
                        help="leave out the other densities, looks and noise levels")  # fmt: skip
    parser.add_argument("--no-throughput", action="store_true")
    args = parser.parse_args(argv)
    print(
        "association (sigma 0.1 m, 5 % misses, 2 % false positives, 10 % moved before passes 2, 3)"
    )
    for n in args.sizes:
        for embeddings in (True, False):
            _print_association(n, args.seed, embeddings, 0.1, "scene")
    if not args.no_sweep:
        print("other densities, looks and noise levels (no embeddings)")
        _print_association(2000, args.seed, False, 0.1, "scene")
        _print_association(1000, args.seed, False, 0.1, "class")
        for sigma in (0.05, 0.2):
            _print_association(1000, args.seed, False, sigma, "scene")
    if args.no_throughput:
        return
    print("throughput: observe on a 1000-object store, JSON lines")
    with tempfile.TemporaryDirectory() as tmp:
        for passes in args.lengths:
            rate, n, dry, committed, events = throughput(passes, args.seed, Path(tmp))
            print(
                f"  {passes} passes, {n} detections: {rate:,.0f} detections/s (a dry run); "
                f"peak traced memory {dry / 1e6:.2f} MB dry, {committed / 1e6:.2f} MB "
                f"committed ({events} events)"
            )
            sys.stdout.flush()


if __name__ == "__main__":
    main()

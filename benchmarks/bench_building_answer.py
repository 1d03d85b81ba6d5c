"""A building's answer: ask + tell at 10 000 objects, with moves of the learned weights among them.

One session on a generated household (``actowl generate --owners U --objects N --seed 0``,
default 10 000 objects and 50 owners), the recommended settings (hybrid selector, weights
auto, elimination 3, calibration deviation, R = 100), the language's shared/owned
pre-classification, then ``--questions`` questions answered by the ground truth. Every ask and
every tell is timed (wall and CPU seconds). Printed: which answers moved the learned weights,
and the median and the maximum of ask + tell over the window of 12 consecutive answers with
the most moves among them (the first such window), and over every answer.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_building_answer.py            # 10 000 objects
    python benchmarks/bench_building_answer.py --objects 1000 --owners 20 --json

With ``--json`` the row of every answer too (ask and tell, wall and CPU, moved or not).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

WINDOW = 12


def session(objects: int, owners: int, questions: int, seed: int) -> list[dict]:
    """One timed session: a row per answer."""
    from bench_scale import generated_scene

    from actowl.engine.learner import Learner
    from actowl.engine.settings import PRESETS
    from actowl.experiments.simulation import class_priors

    scene = generated_scene(objects, owners)
    learner = Learner(scene, PRESETS["recommended"], seed=seed)
    learner.preclassify(class_priors(scene))
    truth = scene.ground_truth()
    rows = []
    for k in range(questions):
        w, c = time.perf_counter(), time.process_time()
        q = learner.ask()
        ask = (time.perf_counter() - w, time.process_time() - c)
        if q is None:
            break
        before = learner.spec
        w, c = time.perf_counter(), time.process_time()
        learner.tell(q.object_id, truth[q.object_id])
        tell = (time.perf_counter() - w, time.process_time() - c)
        rows.append(
            {
                "answer": k + 1,
                "moved": learner.spec is not before,
                "ask_s": round(ask[0], 3),
                "tell_s": round(tell[0], 3),
                "ask_cpu_s": round(ask[1], 3),
                "tell_cpu_s": round(tell[1], 3),
            }
        )
    return rows


def window(rows: list[dict]) -> list[dict]:
    """The first ``WINDOW`` consecutive answers with the most weight moves among them."""
    if len(rows) <= WINDOW:
        return rows
    starts = range(len(rows) - WINDOW + 1)
    best = max(starts, key=lambda i: (sum(r["moved"] for r in rows[i : i + WINDOW]), -i))
    return rows[best : best + WINDOW]


def summary(rows: list[dict]) -> str:
    wall = [r["ask_s"] + r["tell_s"] for r in rows]
    cpu = [r["ask_cpu_s"] + r["tell_cpu_s"] for r in rows]
    moved = [r["answer"] for r in rows if r["moved"]]
    return (
        f"answers {rows[0]['answer']}-{rows[-1]['answer']} ({len(rows)}), weights moved at "
        f"{moved or 'none'}: ask + tell median {statistics.median(wall):.3f} s, max "
        f"{max(wall):.3f} s (CPU median {statistics.median(cpu):.3f} s, max {max(cpu):.3f} s)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=10_000)
    parser.add_argument("--owners", type=int, default=50)
    parser.add_argument("--questions", type=int, default=40)
    parser.add_argument("--seed", type=int, default=0, help="The learner's seed.")
    parser.add_argument("--json", action="store_true", help="Print every answer's row too.")
    args = parser.parse_args()
    rows = session(args.objects, args.owners, args.questions, args.seed)
    if args.json:
        for row in rows:
            print(json.dumps(row))
    print(
        f"{args.objects} objects, {args.owners} owners, seed {args.seed}, load {os.getloadavg()[0]:.2f}"
    )
    print("window of 12: " + summary(window(rows)))
    print("every answer: " + summary(rows))


if __name__ == "__main__":
    main()

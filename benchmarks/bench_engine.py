"""Speed of the engine: question selection and UPDATE-MODEL at the paper's and larger sizes.

Run:  python benchmarks/bench_engine.py [--repeats 30]
      (on a shared machine: OPENBLAS_NUM_THREADS=1 python benchmarks/bench_engine.py)

Prints medians and 90th percentiles in milliseconds, of wall time and of this process's CPU
time, for:
- ask() with every built-in selector, without and with the elimination prior (strength 3),
  one UPDATE-MODEL after an answer and the ownership read-out, at Experiment 3's size
  (N=48 objects, R=100 particles, L=K=8, 10 answers so far);
- ask + tell together at N=1000 objects, U=20 owners, R=100 (a generated household).

The header gives the load average and the BLAS thread setting: with more runnable processes
than cores, wall times grow and multi-threaded BLAS can spend more than it saves.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from actowl.engine.learner import Learner, LearnerConfig
from actowl.policies.selection import SELECTORS
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

#: Targets from the project's speed issue (median wall ms at N=48, R=100, L=8).
TARGETS = {"paper-ig": 5.0, "exact-ig": 5.0, "lookahead": 20.0, "expected-accuracy": 20.0}


def timed(fn, repeats):
    """Wall and CPU seconds of ``repeats`` calls (after one warm-up call)."""
    fn()
    wall, cpu = [], []
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    return wall, cpu


def report(label, times, target_ms=None):
    wall, cpu = times
    med, p90 = (float(np.percentile(wall, q)) * 1e3 for q in (50, 90))
    cmed, cp90 = (float(np.percentile(cpu, q)) * 1e3 for q in (50, 90))
    verdict = (
        ""
        if target_ms is None
        else f"  (target <= {target_ms:g} ms: {'met' if med <= target_ms else 'MISSED'})"
    )
    print(f"{label:<52} wall {med:7.2f} / {p90:7.2f}   cpu {cmed:7.2f} / {cp90:7.2f}{verdict}")


def learner_with_answers(scene, elimination, answers=10):
    truth = scene.ground_truth()
    learner = Learner(scene, LearnerConfig(selector="exact-ig", elimination=elimination), seed=0)
    for oid in scene.object_ids[:answers]:
        learner.tell(oid, truth[oid])
    return learner


def paper_size(repeats):
    scene = load_scene(bundled_scene_path("exp3-laboratory"))
    plain = learner_with_answers(scene, None)
    print(
        f"N={len(scene.objects)}, R={plain.config.particles}, L={plain.spec.n_concepts}, "
        f"K={plain.spec.n_components}, 10 answers so far; median / p90 in ms"
    )
    elim = learner_with_answers(scene, 3.0)
    for name in SELECTORS:
        for label, learner in (("", plain), (" with elimination", elim)):
            report(
                f"ask(), {name}{label}",
                timed(lambda learner=learner, name=name: learner.ask(name), repeats),
                TARGETS.get(name),
            )
    report("UPDATE-MODEL after one answer", timed(plain.update_model, repeats), 20)
    report("ownership() read-out of every object", timed(plain.ownership, repeats))


def large(repeats):
    data = generate_scene("household", owners=20, objects=1000, seed=0)
    scene = load_scene(data)
    truth = scene.ground_truth()
    learner = Learner(scene, LearnerConfig(selector="exact-ig"), seed=0)
    print(
        f"N={len(scene.objects)}, U={len(scene.owners)}, R={learner.config.particles}, "
        f"L={learner.spec.n_concepts}, K={learner.spec.n_components}"
    )

    def ask_tell():
        q = learner.ask()
        learner.tell(q.object_id, truth[q.object_id])

    report("ask() + tell() together", timed(ask_tell, repeats), 500)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    args = parser.parse_args()
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "unset (OpenBLAS default)")
    print(f"load average {load} on {os.cpu_count()} cores; OPENBLAS_NUM_THREADS={threads}")
    paper_size(args.repeats)
    large(max(3, args.repeats // 5))


if __name__ == "__main__":
    main()

"""Speed of the engine: question selection and UPDATE-MODEL at the paper's and larger sizes.

Run:  python benchmarks/bench_engine.py [--repeats 30]

Prints medians (and the 90th percentile) in milliseconds for:
- ask (exact IG and the paper's IG over every candidate) and one UPDATE-MODEL after an
  answer, at Experiment 3's size (N=48 objects, R=100 particles, L=K=8);
- ask + tell together at N=1000 objects, U=20 owners, R=100 (a generated household).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from actowl.engine.learner import Learner, LearnerConfig
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene


def timed(fn, repeats):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def report(label, seconds, target_ms=None):
    med = statistics.median(seconds) * 1e3
    p90 = float(np.percentile(seconds, 90)) * 1e3
    verdict = (
        ""
        if target_ms is None
        else (f"  (target ≤ {target_ms:g} ms: {'met' if med <= target_ms else 'MISSED'})")
    )
    print(f"{label:<58} median {med:8.2f} ms   p90 {p90:8.2f} ms{verdict}")


def paper_size(repeats):
    scene = load_scene(bundled_scene_path("exp3-laboratory"))
    truth = scene.ground_truth()
    learner = Learner(scene, LearnerConfig(selector="exact-ig"), seed=0)
    for oid in scene.object_ids[:10]:
        learner.tell(oid, truth[oid])
    print(
        f"N={len(scene.objects)}, R={learner.config.particles}, L={learner.spec.n_concepts}, "
        f"K={learner.spec.n_components}, 10 answers so far"
    )
    report("ask(), exact IG over every candidate", timed(learner.ask, repeats), 5)
    report("ask(), the paper's IG (J=10)", timed(lambda: learner.ask("paper-ig"), repeats))
    report(
        "ask(), look-ahead (entropy of every owner marginal)",
        timed(lambda: learner.ask("lookahead"), repeats),
        20,
    )
    report(
        "ask(), hybrid (exact IG + chance the guess is wrong)",
        timed(lambda: learner.ask("hybrid"), repeats),
    )
    report("UPDATE-MODEL after one answer", timed(learner.update_model, repeats), 20)
    report("ownership() read-out of every object", timed(learner.ownership, repeats))
    elim = Learner(scene, LearnerConfig(selector="exact-ig", elimination=3.0), seed=0)
    for oid in scene.object_ids[:10]:
        elim.tell(oid, truth[oid])
    report(
        "ask(), look-ahead with the elimination prior",
        timed(lambda: elim.ask("lookahead"), repeats),
        20,
    )
    report(
        "ask(), expected-accuracy with the elimination prior",
        timed(lambda: elim.ask("expected-accuracy"), repeats),
        20,
    )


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
    paper_size(args.repeats)
    large(max(3, args.repeats // 5))


if __name__ == "__main__":
    main()

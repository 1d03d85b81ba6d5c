"""Speed of the engine: question selection and UPDATE-MODEL at the paper's and larger sizes.

Run:  python benchmarks/bench_engine.py [--repeats 30]
      (on a shared machine: OPENBLAS_NUM_THREADS=1 python benchmarks/bench_engine.py)

Prints medians and 90th percentiles in milliseconds, of wall time and of this process's CPU
time, and the medians of the kernel's share of that CPU time (``sys``) and of the minor page
faults per call (memory the allocator mapped afresh), for:
- ask() with every built-in selector, without and with the elimination prior (strength 3),
  one UPDATE-MODEL after an answer and the ownership read-out, at Experiment 3's size
  (N=48 objects, R=100 particles, L=K=8, 10 answers so far);
- tell() of a first answer with the paper's and the recommended settings (hybrid, weights
  auto, elimination 3, calibration deviation; the median over the next answers), and every
  relearning step on its own: the weight relearning, the reliability EM and the calibration
  EM;
- ask + tell together at N=1000 objects, U=20 owners, R=100 (a generated household).

The header gives the load average and the BLAS thread setting: with more runnable processes
than cores, wall times grow and multi-threaded BLAS can spend more than it saves. Targets are
judged on the median CPU time, the figure a shared machine inflates least (on a quiet one
wall and CPU agree).
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

from actowl.engine.learner import Learner, LearnerConfig
from actowl.engine.settings import PRESETS
from actowl.policies.calibration import deviation_rate
from actowl.policies.relevance import learn_weights
from actowl.policies.selection import SELECTORS
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

#: Targets from the project's speed issue (median wall ms at N=48, R=100, L=8).
TARGETS = {"paper-ig": 5.0, "exact-ig": 5.0, "lookahead": 20.0, "expected-accuracy": 20.0}
TELL_TARGET = 20.0


def load_header():
    """The load average and the BLAS thread setting, the first line of a speed report."""
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "unset (OpenBLAS default)")
    return f"load average {load} on {os.cpu_count()} cores; OPENBLAS_NUM_THREADS={threads}"


def timed_each(calls):
    """Wall seconds, CPU seconds, the kernel's share of the CPU seconds and the minor page
    faults of each call in ``calls`` (no warm-up: every call is new work)."""
    wall, cpu, kernel, faults = [], [], [], []
    for fn in calls:
        r0 = resource.getrusage(resource.RUSAGE_SELF)
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
        r1 = resource.getrusage(resource.RUSAGE_SELF)
        kernel.append(r1.ru_stime - r0.ru_stime)
        faults.append(r1.ru_minflt - r0.ru_minflt)
    return wall, cpu, kernel, faults


def timed(fn, repeats):
    """:func:`timed_each` of ``repeats`` calls of ``fn`` (after one warm-up call)."""
    fn()
    return timed_each([fn] * repeats)


def report(label, times, target_ms=None):
    wall, cpu, kernel, faults = times
    med, p90 = (float(np.percentile(wall, q)) * 1e3 for q in (50, 90))
    cmed, cp90 = (float(np.percentile(cpu, q)) * 1e3 for q in (50, 90))
    verdict = (
        ""
        if target_ms is None
        else f"  (target <= {target_ms:g} ms: {'met' if cmed <= target_ms else 'MISSED'})"
    )
    sys_ms, flt = float(np.median(kernel)) * 1e3, float(np.median(faults))
    print(
        f"{label:<52} wall {med:7.2f} / {p90:7.2f}   cpu {cmed:7.2f} / {cp90:7.2f}"
        f"   sys {sys_ms:6.2f}  faults {flt:6.0f}{verdict}"
    )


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
    report("UPDATE-MODEL after one answer", timed(plain.update_model, repeats), TELL_TARGET)
    report("ownership() read-out of every object", timed(plain.ownership, repeats))
    tells(scene, repeats)


def tells(scene, repeats):
    """tell() of first answers, per preset, and the relearning steps on their own."""
    truth = scene.ground_truth()
    n_tells = min(repeats, len(scene.object_ids) - 11)
    for preset in ("paper", "recommended"):
        learner = Learner(scene, PRESETS[preset], seed=0)
        for oid in scene.object_ids[:10]:
            learner.tell(oid, truth[oid])
        learner.tell(scene.object_ids[10], truth[scene.object_ids[10]])  # warm-up
        todo = scene.object_ids[11 : 11 + n_tells]
        calls = [lambda oid=oid, lr=learner: lr.tell(oid, truth[oid]) for oid in todo]
        report(f"tell() of a first answer, {preset} settings", timed_each(calls), TELL_TARGET)
    spec, state, obs = learner.spec, learner.state, learner.observations()
    answered = np.array([scene.index_of(o) for o in learner.answers], dtype=int)
    start = np.concatenate([[spec.w_position], spec.block_weights])
    report(
        f"weight relearning (learn_weights, {answered.size} answers)",
        timed(lambda: learn_weights(spec, state, obs, answered, start=start), repeats),
    )
    doubting = Learner(scene, PRESETS["recommended"].with_changes(reliability="learn"), seed=0)
    for oid in learner.answers:
        doubting.tell(oid, truth[oid])
    d_state, d_obs = doubting.state, doubting.observations()
    report(
        f"reliability EM (reliability=learn, {len(learner.answers)} answers)",
        timed(lambda: doubting._learn_reliability(d_state, d_obs), repeats),
    )
    record = learner.prequential
    top = np.array([p[3] for p in record])
    right = np.array([p[4] for p in record], dtype=bool)
    words = len(scene.answer_words)
    report(
        f"calibration EM (deviation_rate, {top.size} predictions)",
        timed(lambda: deviation_rate(top, right, words), repeats),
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
    print(load_header())
    paper_size(args.repeats)
    large(max(3, args.repeats // 5))


if __name__ == "__main__":
    main()

"""How ask and tell grow with the number of objects N and of particles R, and their memory.

Each point runs in a fresh process: a generated household (``actowl generate --owners U
--objects N``), the learner with the recommended settings (hybrid selector, weights auto,
elimination 3, calibration deviation) or the paper's, the language's shared/owned
pre-classification, then ``--steps`` questions answered by the ground truth. Printed per
point: the median ask and tell (ms), the relearning steps timed on their own after each
answer — the weight learning (``learn_weights``), the calibration EM (``deviation_rate``) and
the read-out (``owner_marginals``) — and the peak resident memory of the process (MiB).

    python benchmarks/bench_scale.py                          # the N sweep and the R sweep
    python benchmarks/bench_scale.py --n 10000 --r 100        # one point
    python benchmarks/bench_scale.py --plot docs/results/speed/scale.png

The plot needs the JSON lines the sweep writes (``--out``, default
docs/results/speed/scale.jsonl).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

N_SWEEP = (50, 200, 1000, 3000, 10000)
R_SWEEP = (30, 100, 300, 1000)
R_SWEEP_N = 1000
OWNERS = 50
DEFAULT_OUT = Path("docs/results/speed/scale.jsonl")


def measure(n: int, r: int, owners: int, steps: int, preset: str) -> dict:
    """One point, in this process."""
    import numpy as np

    from actowl.core.predictive import owner_marginals
    from actowl.engine.learner import Learner, LearnerConfig
    from actowl.experiments.simulation import class_priors
    from actowl.policies.calibration import deviation_rate
    from actowl.policies.relevance import learn_weights
    from actowl.scenes.generate import generate_scene
    from actowl.scenes.scene import load_scene

    scene = load_scene(generate_scene("household", owners=owners, objects=n, seed=0))
    if preset == "recommended":
        config = LearnerConfig(
            particles=r,
            selector="hybrid",
            weights="auto",
            elimination=3.0,
            calibration="deviation",
        )
    else:
        config = LearnerConfig(particles=r)
    t0 = time.perf_counter()
    learner = Learner(scene, config, seed=0)
    learner.preclassify(class_priors(scene))
    build = time.perf_counter() - t0
    truth = scene.ground_truth()
    ask, tell, relearn, em, readout = [], [], [], [], []
    for _ in range(steps):
        t = time.perf_counter()
        q = learner.ask()
        ask.append(time.perf_counter() - t)
        assert q is not None
        t = time.perf_counter()
        learner.tell(q.object_id, truth[q.object_id])
        tell.append(time.perf_counter() - t)
        spec, state, obs = learner.spec, learner.state, learner.observations()
        answered = np.array([scene.index_of(o) for o in learner.answers], dtype=int)
        if spec.block_weights is not None:
            start = np.concatenate([[spec.w_position], spec.block_weights])
            t = time.perf_counter()
            learn_weights(spec, state, obs, answered, start=start)
            relearn.append(time.perf_counter() - t)
        t = time.perf_counter()
        owner_marginals(spec, state, obs)
        readout.append(time.perf_counter() - t)
        if config.calibration == "deviation":
            record = learner.prequential
            t = time.perf_counter()
            deviation_rate(
                np.array([p[3] for p in record]),
                np.array([p[4] for p in record], dtype=bool),
                len(scene.answer_words),
            )
            em.append(time.perf_counter() - t)
    ms = lambda v: round(1000 * statistics.median(v), 2) if v else None  # noqa: E731
    return {
        "preset": preset,
        "n": n,
        "r": r,
        "owners": owners,
        "steps": steps,
        "build_s": round(build, 2),
        "ask_ms": ms(ask[1:] or ask),
        "tell_ms": ms(tell[1:] or tell),
        "relearn_weights_ms": ms(relearn[1:] or relearn),
        "calibration_em_ms": ms(em[1:] or em),
        "owner_marginals_ms": ms(readout[1:] or readout),
        "peak_mib": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "load": round(os.getloadavg()[0], 2),
    }


def run_point(n: int, r: int, owners: int, steps: int, preset: str) -> dict:
    """One point in a fresh process (its peak memory is its own)."""
    cmd = [sys.executable, __file__, "--one", f"{n},{r},{owners},{steps},{preset}"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for col, (key, other, fixed) in enumerate((("n", "r", 100), ("r", "n", R_SWEEP_N))):
        sweep = sorted(
            (x for x in rows if x[other] == fixed and x["preset"] == "recommended"),
            key=lambda x: x[key],
        )
        xs = [x[key] for x in sweep]
        ax = axes[0, col]
        for name, label in (
            ("ask_ms", "ask"),
            ("tell_ms", "tell"),
            ("relearn_weights_ms", "weight relearning"),
        ):
            ax.plot(xs, [x[name] for x in sweep], marker="o", label=label)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylabel("median time (ms)")
        ax.set_title(f"recommended settings, {'R = 100' if key == 'n' else f'N = {R_SWEEP_N}'}")
        ax.legend()
        ax.grid(True, which="both", alpha=0.3)
        ax = axes[1, col]
        ax.plot(xs, [x["peak_mib"] for x in sweep], marker="o", color="C3")
        ax.set_xscale("log")
        ax.set_ylabel("peak resident memory (MiB)")
        ax.set_xlabel("objects N" if key == "n" else "particles R")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"ask, tell and memory on generated households ({OWNERS} owners)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--one", help=argparse.SUPPRESS)
    parser.add_argument("--n", type=int, help="One point: objects N.")
    parser.add_argument("--r", type=int, default=100, help="Particles R for one point.")
    parser.add_argument("--owners", type=int, default=OWNERS)
    parser.add_argument("--steps", type=int, default=6, help="Questions per point.")
    parser.add_argument("--preset", default="recommended", choices=("recommended", "paper"))
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--plot", type=Path, help="Draw the PNG from --out and stop.")
    args = parser.parse_args()
    if args.one:
        n, r, owners, steps, preset = args.one.split(",")
        print(json.dumps(measure(int(n), int(r), int(owners), int(steps), preset)))
        return
    if args.plot:
        rows = [json.loads(line) for line in args.out.read_text().splitlines() if line]
        plot(rows, args.plot)
        print(f"wrote {args.plot}")
        return
    points = (
        [(args.n, args.r)]
        if args.n
        else [(n, 100) for n in N_SWEEP] + [(R_SWEEP_N, r) for r in R_SWEEP if r != 100]
    )
    print(
        f"{'preset':12s} {'N':>6s} {'R':>5s} {'ask ms':>8s} {'tell ms':>8s} {'weights ms':>10s} "
        f"{'EM ms':>7s} {'read-out ms':>11s} {'peak MiB':>9s} {'load':>5s}"
    )
    rows = []
    for n, r in points:
        row = run_point(n, r, args.owners, args.steps, args.preset)
        rows.append(row)
        print(
            f"{row['preset']:12s} {n:6d} {r:5d} {row['ask_ms']:8.1f} {row['tell_ms']:8.1f} "
            f"{row['relearn_weights_ms'] or 0:10.1f} {row['calibration_em_ms'] or 0:7.2f} "
            f"{row['owner_marginals_ms']:11.1f} {row['peak_mib']:9.1f} {row['load']:5.2f}",
            flush=True,
        )
    if not args.n:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text("".join(json.dumps(x) + "\n" for x in rows))


if __name__ == "__main__":
    main()

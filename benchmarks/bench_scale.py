"""How ask and tell grow with the number of objects N and of particles R, and their memory.

Each point runs in a fresh process: a generated household (``actowl generate --owners U
--objects N``), the learner with the recommended settings (hybrid selector, weights auto,
elimination 3, calibration deviation) or the paper's, the language's shared/owned
pre-classification, then ``--steps`` questions answered by the ground truth. Printed per
point: the median ask and tell (ms), the hybrid selector's utilities timed on their own after
each ask, on the rows ask gives it (the rest of ask is the candidates' answer predictive), the
relearning steps timed on their own after each answer — the weight learning
(``learn_weights``), the calibration EM (``deviation_rate``) and the read-out of every object
(``owner_marginals``) — how many of the answers moved the learned weights (above 200 objects
such a tell reweights the particles to the new weights, and rebuilds them from every
observation only when that collapses them in a scene of at most 2 000 objects,
docs/method.md), and the peak resident memory of the process (MiB). The JSON row also holds
every ask's, tell's and ask + tell's CPU ms (and wall ms) and, per ask, the candidates and the kinds
of alike candidates whose predictive is computed once (``predictive.distinct_objects``), and
the answered objects (answers and pseudo-answers) and their kinds in the read-out, and the
seconds the generated scene took to generate and load (``generate_s``).

    python benchmarks/bench_scale.py                          # the N sweep and the R sweep
    python benchmarks/bench_scale.py --n 10000 --r 100        # one point (--json: its row)
    python benchmarks/bench_scale.py --n 10000 --steps 12 --warmup 24 --json  # mid-session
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


def generated_scene(n: int, owners: int):
    """A generated household of ``n`` objects, loaded (and validated) as any scene is."""
    from actowl.scenes.generate import generate_scene
    from actowl.scenes.scene import load_scene

    return load_scene(generate_scene("household", owners=owners, objects=n, seed=0))


def measure(
    n: int,
    r: int,
    owners: int,
    steps: int,
    preset: str,
    scene_name: str = "",
    seed: int = 0,
    warmup: int = 0,
) -> dict:
    """One point, in this process (a bundled scene instead of a generated one if named);
    ``seed`` is the learner's, and ``warmup`` questions are answered before the timed ones."""
    import numpy as np

    from actowl.core.predictive import (
        answer_predictive,
        answer_predictive_by_kind,
        distinct_objects,
        owner_marginals,
    )
    from actowl.engine.learner import Learner, LearnerConfig
    from actowl.experiments.simulation import class_priors
    from actowl.policies.calibration import deviation_rate
    from actowl.policies.relevance import learn_weights
    from actowl.policies.selection import SelectionContext, get_selector
    from actowl.scenes.scene import load_scene

    generate = None
    if scene_name:
        from actowl.scenes.bundled import bundled_scene_path

        scene = load_scene(bundled_scene_path(scene_name))
        n, owners = len(scene.objects), len(scene.owners)
    else:
        t0 = time.perf_counter()
        scene = generated_scene(n, owners)
        generate = round(time.perf_counter() - t0, 3)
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
    learner = Learner(scene, config, seed=seed)
    learner.preclassify(class_priors(scene))
    build = time.perf_counter() - t0
    truth = scene.ground_truth()
    for _ in range(warmup):  # a session under way: later answers name owners named before
        q = learner.ask()
        assert q is not None
        learner.tell(q.object_id, truth[q.object_id])
    times: dict[str, list[tuple[float, float]]] = {
        k: []
        for k in (
            "ask",
            "selector",
            "tell",
            "relearn_weights",
            "calibration_em",
            "owner_marginals",
        )
    }

    kernel: dict[str, list[float]] = {k: [] for k in times}

    def timed(key, fn, *a, **kw):
        w, c = time.perf_counter(), time.process_time()
        k = resource.getrusage(resource.RUSAGE_SELF).ru_stime
        out = fn(*a, **kw)
        times[key].append((time.perf_counter() - w, time.process_time() - c))
        kernel[key].append(resource.getrusage(resource.RUSAGE_SELF).ru_stime - k)
        return out

    moved: list[bool] = []
    kinds_seen: tuple[list[int], list[int], list[int], list[int]] = ([], [], [], [])
    for _ in range(steps):
        idx = np.array([scene.index_of(o) for o in learner.candidates()], dtype=int)
        obs = learner.current_observations
        alike = distinct_objects(learner.spec, learner.state, obs, idx)
        kinds_seen[0].append(int(idx.size))
        kinds_seen[1].append(int(idx.size if alike is None else alike[0].size))
        # the answered objects (answers and pseudo-answers) and their kinds in the read-out
        answered = np.flatnonzero(obs.answers >= 0)
        alike = distinct_objects(learner.spec, learner.state, obs, answered, answered=True)
        kinds_seen[2].append(int(answered.size))
        kinds_seen[3].append(int(answered.size if alike is None else alike[0].size))
        q = timed("ask", learner.ask)
        assert q is not None
        # then the selector's utilities on their own, in the same state and on the rows ask
        # gives it (hybrid: exact IG plus the chance the current guess is wrong, one row per
        # kind of alike candidates); the rest of ask is the predictive
        if config.selector == "hybrid":
            idx = np.array([scene.index_of(o) for o in learner.candidates()], dtype=int)
            spec, state, obs = learner.spec, learner.state, learner._obs
            by_kind = answer_predictive_by_kind(spec, state, obs, idx)
            pred, kinds = by_kind or (answer_predictive(spec, state, obs, idx), None)
            context = SelectionContext(idx, pred, state.weights(), kinds=kinds)
            timed("selector", get_selector("hybrid").utilities, None, context)
            del pred, by_kind, context
        before = learner.spec
        timed("tell", learner.tell, q.object_id, truth[q.object_id])
        # the weights moved: on the incremental path tell then rebuilds from every observation
        moved.append(learner.spec is not before)
        spec, state, obs = learner.spec, learner.state, learner.observations()
        answered = np.array([scene.index_of(o) for o in learner.answers], dtype=int)
        if spec.block_weights is not None:
            start = np.concatenate([[spec.w_position], spec.block_weights])
            timed("relearn_weights", learn_weights, spec, state, obs, answered, start=start)
        timed("owner_marginals", owner_marginals, spec, state, obs)
        if config.calibration == "deviation":
            record = learner.prequential
            timed(
                "calibration_em",
                deviation_rate,
                np.array([p[3] for p in record]),
                np.array([p[4] for p in record], dtype=bool),
                len(scene.answer_words),
            )

    def ms(key: str, which: int) -> float | None:
        v = [t[which] for t in times[key]]
        v = v[1:] or v  # the first call warms caches
        return round(1000 * statistics.median(v), 2) if v else None

    row = {
        "preset": preset,
        "scene": scene.name,
        "n": n,
        "r": r,
        "owners": owners,
        "steps": steps,
        "seed": seed,
        "warmup": warmup,
        "generate_s": generate,
        "build_s": round(build, 2),
        "weights_moved": sum(moved),
        "weights_moved_each": moved,
    }
    for key in times:
        row[f"{key}_ms"] = ms(key, 0)
        row[f"{key}_cpu_ms"] = ms(key, 1)
    # every tell (weights_moved_each says which moved the weights), ask, and the two together
    row["tell_each_cpu_ms"] = [round(1000 * t[1], 1) for t in times["tell"]]
    row["ask_each_cpu_ms"] = [round(1000 * t[1], 1) for t in times["ask"]]
    both = [(a[0] + t[0], a[1] + t[1]) for a, t in zip(times["ask"], times["tell"], strict=True)]
    row["ask_tell_each_ms"] = [round(1000 * w, 1) for w, _ in both]
    row["ask_tell_each_cpu_ms"] = [round(1000 * c, 1) for _, c in both]
    # the part of each ask's CPU time spent in the kernel (page faults of fresh arrays)
    row["ask_each_kernel_ms"] = [round(1000 * t, 1) for t in kernel["ask"]]
    # candidates, and how many kinds of alike candidates the predictive computed, per ask
    row["candidates_each"] = kinds_seen[0]
    row["kinds_each"] = kinds_seen[1]
    row["answered_each"] = kinds_seen[2]
    row["answered_kinds_each"] = kinds_seen[3]
    return {
        **row,
        "peak_mib": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
        "load": round(os.getloadavg()[0], 2),
    }


def run_point(
    n: int,
    r: int,
    owners: int,
    steps: int,
    preset: str,
    scene: str = "",
    seed: int = 0,
    warmup: int = 0,
) -> dict:
    """One point in a fresh process (its peak memory is its own)."""
    point = f"{n},{r},{owners},{steps},{preset},{scene},{seed},{warmup}"
    cmd = [sys.executable, __file__, "--one", point]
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
            ("ask_cpu_ms", "ask"),
            ("tell_cpu_ms", "tell"),
            ("relearn_weights_cpu_ms", "weight relearning"),
            ("owner_marginals_cpu_ms", "read-out of every object"),
        ):
            ax.plot(xs, [x[name] for x in sweep], marker="o", label=label)
        if key == "n":
            ax.axhline(1000, color="grey", linestyle=":", label="1 s (ask + tell target)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylabel("median CPU time per call (ms)")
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
    parser.add_argument("--scene", default="", help="A bundled scene instead of a generated one.")
    parser.add_argument("--seed", type=int, default=0, help="The learner's seed.")
    parser.add_argument(
        "--warmup", type=int, default=0, help="Questions answered before the timed ones."
    )
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--plot", type=Path, help="Draw the PNG from --out and stop.")
    parser.add_argument("--json", action="store_true", help="Print each point's JSON row too.")
    args = parser.parse_args()
    if args.one:
        n, r, owners, steps, preset, scene, seed, warmup = args.one.split(",")
        row = measure(
            int(n), int(r), int(owners), int(steps), preset, scene, int(seed), int(warmup)
        )
        print(json.dumps(row))
        return
    if args.plot:
        rows = [json.loads(line) for line in args.out.read_text().splitlines() if line]
        plot(rows, args.plot)
        print(f"wrote {args.plot}")
        return
    points = (
        [(args.n or 0, args.r)]
        if args.n or args.scene
        else [(n, 100) for n in N_SWEEP] + [(R_SWEEP_N, r) for r in R_SWEEP if r != 100]
    )
    print("median ms per call, wall / CPU of the process (the CPU figure is what a busy machine")
    print("inflates least); weights, EM and read-out are timed on their own after each answer")
    print(
        f"{'preset':12s} {'N':>6s} {'R':>5s} {'ask':>13s} {'tell':>13s} {'weights':>13s} "
        f"{'EM':>11s} {'read-out':>13s} {'moved':>7s} {'peak MiB':>9s} {'load':>5s}"
    )
    rows = []
    sweep = not (args.n or args.scene)
    if sweep:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text("")
    for n, r in points:
        row = run_point(
            n, r, args.owners, args.steps, args.preset, args.scene, args.seed, args.warmup
        )
        n = row["n"]
        rows.append(row)
        if sweep:  # written as it goes: a long sweep keeps what it measured
            with args.out.open("a") as fh:
                fh.write(json.dumps(row) + "\n")
        pair = lambda k, row=row: f"{row[k + '_ms'] or 0:6.1f}/{row[k + '_cpu_ms'] or 0:6.1f}"  # noqa: E731
        print(
            f"{row['preset']:12s} {n:6d} {r:5d} {pair('ask')} {pair('tell')} "
            f"{pair('relearn_weights')} {pair('calibration_em')[2:]} {pair('owner_marginals')} "
            f"{row['weights_moved']:3d}/{row['steps']:<3d} {row['peak_mib']:9.1f} {row['load']:5.2f}",
            flush=True,
        )
        if args.json:
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()

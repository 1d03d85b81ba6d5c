"""ask() with the look-ahead selectors under the elimination prior: the claim path against the
table path, interleaved call by call in one process.

Run:  OPENBLAS_NUM_THREADS=1 python benchmarks/bench_lookahead.py [--repeats 40]

At Experiment 3's size (N=48 objects, R=100 particles, L=8, 10 answers so far, elimination
strength 3, as in bench_engine.py) every call of ``ask("lookahead")`` and
``ask("expected-accuracy")`` is timed twice in alternation: once as the learner builds it
(the look-ahead model carries (β, s), so :func:`actowl.policies.selection.lookahead_gain`
sums over particles) and once with the model's ``elimination`` removed, which makes
``lookahead_gain`` recompute the table after every (particle, concept, answer) and sum over
(particle, concept) pairs — the algorithm that ran before the claim path. Both give the same
utilities up to rounding (tests/test_lookahead.py). Alternating the two in one process lets
them share the machine's load; the header gives the load average. Prints the median and
10th percentile of this process's CPU time per call, in milliseconds, and the median of the
per-pair ratio.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np
from bench_engine import learner_with_answers, load_header

from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=40)
    args = parser.parse_args()
    print(load_header())
    scene = load_scene(bundled_scene_path("exp3-laboratory"))
    learner = learner_with_answers(scene, 3.0)
    claims = learner._lookahead

    def tables(idx, q_cand=None):
        return replace(claims(idx, q_cand), elimination=None)

    print("N=48, R=100, L=8, elimination 3, 10 answers; CPU ms per ask(): median (p10)")
    for name in ("lookahead", "expected-accuracy"):
        times: dict[str, list[float]] = {"claims": [], "tables": []}
        for k in range(args.repeats + 2):  # two warm-up rounds
            for which in ("tables", "claims") if k % 2 else ("claims", "tables"):
                learner._lookahead = claims if which == "claims" else tables
                c0 = time.process_time()
                learner.ask(name)
                if k >= 2:
                    times[which].append(time.process_time() - c0)
        learner._lookahead = claims
        new, old = (np.array(times[w]) * 1e3 for w in ("claims", "tables"))
        print(
            f"ask(), {name} with elimination: table path {np.median(old):6.2f} "
            f"({np.percentile(old, 10):6.2f}), claim path {np.median(new):6.2f} "
            f"({np.percentile(new, 10):6.2f}), median ratio {np.median(new / old):.2f}"
        )


if __name__ == "__main__":
    main()

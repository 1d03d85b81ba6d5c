"""The weight relearning against its former formula: do both choose the same weights?

Run:  python benchmarks/relearn_equivalence.py [--answers 40] [--seeds 3]

``learn_weights`` scores the moves of one coordinate together, from the other coordinates'
logits summed once (``policies/relevance.py``); before, every move recomputed the whole
logits and two logsumexps over the concepts (``former_learn_weights`` below, kept here as the
reference). The sums run in another order, so the scores differ in their last bits. On the
bundled scenes and a generated 120-object household, with one answer in five wrong, after
every answer from the third on and from three starting points (the paper's 1, the current
weights, a random point of the grid), the script prints how many relearnings chose the same
weights, the largest score difference and both CPU times.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import time
from functools import cache
from pathlib import Path

import numpy as np

from actowl.core.filter import logsumexp
from actowl.engine.learner import Learner
from actowl.engine.settings import PRESETS
from actowl.policies.relevance import GRID, learn_weights
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]


def former_score(weights, terms, particle_weights):
    """The score as it was computed before: the whole logits and two logsumexps per move."""
    base, t_pos, t_blocks, log_answer = terms
    logits = base + weights[0] * t_pos + np.einsum("ralb,b->ral", t_blocks, weights[1:])
    logq = logits - logsumexp(logits, axis=2, keepdims=True)
    per_particle = logsumexp(logq + log_answer, axis=2)
    per_object = logsumexp(
        per_particle + np.log(np.maximum(particle_weights, 1e-300))[:, None], axis=0
    )
    return float(per_object.sum())


@cache
def _plain_coordinate_ascent():
    """The test suite's coordinate ascent with one score per move (tests/test_relevance.py),
    loaded from its file, so the script and the test run the same loop."""
    sys.path.insert(0, str(ROOT / "tests"))  # the test module imports its reference helpers
    spec = importlib.util.spec_from_file_location(
        "relevance_tests", ROOT / "tests" / "test_relevance.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.plain_coordinate_ascent


def former_learn_weights(spec, state, obs, answered, start):
    """Coordinate ascent as it ran before: one former score per move, in grid order."""
    return _plain_coordinate_ascent()(spec, state, obs, answered, start, score=former_score)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--answers", type=int, default=40)
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    scenes = [
        load_scene(bundled_scene_path(n))
        for n in ("exp3-laboratory", "exp1-small-house", "exp2-small-house")
    ]
    scenes.append(load_scene(generate_scene("household", owners=6, objects=120, seed=3)))
    cases = same = 0
    largest = 0.0
    cpu_new = cpu_old = 0.0
    for scene in scenes:
        truth = scene.ground_truth()
        for seed in range(args.seeds):
            rng = np.random.default_rng(seed)
            ids = list(scene.object_ids)
            rng.shuffle(ids)
            learner = Learner(scene, PRESETS["recommended"], seed=seed)
            for k, oid in enumerate(ids[: args.answers]):
                wrong = rng.random() < 0.2
                learner.tell(oid, rng.choice(list(scene.owners)) if wrong else truth[oid])
                if k < 2:
                    continue
                spec, state, obs = learner.spec, learner.state, learner.observations()
                answered = np.array([scene.index_of(o) for o in learner.answers], dtype=int)
                assert spec.block_weights is not None
                starts = (
                    np.ones(1 + spec.block_weights.size),
                    np.concatenate([[spec.w_position], spec.block_weights]),
                    rng.choice(GRID, size=1 + spec.block_weights.size),
                )
                for start in starts:
                    c0 = time.process_time()
                    old = former_learn_weights(spec, state, obs, answered, start)
                    c1 = time.process_time()
                    new = learn_weights(spec, state, obs, answered, start=start)
                    cpu_old += c1 - c0
                    cpu_new += time.process_time() - c1
                    cases += 1
                    same += bool(np.array_equal(old[0], new[0]))
                    if not np.isnan(old[1]):
                        largest = max(largest, abs(old[1] - new[1]))
    print(
        f"same weights in {same} of {cases} relearnings; largest score difference "
        f"{largest:.1e} nats; CPU {cpu_old:.2f} s before, {cpu_new:.2f} s now"
    )


if __name__ == "__main__":
    main()

"""Per-question cost of the kinds selector (``Learner.ask_question``) at 48 and 10 000 objects.

A generated household with the paper's size (48 objects, 4 owners) and a building (10 000
objects, 20 owners); after the pre-classification and a few answers from the ground truth,
the median wall time of ``ask_question`` over several questions (each answered):

    python benchmarks/kinds_speed.py
    python benchmarks/kinds_speed.py --sizes 48 --repeats 20
"""

from __future__ import annotations

import argparse
import statistics
import time

from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.experiments.simulation import class_priors
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import load_scene

KINDS = Settings(
    selector="epig", weights="auto", elimination=3.0, calibration="deviation",
    kinds="whose,confirm-owner,which-mine,same-owner", stop_level=0.9,
)  # fmt: skip


def measure(objects: int, owners: int, repeats: int, seed: int) -> list[float]:
    scene = load_scene(
        generate_scene("household", owners=owners, objects=objects, seed=seed, name="speed")
    )
    truth = scene.ground_truth()
    learner = Learner(scene, KINDS, seed)
    learner.preclassify(class_priors(scene))
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        q = learner.ask_question()
        times.append(time.perf_counter() - t0)
        if q is None:
            break
        said = [truth[o] for o in q.objects]
        if q.kind == "whose":
            reply = said[0]
        elif q.kind == "which-mine":
            reply = [o for o, w in zip(q.objects, said, strict=True) if w == q.word]
        elif q.kind == "confirm-owner":
            reply = "yes" if said[0] == q.word else "no"
        else:
            reply = "same" if said[0] == q.word else "different"
        learner.tell_reply(q, reply)
    return times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", default="48,10000")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print("| objects | owners | questions | median s per question | max s |")
    print("|---:|---:|---:|---:|---:|")
    for n in (int(x) for x in args.sizes.split(",")):
        owners = 4 if n <= 100 else 20
        t = measure(n, owners, args.repeats, args.seed)
        print(f"| {n} | {owners} | {len(t)} | {statistics.median(t):.4f} | {max(t):.4f} |")


if __name__ == "__main__":
    main()

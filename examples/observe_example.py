"""Write the example of ``actowl observe``: a small home and a bag of one robot pass.

``examples/observe-home.yaml`` is a generated household of 12 objects and 3 owners. The bag
``examples/observe-bag/`` (rosbag2, MCAP storage) holds one pass of a simulated robot through
that home after someone carried one object to another room and left a 13th object (not in the
scene) in the house, with the detector's noise (sigma 0.1 m), misses (5 %) and false
positives (2 %), and hanako standing by one of her objects for 12 seconds
(/humans/persons/hanako/pose). Run from the repository's root:

    python examples/observe_example.py
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from actowl.observe.simulate import START, Sensor, World, one_pass, visits
from actowl.observe.writers import write_bag
from actowl.scenes.generate import generate_scene, write_scene

HERE = Path(__file__).resolve().parent


def main() -> None:
    data = generate_scene("household", owners=3, objects=13, seed=5, name="observed-home")
    extra = data["objects"].pop()  # the robot finds it; the scene does not list it
    write_scene(data, HERE / "observe-home.yaml")
    rng = np.random.default_rng(0)
    world = World.of({**data, "objects": [*data["objects"], extra]}, rng, 0)
    world.move(rng, 1 / 13)
    items = [f for f, _ in one_pass(world, rng, Sensor(window=6, views=4), START)]
    owned = {i: o["owner"] for i, o in enumerate(data["objects"]) if o.get("owner") == "hanako"}
    t = items[-1].time + 1.0
    people = [p for p, _ in visits(world, rng, owned, t, per_person=1, stay=12.0)]
    bag = HERE / "observe-bag"
    shutil.rmtree(bag, ignore_errors=True)
    write_bag(bag, [*items, *people], storage="mcap", topic="/robot/detections")


if __name__ == "__main__":
    main()

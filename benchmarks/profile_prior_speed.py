"""The rules backend's owner prior at building scale: 1 000 objects and 20 owners
(docs/profiles.md; target ≤ 1 s).

The scene is ``generate_scene("household", objects=1000, profiles="informative")`` with its
owners replaced by 20 people, each with one of the profile table's roles (two people per
role), the owned objects dealt to them in turn. Printed: the time of the first prior (an
empty cache: one product per (class, profile)), of the same prior asked again (every product
from the cache), the number of objects with a prior and the cache's size. The best of
``--repeats`` runs is reported (each run starts from an empty cache).

    python benchmarks/profile_prior_speed.py
"""

from __future__ import annotations

import argparse
import time

from actowl.language import profiles as pr
from actowl.scenes.generate import generate_scene, profile_roles
from actowl.scenes.scene import scene_from_data


def building(objects: int, owners: int, seed: int):
    data = generate_scene(
        "household", owners=10, objects=objects, seed=seed, profiles="informative"
    )
    names = [f"p{j}" for j in range(owners)]
    roles = profile_roles()
    data["owners"] = names
    data["profiles"] = {u: {"role": roles[j % len(roles)]} for j, u in enumerate(names)}
    owned = [o for o in data["objects"] if o["owner"] != "shared"]
    for j, o in enumerate(owned):
        o["owner"] = names[j % owners]
    data.pop("groups", None)
    return scene_from_data(data)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=1000)
    ap.add_argument("--owners", type=int, default=20)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    scene = building(args.objects, args.owners, args.seed)
    first, again = [], []
    for _ in range(args.repeats):
        pr._ratio.cache_clear()
        t0 = time.perf_counter()
        prior = pr.object_prior(scene, pr.rules_prior(scene))
        first.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        pr.object_prior(scene, pr.rules_prior(scene))
        again.append(time.perf_counter() - t0)
    info = pr._ratio.cache_info()
    print(
        f"{len(scene.objects)} objects ({len(scene.classes)} classes), {len(scene.owners)} owners:"
        f" {len(prior)} objects with a prior"
    )
    print(f"first prior (empty cache): {min(first) * 1e3:.1f} ms (best of {args.repeats})")
    print(f"asked again (cached):      {min(again) * 1e3:.1f} ms")
    print(f"cache: {info.currsize} (class, profile) products; target ≤ 1000 ms")


if __name__ == "__main__":
    main()

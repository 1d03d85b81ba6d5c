"""Owner accuracy of a store's knowledge over a simulated week of moves and hand-changes.

Run:  python benchmarks/week.py [--trials 20] [--seed 0] [--out docs/results/time]

Each trial scripts a week in the example small house (12 objects; Hanako's things in the
bedroom, Jiro's in the living room, Taro's on the north bay, shared things in the kitchen).
Every day after the first, each owned object

* changes hands with probability ``--hand`` (0.10): it gets a new owner and is taken to the
  new owner's room; a third of these changes are announced ("this is now Jiro's", an
  ``owner_changed`` event), the rest are only seen as a move;
* otherwise moves with probability ``--move`` (0.25): half of the moves are a nudge of
  under a metre within its area, half are to another area (it is borrowed or left there; its
  owner stays).

Every move is logged as a scene edit. The robot asks ``--first-day`` questions (6) on day 1
and ``--per-day`` (2) each later day; the simulated household answers with the truth. At the
end of each day the owner accuracy of the stored knowledge (the MAP owner of every object
against today's truth) is measured for two policies on the same script:

* ``forget``: the store's rule — a move to another area or more than 1.5 m since an answer
  makes the answer stale, so the object is a candidate again;
* ``trust``: old answers are trusted forever (``forget_moved=False``).

It prints the table and writes week.png and week.csv in ``--out``.
"""

from __future__ import annotations

import argparse
import csv
import tempfile
from pathlib import Path

import numpy as np

from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import SHARED, Scene, load_scene

DAYS = 7
POLICIES = {"forget": {}, "trust": {"forget_moved": False}}


def home_areas(scene: Scene) -> dict[str, str]:
    """Owner → the area holding most of their things."""
    counts: dict[str, dict[str, int]] = {}
    for o in scene.objects:
        if o.owner and o.owner != SHARED and o.area:
            counts.setdefault(str(o.owner), {}).setdefault(o.area, 0)
            counts[str(o.owner)][o.area] += 1
    return {w: max(c, key=c.get) for w, c in counts.items()}  # type: ignore[arg-type]


def point_in(scene: Scene, area: str, rng: np.random.Generator) -> tuple[float, float]:
    (box,) = [a.box for a in scene.areas if a.name == area]
    return (
        round(float(rng.uniform(box[0] + 0.3, box[2] - 0.3)), 2),
        round(float(rng.uniform(box[1] + 0.3, box[3] - 0.3)), 2),
    )


def script_week(
    scene: Scene, rng: np.random.Generator, p_hand: float, p_move: float
) -> list[tuple[list[tuple], dict[str, str]]]:
    """Per day: the events (kind, object, args) and the truth at the end of the day."""
    truth = dict(scene.ground_truth())
    where = {o.id: (o.x, o.y, o.area) for o in scene.objects}
    homes = home_areas(scene)
    areas = [a.name for a in scene.areas]
    owned = [o.id for o in scene.objects if truth[o.id] != SHARED]
    days: list[tuple[list[tuple], dict[str, str]]] = [([], dict(truth))]
    for _ in range(1, DAYS):
        events: list[tuple] = []
        for oid in owned:
            u = rng.random()
            if u < p_hand:
                new = str(rng.choice([w for w in scene.owners if w != truth[oid]]))
                truth[oid] = new
                x, y = point_in(scene, homes[new], rng)
                where[oid] = (x, y, homes[new])
                events.append(("move", oid, (x, y, homes[new])))
                if rng.random() < 1 / 3:
                    events.append(("owner", oid, (new,)))
            elif u < p_hand + p_move:
                x0, y0, area = where[oid]
                if rng.random() < 0.5:
                    x, y = point_in(scene, str(area), rng)
                    if np.hypot(x - x0, y - y0) >= 1.0:  # keep nudges under a metre
                        x, y = x0 + 0.4, y0
                    target = area
                else:
                    target = str(rng.choice([a for a in areas if a != area]))
                    x, y = point_in(scene, target, rng)
                where[oid] = (x, y, target)
                events.append(("move", oid, (x, y, target)))
        days.append((events, dict(truth)))
    return days


def run_policy(
    scene: Scene,
    days: list[tuple[list[tuple], dict[str, str]]],
    policy: dict,
    seed: int,
    particles: int,
    first_day: int,
    per_day: int,
    folder: Path,
) -> list[float]:
    priors = {"Clock": 0.1, "Potted Plant": 0.1}
    path = folder / f"{seed}-{'-'.join(map(str, policy.values())) or 'forget'}.sqlite"
    store = Store.create(path, scene, StoreConfig(settings=Settings(particles=particles), priors=priors, **policy),
                         seed=seed)  # fmt: skip
    accuracy = []
    try:
        for d, (events, truth) in enumerate(days):
            for kind, oid, args in events:
                if kind == "move":
                    store.move_object(oid, *args)
                else:
                    store.change_owner(oid, args[0], None)
            for _ in range(first_day if d == 0 else per_day):
                q = store.learner().ask()
                if q is None:
                    break
                store.record_answer(q.object_id, text=truth[q.object_id], responder=None,
                                    owner=truth[q.object_id], confidence=1.0,
                                    effect="tell")  # fmt: skip
            beliefs = store.learner().ownership()
            accuracy.append(float(np.mean([beliefs[o].owner == w for o, w in truth.items()])))
    finally:
        store.close()
    return accuracy


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--particles", type=int, default=50)
    parser.add_argument("--hand", type=float, default=0.10)
    parser.add_argument("--move", type=float, default=0.25)
    parser.add_argument("--first-day", type=int, default=6)
    parser.add_argument("--per-day", type=int, default=2)
    parser.add_argument("--out", default="docs/results/time")
    args = parser.parse_args()
    scene = load_scene(bundled_scene_path("example-small-house"))
    acc = {p: np.zeros((args.trials, DAYS)) for p in POLICIES}
    with tempfile.TemporaryDirectory() as tmp:
        for t in range(args.trials):
            days = script_week(scene, np.random.default_rng([args.seed, t]), args.hand, args.move)
            for name, policy in POLICIES.items():
                acc[name][t] = run_policy(scene, days, policy, t, args.particles,
                                          args.first_day, args.per_day, Path(tmp))  # fmt: skip
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"owner accuracy per day, mean ± sd over {args.trials} trials")
    print(f"{'day':>3}  {'forget stale':>14}  {'trust forever':>14}")
    rows = []
    for d in range(DAYS):
        f, k = acc["forget"][:, d], acc["trust"][:, d]
        print(f"{d + 1:>3}  {f.mean():.3f} ± {f.std():.3f}  {k.mean():.3f} ± {k.std():.3f}")
        rows.append([d + 1, round(f.mean(), 4), round(f.std(), 4), round(k.mean(), 4),
                     round(k.std(), 4)])  # fmt: skip
    with open(out / "week.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["day", "forget_mean", "forget_sd", "trust_mean", "trust_sd"])
        w.writerows(rows)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 3.4))
    x = np.arange(1, DAYS + 1)
    for name, label, color in (("forget", "forget stale answers", "#1f77b4"),
                               ("trust", "trust old answers forever", "#d62728")):  # fmt: skip
        m = acc[name].mean(axis=0)
        se = acc[name].std(axis=0) / np.sqrt(args.trials)
        ax.plot(x, m, marker="o", color=color, label=label)
        ax.fill_between(x, m - se, m + se, color=color, alpha=0.15)
    ax.set_xlabel("day")
    ax.set_ylabel("owner accuracy of the store")
    ax.set_ylim(0.4, 1.0)
    ax.set_title(f"A week of moves and hand-changes ({args.trials} trials)", fontsize=10)
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "week.png", dpi=150)
    print(f"wrote {out / 'week.png'} and {out / 'week.csv'}")


if __name__ == "__main__":
    main()

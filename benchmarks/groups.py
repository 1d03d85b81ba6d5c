"""Learning ownership by groups of owners: set accuracy and Jaccard per question.

Run:  python benchmarks/groups.py [--trials 10] [--seed 0] [--out docs/results/groups]

Two scenes, the default ``actowl`` method, the simulated user answering in free text that the
rules backend parses (group phrasings included, no noise):

- ``generated``: ``generate_scene("household", owners=4, objects=40, seed=0,
  group_fraction=0.2)`` — groups taro+hanako and jiro+yoshiko, 6 of 30 owned objects
  group-owned;
- ``exp1-groups``: Experiment 1's scene with the group hanako+jiro (the children) owning both
  books (book-1, book-2), one concept more (L = 5); the script writes it to
  ``<out>/exp1-groups.yaml``.

Printed per step (mean over trials): exact set accuracy and mean Jaccard over every object
with a ground truth, the set accuracy over the group-owned objects only, and the ARI. The
table goes to ``<out>/table.md`` and the figure to ``<out>/groups.png``.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from actowl.experiments.simulation import (
    TrialResult,
    UserModel,
    class_priors,
    run_trial,
    trial_seeds,
)
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.generate import generate_scene, write_scene
from actowl.scenes.scene import Scene, load_scene

EXP1_GROUP = ["hanako", "jiro"]
EXP1_GROUP_OBJECTS = ("book-1", "book-2")


def exp1_with_groups() -> dict[str, Any]:
    """Experiment 1's scene with the children's group owning both books."""
    path = bundled_scene_path("exp1-small-house")
    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    data["name"] = "exp1-small-house-groups"
    data["groups"] = [list(EXP1_GROUP)]
    data["model"]["concepts"] = len(data["owners"]) + 1 + 1
    for obj in data["objects"]:
        if obj["id"] in EXP1_GROUP_OBJECTS:
            obj["owner"] = list(EXP1_GROUP)
    return data


def run(scene: Scene, trials: int, seed: int) -> list[TrialResult]:
    priors = class_priors(scene)
    user = UserModel(free_text=True)
    return [
        run_trial(scene, "actowl", s, priors=priors, user=user, record_beliefs=True)
        for s in trial_seeds(seed, trials)
    ]


def per_step(scene: Scene, results: list[TrialResult]) -> list[dict[str, float]]:
    """Mean over trials per step; a trial that stopped carries its last step forward."""
    grouped = {o for o, w in scene.ground_truth().items() if "+" in w}
    longest = max(len(r.steps) for r in results)
    rows = []
    for j in range(longest):
        recs = [r.steps[min(j, len(r.steps) - 1)] for r in results]
        group_hits = [
            np.mean([right for o, _, _, right in s.beliefs or () if o in grouped]) for s in recs
        ]
        rows.append(
            {
                "step": j - 1,
                "set_accuracy": float(np.mean([s.set_accuracy for s in recs])),
                "jaccard": float(np.mean([s.jaccard for s in recs])),
                "group_set_accuracy": float(np.mean(group_hits)),
                "ari": float(np.mean([s.ari for s in recs])),
            }
        )
    return rows


def table(name: str, rows: list[dict[str, float]]) -> str:
    lines = [
        f"### {name}",
        "",
        "| step | set accuracy | Jaccard | set accuracy (group-owned) | ARI |",
        "|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['step']} | {r['set_accuracy']:.3f} | {r['jaccard']:.3f} | "
            f"{r['group_set_accuracy']:.3f} | {r['ari']:.3f} |"
        )
    return "\n".join(lines)


def figure(panels: list[tuple[str, list[dict[str, float]]]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 3.6), squeeze=False)
    for ax, (name, rows) in zip(axes[0], panels, strict=True):
        steps = [r["step"] for r in rows]
        ax.plot(steps, [r["set_accuracy"] for r in rows], "o-", label="set accuracy", ms=3)
        ax.plot(steps, [r["jaccard"] for r in rows], "s--", label="mean Jaccard", ms=3)
        ax.plot(
            steps,
            [r["group_set_accuracy"] for r in rows],
            "^:",
            label="set accuracy, group-owned",
            ms=3,
        )
        ax.set_title(name)
        ax.set_xlabel("step (questions asked)")
        ax.set_ylim(-0.02, 1.02)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("mean over trials")
    axes[0][-1].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("docs/results/groups"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    generated = load_scene(
        generate_scene("household", owners=4, objects=40, seed=0, group_fraction=0.2)
    )
    exp1_data = exp1_with_groups()
    write_scene(exp1_data, args.out / "exp1-groups.yaml")
    exp1 = load_scene(exp1_data)
    panels = []
    texts = [
        f"Method actowl (defaults), free-text answers through the rules backend, "
        f"{args.trials} trials, seed {args.seed}.",
    ]
    for label, scene in (
        ("generated household, group_fraction 0.2", generated),
        ("exp1 + group hanako+jiro owning both books", exp1),
    ):
        rows = per_step(scene, run(scene, args.trials, args.seed))
        panels.append((label, rows))
        texts.append(table(label, rows))
    text = "\n\n".join(texts) + "\n"
    print(text)
    (args.out / "table.md").write_text(text, encoding="utf-8")
    figure(panels, args.out / "groups.png")


if __name__ == "__main__":
    main()

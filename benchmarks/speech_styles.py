"""Questions to owner accuracy 0.9 with and without the simulated user's speech styles.

Run:  python benchmarks/speech_styles.py [--trials 10] [--seed 0] [--rate 0.3] [--typo-rate 0]
          [--told] [--confirm] [--out docs/results/language/speech_styles.txt]

The default ``actowl`` method, the simulated user answering in free text understood by the
rules backend, no other noise unless ``--typo-rate`` (a typo in the spoken name, for every
style alike). Per scene and speech style it prints the mean (± standard
error) number of questions until the owner accuracy first reaches 0.9, the trials that never
reach it, and the share of answers the rules backend understood as meant. Styles: none (the
default, rate 0), pronouns ("Ask Taro, it's theirs."), aliases ("It's Dad's."), Japanese
("太郎のです。"), and all three, each at ``--rate``; with ``--told`` the styles of the language
layers instead: stories (corrections, contrasts, past owners, hand-overs), other languages
(de/fr/es/zh/ko), deferrals ("Ask Taro.": the next question about the object goes to Taro), and
all three ("told"). ``--confirm`` asks "So it's X's?" of doubtful understandings (the simulated
user says yes when X is what they meant). The draws of the styles come from their
own generator, so every style sees the same responders as "none" (docs/language.md).

Scenes: Experiment 1's house and Experiment 3's laboratory, as bundled, with the aliases
below added (the bundled scenes declare none).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from _table import emit

from actowl.experiments.harness import questions_to_reach
from actowl.experiments.simulation import UserModel, run_trial, trial_seeds
from actowl.experiments.user import SimulatedUser
from actowl.language.rules import RulesBackend
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import Scene, load_scene

ALIASES = {
    "exp1-small-house": {"taro": ["Dad", "太郎"], "hanako": ["Hana", "花子"], "jiro": ["次郎"]},
    "exp3-laboratory": {
        "sato": ["Prof", "佐藤先生"], "suzuki": ["鈴木"], "takahashi": ["Taka", "高橋"],
        "tanaka": ["田中"], "ito": ["伊藤"], "watanabe": ["Nabe", "渡辺"], "yamamoto": ["山本"],
    },
}  # fmt: skip
STYLES = ("none", "pronoun", "alias", "japanese", "all")
TOLD_STYLES = ("none", "story", "foreign", "defer", "told")


def scene_with_aliases(name: str) -> Scene:
    data = load_scene(bundled_scene_path(name)).to_dict()
    data["aliases"] = ALIASES[name]
    return load_scene(data)


def user_model(style: str, rate: float, typo_rate: float = 0.0, confirm: bool = False) -> UserModel:
    on = {
        "pronoun": {"pronoun_rate": rate},
        "alias": {"alias_rate": rate},
        "japanese": {"japanese_rate": rate},
        "all": {"pronoun_rate": rate, "alias_rate": rate, "japanese_rate": rate},
        "story": {"story_rate": rate},
        "foreign": {"foreign_rate": rate},
        "defer": {"defer_rate": rate},
        "told": {"story_rate": rate, "foreign_rate": rate, "defer_rate": rate},
    }.get(style, {})
    return UserModel(free_text=True, typo_rate=typo_rate, confirm=confirm, **on)


def understood(scene: Scene, model: UserModel, seeds: list[int], rules: RulesBackend) -> float:
    """Share of simulated answers (every object, every seed) the rules read as meant."""
    ok = total = 0
    for s in seeds:
        sim = SimulatedUser(
            scene,
            np.random.default_rng([s, 7]),
            typo_rate=model.typo_rate,
            pronoun_rate=model.pronoun_rate,
            alias_rate=model.alias_rate,
            japanese_rate=model.japanese_rate,
            story_rate=model.story_rate,
            foreign_rate=model.foreign_rate,
            defer_rate=model.defer_rate,
        )
        for obj in scene.objects:
            said = sim.answer(obj.id)
            got = rules.understand(
                "", said.text, said.responder, scene.owners, scene.relations,
                tuple(scene.group_labels), scene.aliases,
            )  # fmt: skip
            ok += got.owner == said.said
            total += 1
    return ok / total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rate", type=float, default=0.3)
    parser.add_argument("--typo-rate", type=float, default=0.0)
    parser.add_argument("--told", action="store_true", help="the language layers' styles")
    parser.add_argument("--confirm", action="store_true", help="ask \"So it's X's?\"")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    rules = RulesBackend()
    seeds = trial_seeds(args.seed, args.trials)
    lines = [
        f"questions to owner accuracy 0.9, method actowl, {args.trials} trials, seed {args.seed}, "
        f"style rate {args.rate}, typo rate {args.typo_rate}, confirm {args.confirm}",
        "",
        "| scene | style | questions to 0.9 (mean ± s.e.) | never | answers understood |",
        "|---|---|---|---|---|",
    ]
    for name in ALIASES:
        scene = scene_with_aliases(name)
        priors = rules.classify(scene.classes, scene.environment)
        for style in TOLD_STYLES if args.told else STYLES:
            model = user_model(style, args.rate, args.typo_rate, args.confirm)
            reached = []
            for s in seeds:
                trial = run_trial(scene, "actowl", s, priors=priors, user=model, backend=rules)
                reached.append(questions_to_reach(trial.steps, 0.9, "accuracy"))
            hit = [q for q in reached if q is not None]
            mean = float(np.mean(hit)) if hit else math.nan
            se = float(np.std(hit, ddof=1) / math.sqrt(len(hit))) if len(hit) > 1 else math.nan
            share = understood(scene, model, seeds, rules)
            lines.append(
                f"| {name} | {style} | {mean:.2f} ± {se:.2f} | {len(reached) - len(hit)} | "
                f"{share:.1%} |"
            )
    emit(lines, args.out)


if __name__ == "__main__":
    main()

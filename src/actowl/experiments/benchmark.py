"""The benchmark of generated homes and laboratories (``actowl benchmark``).

It measures whether the project's departures from the paper — other question selectors, a
soft use of the shared/owned pre-classification, the concept → owner elimination prior,
learned modality weights, and stopping when confident — really need fewer questions.

The suite
---------
A fixed list of generated scenes (:func:`suite`): households and laboratories of 2–10
owners and 10–200 objects, owner colour consistency from strong to none (``color_strength``
1.0, 0.8, 0.5, 0.2; with six colours 0.2 is about chance) and 0–30 % of the owned objects
outside their owner's area (``inconsistency`` 0, 0.1, 0.3). Scenes are grouped into
*families*, kind × colour strength for the scenes of up to 80 objects and one family of
large scenes (120–200 objects), so that results can be reported per family.

Owner profiles
--------------
Beside the suite, households whose owners have profiles (:func:`profile_suite`,
docs/profiles.md): for each kind — ``informative`` (an owner's objects follow their own
role), ``uninformative`` (any role of the household) and ``misleading`` (the next owner's
role) — a few households, each run twice per variant and trial with the same trial seeds:
``with`` its profiles and ``without`` them (the same objects, places and colours). Their
runs are kept apart (``profile_runs``) and summarised per kind (:func:`profile_summary`:
questions to owner accuracy 0.9, ARI and subset accuracy after U questions, with and without
profiles); they do not enter the comparisons with the paper's variant.

Tasks
-----
A task is one trial of one variant on one scene; it is a pure function of its fields. Trial
seeds come from the master seed and the scene's index (:func:`scene_trial_seeds`) and are the
same for every variant (a paired comparison). Tasks run on the experiment harness's executors
(serial, joblib/loky, Dask: :func:`actowl.experiments.harness.execute`), so the numbers do not
depend on the backend or the number of workers; Ctrl-C keeps the finished tasks.

Every trial runs until no candidate is left. From its steps come the questions needed to
reach owner accuracy 0.9 and 1.0, the ARI after U questions (U = owners), and — from the
per-step beliefs about the remaining candidates — where the confidence stop at τ would have
ended the session (the first step t ≥ 0 at which every remaining candidate's most probable
owner has probability ≥ τ) with its accuracy, and the calibration counts of those beliefs.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from actowl.experiments.harness import parse_names

# numpy-free (``actowl benchmark --help`` lists the variants and τ); used from here too
from actowl.experiments.variants import PAPER as PAPER
from actowl.experiments.variants import TAU as TAU
from actowl.experiments.variants import VARIANTS as VARIANTS
from actowl.experiments.variants import Variant as Variant
from actowl.scenes.generate import PROFILE_BREAK

FORMAT = "actowl-benchmark/1"
#: Owner-accuracy thresholds of the questions-to-threshold columns.
THRESHOLDS = (0.9, 1.0)
#: The level of the conformal owner sets the benchmark measures (coverage, singleton stop).
LEVEL = 0.9
#: Equal-width bins of the most probable owner's probability (reliability diagram, ECE).
CALIBRATION_BINS = 10
_EPS = 1e-9

#: Colour-consistency levels: label -> ``color_strength`` of :func:`generate_scene`.
COLOR_LEVELS: dict[str, float] = {"strong": 1.0, "medium": 0.8, "weak": 0.5, "none": 0.2}
INCONSISTENCY_LEVELS = (0.0, 0.1, 0.3)
KINDS = ("household", "laboratory")
SHARED_FRACTION = 0.25
#: The kinds of profile household (:func:`profile_suite`), and the two arms each one runs.
PROFILE_FAMILIES = ("informative", "uninformative", "misleading")
ARMS = ("without", "with")


class BenchmarkError(ValueError):
    """A user mistake in the benchmark's options (one-line message)."""


# -- the suite ------------------------------------------------------------------------------
@dataclass(frozen=True)
class SceneSpec:
    """One generated scene of the suite (the arguments of :func:`generate_scene`).

    Attributes
    ----------
    index : int
        Position in the suite (it also derives the scene's trial seeds).
    key : str
        Unique name, e.g. ``household-strong-b``.
    family : str
        The reporting group, e.g. ``household · strong`` or ``large``.
    band : {"small", "medium", "large"}
        Size band: ≤ 30, 31–80, > 80 objects.
    trials : int
        Trials run on this scene.
    """

    index: int
    key: str
    family: str
    kind: str
    color: str
    owners: int
    objects: int
    inconsistency: float
    seed: int
    trials: int
    shared_fraction: float = SHARED_FRACTION
    profiles: str = "none"
    profile_break: float = PROFILE_BREAK

    @property
    def color_strength(self) -> float:
        return COLOR_LEVELS[self.color]

    @property
    def band(self) -> str:
        return size_band(self.objects)

    def data(self) -> dict[str, Any]:
        """The scene as plain data (:func:`actowl.scenes.generate.generate_scene`)."""
        from actowl.scenes.generate import generate_scene

        return generate_scene(
            self.kind,
            owners=self.owners,
            objects=self.objects,
            seed=self.seed,
            color_strength=self.color_strength,
            inconsistency=self.inconsistency,
            shared_fraction=self.shared_fraction,
            name=f"bench-{self.key}",
            profiles=self.profiles,
            profile_break=self.profile_break,
        )

    def describe(self) -> dict[str, Any]:
        out = {**asdict(self), "color_strength": self.color_strength, "band": self.band}
        if self.profiles == "none":  # the suite's scenes are described as they always were
            del out["profiles"], out["profile_break"]
        return out


def size_band(objects: int) -> str:
    """``small`` (≤ 30 objects), ``medium`` (31–80) or ``large`` (> 80)."""
    return "small" if objects <= 30 else "medium" if objects <= 80 else "large"


#: The four scenes of each kind × colour family: (owners, objects, inconsistency) as functions
#: of the family's index f (0..7), so that the suite spreads over the ranges.
_SHAPES: tuple[Callable[[int], tuple[int, int, float]], ...] = (
    lambda f: (2 + f % 2, 10 + 2 * (f % 4), INCONSISTENCY_LEVELS[f % 3]),
    lambda f: (3 + f % 3, 24 + 2 * f, INCONSISTENCY_LEVELS[(f + 1) % 3]),
    lambda f: (5 + f % 3, 44 + 2 * f, INCONSISTENCY_LEVELS[(f + 2) % 3]),
    lambda f: (8 + f % 3, 64 + 2 * f, INCONSISTENCY_LEVELS[(f + 1) % 3]),
)
#: The large scenes: (kind, colour, owners, objects, inconsistency).
_LARGE: tuple[tuple[str, str, int, int, float], ...] = (
    ("household", "medium", 5, 120, 0.1),
    ("laboratory", "weak", 8, 160, 0.1),
    ("laboratory", "strong", 10, 200, 0.3),
)
SMALL_TRIALS = 3
LARGE_TRIALS = 2


def suite(quick: bool = False) -> list[SceneSpec]:
    """The benchmark's scenes, in a fixed order.

    Parameters
    ----------
    quick : bool
        A tiny subset for tests and CI: two small scenes (one per kind), one trial each.

    Returns
    -------
    list of SceneSpec
        The full suite: 8 families (kind × colour strength) of 4 scenes of 10–80 objects
        (3 trials each) and a ``large`` family of 3 scenes of 120–200 objects (2 trials).
    """
    if quick:
        return [
            SceneSpec(0, "quick-household", "household · strong", "household", "strong",
                      2, 10, 0.0, 901, 1),
            SceneSpec(1, "quick-laboratory", "laboratory · none", "laboratory", "none",
                      3, 12, 0.1, 902, 1),
        ]  # fmt: skip
    out: list[SceneSpec] = []
    f = 0
    for kind in KINDS:
        for color in COLOR_LEVELS:
            for j, shape in enumerate(_SHAPES):
                owners, objects, inc = shape(f)
                key = f"{kind}-{color}-{'abcd'[j]}"
                out.append(
                    SceneSpec(len(out), key, f"{kind} · {color}", kind, color, owners, objects,
                              inc, 100 + len(out), SMALL_TRIALS)
                )  # fmt: skip
            f += 1
    for kind, color, owners, objects, inc in _LARGE:
        key = f"large-{kind}-{color}-u{owners}-n{objects}"
        out.append(
            SceneSpec(len(out), key, "large", kind, color, owners, objects, inc,
                      100 + len(out), LARGE_TRIALS)
        )  # fmt: skip
    return out


#: The profile households: 3 owners, 20 objects, colour ``weak`` (0.5) and inconsistency 0.3,
#: where place and colour leave most of the work to the answers and a profile can save
#: questions; the same four generator seeds for every kind, so the kinds differ only in how
#: the objects' classes follow the roles.
PROFILE_HOUSEHOLDS = 4
PROFILE_SHAPE = (3, 20, 0.3)  # owners, objects, inconsistency
PROFILE_COLOR = "weak"


def profile_suite(quick: bool = False, start: int | None = None) -> list[SceneSpec]:
    """The profile households, numbered on from the suite's scenes (``start``: their first
    index, default ``len(suite(quick))``; the index derives the trial seeds).

    Full: :data:`PROFILE_HOUSEHOLDS` households per kind of :data:`PROFILE_FAMILIES`,
    :data:`SMALL_TRIALS` trials; quick: one household of 3 owners and 12 objects per kind,
    one trial.
    """
    index = len(suite(quick)) if start is None else start
    owners, objects, inc = (3, 12, 0.3) if quick else PROFILE_SHAPE
    households = 1 if quick else PROFILE_HOUSEHOLDS
    trials = 1 if quick else SMALL_TRIALS
    out: list[SceneSpec] = []
    for kind in PROFILE_FAMILIES:
        for j in range(households):
            key = f"profiles-{kind}-{'abcd'[j]}" if not quick else f"quick-profiles-{kind}"
            out.append(
                SceneSpec(index + len(out), key, f"profiles · {kind}", "household",
                          PROFILE_COLOR, owners, objects, inc, 300 + j, trials,
                          profiles=kind)
            )  # fmt: skip
    return out


def families(specs: Iterable[SceneSpec]) -> list[str]:
    """The families of these scenes, in suite order."""
    return list(dict.fromkeys(s.family for s in specs))


# -- variants (defined in actowl.experiments.variants) ------------------------------------
def available_variants() -> list[str]:
    """The variants, in order (each one's settings were validated when it was defined)."""
    return list(VARIANTS)


def parse_variants(value: str | Sequence[str] | None) -> list[str]:
    """A comma-separated list of variant names; None → every available variant.

    Raises
    ------
    BenchmarkError
        For an unknown or unavailable name, or when the paper's variant is left out (every
        comparison is against it).
    """
    names = parse_names(value, list(VARIANTS), "--variants", "variant", BenchmarkError)
    if names is None:
        return available_variants()
    out = names
    if PAPER not in out:
        raise BenchmarkError(f"--variants: include {PAPER!r} (every comparison is against it)")
    return list(dict.fromkeys(out))


# -- tasks ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class BenchTask:
    """One trial of one variant on one scene (a pure function of these fields)."""

    scene: SceneSpec
    variant: str
    trial: int
    seed: int
    particles: int = 100
    tau: float = TAU
    #: a profile household's arm (``with`` or ``without`` its profiles; "" for the suite)
    arm: str = ""


def scene_trial_seeds(seed: int, index: int, trials: int) -> list[int]:
    """Trial seeds of the suite's scene ``index``: ``SeedSequence([seed, index]).spawn(trials)``."""
    return [
        int(s.generate_state(1, dtype=np.uint32)[0])
        for s in np.random.SeedSequence([seed, index]).spawn(trials)
    ]


def make_tasks(
    specs: Sequence[SceneSpec],
    variants: Sequence[str],
    *,
    seed: int = 0,
    trials: int | None = None,
    particles: int = 100,
    tau: float = TAU,
) -> list[BenchTask]:
    """Every scene × variant × trial, in document order (``trials`` overrides the suite's);
    a profile household × variant × arm × trial, both arms with the same trial seeds."""
    tasks = []
    for spec in specs:
        n = spec.trials if trials is None else trials
        seeds = scene_trial_seeds(seed, spec.index, n)
        arms = ARMS if spec.profiles != "none" else ("",)
        for v in variants:
            for arm in arms:
                for j, s in enumerate(seeds):
                    tasks.append(BenchTask(spec, v, j, s, particles, tau, arm))
    return tasks


def task_cost(task: BenchTask) -> float:
    """Relative cost (largest first): a trial costs about N² question × update steps."""
    return float(task.scene.objects) ** 2 * (task.scene.owners + 1) ** 0.5


@functools.lru_cache(maxsize=16)
def _scene(spec: SceneSpec, arm: str = "") -> Any:
    """The spec's scene; a profile household's ``without`` arm is it with no profiles."""
    from actowl.scenes.scene import load_scene

    data = spec.data()
    if arm == "without":
        data.pop("profiles", None)
    return load_scene(data)


@functools.lru_cache(maxsize=16)
def _priors(spec: SceneSpec) -> tuple[tuple[str, float], ...]:
    from actowl.experiments.simulation import class_priors

    return tuple(sorted(class_priors(_scene(spec)).items()))


def belief_rows(beliefs: Any) -> list[tuple[str, float, bool]]:
    """(object id, top probability, correct) from a step's recorded beliefs.

    Accepts tuples ``(object, owner, probability, correct)``, mappings with those keys, or
    objects with those attributes (``probability`` may be named ``confidence``).
    """
    out = []
    for b in beliefs or ():
        if isinstance(b, tuple | list):
            oid, p, ok = b[0], b[2], b[3]
        elif isinstance(b, Mapping):
            oid = b.get("object_id", b.get("object"))
            p = b.get("probability", b.get("confidence"))
            ok = b["correct"]
        else:
            oid = getattr(b, "object_id", getattr(b, "object", None))
            p = getattr(b, "probability", getattr(b, "confidence", None))
            ok = b.correct
        out.append((str(oid), float(p), bool(ok)))
    return out


def candidate_beliefs(steps: Sequence[Any]) -> list[list[tuple[float, bool]] | None]:
    """Per step, (top probability, correct) of every remaining candidate (None: not recorded).

    The candidates are the learner's own at that step (``StepRecord.candidates``, what
    :meth:`~actowl.engine.learner.Learner.stop_reason` looks at), so the confidence stop read
    off these rows is the stop every command applies. Step −1 (before the pre-classification)
    gets None.
    """
    out: list[list[tuple[float, bool]] | None] = []
    for s in steps:
        beliefs = getattr(s, "beliefs", None)
        candidates = getattr(s, "candidates", None)
        if s.step < 0 or beliefs is None or candidates is None:
            out.append(None)
            continue
        keep = set(candidates)
        out.append([(p, ok) for o, p, ok in belief_rows(beliefs) if o in keep])
    return out


def run_benchmark_task(task: BenchTask, variant: Variant | None = None) -> dict[str, Any]:
    """Run one task and return its JSON-able record.

    ``variant`` runs a configuration that is not in :data:`VARIANTS` under the task's
    variant name (studies of settings; default: ``VARIANTS[task.variant]``).

    The record holds the scene key, variant, trial, seed, the steps (``step, asked,
    accuracy, ari, min_confidence``; ``min_confidence`` is the lowest top probability over
    the remaining candidates, 1.0 when none is left, None when beliefs were not recorded),
    the trial's metrics (:func:`trial_metrics`), the calibration counts of the remaining
    candidates' beliefs over every step ≥ 0 (:func:`calibration_counts`; ``calibration_all``:
    the same over every object with a ground truth, answered ones included), and under
    ``timing`` the wall time.
    """
    from actowl.engine.heap import keep_freed_memory
    from actowl.experiments.simulation import run_trial

    keep_freed_memory()  # the benchmark's worker processes opt in as the CLI does
    variant = VARIANTS[task.variant] if variant is None else variant
    scene = _scene(task.scene, task.arm)
    priors = dict(_priors(task.scene))
    config = variant.settings(task.particles)
    extra: dict[str, Any] = {"record_beliefs": True}
    t0 = time.perf_counter()
    level = config.stop_level if config.stop_level is not None else LEVEL
    result = run_trial(
        scene, variant.method, task.seed, config, priors=priors, level=level, **extra
    )
    seconds = time.perf_counter() - t0
    per_step = candidate_beliefs(result.steps)
    steps = [
        {
            "step": s.step,
            "asked": s.asked,
            "accuracy": round(float(s.accuracy), 9),
            "ari": round(float(s.ari), 9),
            "min_confidence": None
            if rows is None
            else round(min((p for p, _ in rows), default=1.0), 9),
            **_effort_step(s),
        }
        for s, rows in zip(result.steps, per_step, strict=True)
    ]
    metrics = trial_metrics(steps, task.scene.owners, task.tau)
    arm: dict[str, Any] = {}
    if task.arm:  # a profile household's run: its arm and the subset accuracy too
        for rec, s in zip(steps, result.steps, strict=True):
            rec["subset_accuracy"] = round(float(s.set_accuracy), 9)
        metrics["subset_after_u"] = round(
            after_questions(steps, task.scene.owners, "subset_accuracy"), 9
        )
        arm = {"arm": task.arm, "profiles": task.scene.profiles}
    pooled = [r for rows in per_step if rows for r in rows]
    everything = [
        (p, ok)
        for s in result.steps
        if s.step >= 0
        for _, p, ok in belief_rows(getattr(s, "beliefs", None))
    ]
    return {
        "scene": task.scene.key,
        "index": task.scene.index,
        "family": task.scene.family,
        "variant": task.variant,
        "trial": task.trial,
        "seed": task.seed,
        "beliefs": bool(extra) and any(rows is not None for rows in per_step),
        **arm,
        "steps": steps,
        "metrics": metrics,
        "calibration": calibration_counts(pooled),
        "calibration_all": calibration_counts(everything),
        "timing": {"seconds": round(seconds, 6)},
    }


def _effort_step(s: Any) -> dict[str, Any]:
    """A step's effort fields: kind, person-seconds, subset accuracy, Jaccard, conformal."""
    out: dict[str, Any] = {
        "kind": s.kind,
        "cost": round(float(s.cost), 6),
        "set_accuracy": round(float(s.set_accuracy), 9),
        "jaccard": round(float(s.jaccard), 9),
    }
    if s.singletons is not None:
        out["singletons"] = bool(s.singletons)
    if s.covered is not None:
        out["covered"] = list(s.covered)
    return out


def effort_metrics(steps: Sequence[Any]) -> dict[str, Any]:
    """Effort of one trial: person-seconds to owner accuracy 0.9, per-kind interactions,
    the conformal (``singletons``) stop and the owner sets' coverage.

    Returns
    -------
    dict
        ``seconds_0.9`` (person-seconds when accuracy first reaches 0.9; the whole trial's
        when it never does), ``seconds``, ``kinds`` {kind: questions}; at the first step
        t ≥ 0 where every candidate's conformal set is one owner (the last step when none
        is): ``level_questions``, ``level_seconds``, ``level_accuracy``,
        ``level_set_accuracy``, ``level_jaccard``; ``covered``/``coverable``: over every
        step, objects not yet answered whose true owner is in its set / such objects.
    """
    seconds = 0.0
    to_09 = None
    kinds: dict[str, int] = {}
    level: dict[str, Any] = {}
    covered = coverable = 0
    for st in steps:
        if _get(st, "step") < 0:
            continue
        seconds += float(_get(st, "cost") or 0.0)
        kind = _get(st, "kind")
        if kind is not None:
            kinds[kind] = kinds.get(kind, 0) + 1
        if to_09 is None and _get(st, "accuracy") >= THRESHOLDS[0] - _EPS:
            to_09 = seconds
        cov = _get(st, "covered")
        if cov is not None:
            covered, coverable = covered + cov[0], coverable + cov[1]
        if not level and _get(st, "singletons"):
            level = _level_row(st, seconds)
    if not level and steps:
        level = _level_row(steps[-1], seconds)
    return {
        "seconds_0.9": round(seconds if to_09 is None else to_09, 6),
        "seconds": round(seconds, 6),
        "kinds": kinds,
        **level,
        "covered": covered,
        "coverable": coverable,
    }


def _level_row(st: Any, seconds: float) -> dict[str, Any]:
    return {
        "level_questions": int(_get(st, "asked")),
        "level_seconds": round(seconds, 6),
        "level_accuracy": round(float(_get(st, "accuracy")), 9),
        "level_set_accuracy": _get(st, "set_accuracy"),
        "level_jaccard": _get(st, "jaccard"),
    }


# -- per-trial metrics ----------------------------------------------------------------------
def questions_to_accuracy(steps: Sequence[Any], threshold: float) -> int | None:
    """Questions asked when owner accuracy first reaches ``threshold`` (None: never)."""
    from actowl.experiments.harness import questions_to_reach

    return questions_to_reach(steps, threshold, "accuracy")


def _get(step: Any, key: str) -> Any:
    return step.get(key) if isinstance(step, Mapping) else getattr(step, key, None)


def ari_after(steps: Sequence[Any], questions: int) -> float:
    """ARI after ``questions`` questions: the last step with at most that many asked.

    A trial that ended earlier (no candidate left) gives its final ARI.
    """
    return after_questions(steps, questions, "ari")


def after_questions(steps: Sequence[Any], questions: int, key: str) -> float:
    """A step's ``key`` after ``questions`` questions: the last step with at most that many
    asked (a trial that ended earlier gives its final value)."""
    value = None
    for s in steps:
        if _get(s, "step") >= 0 and _get(s, "asked") <= questions:
            value = float(_get(s, key))
    if value is None:
        raise ValueError(f"{key} after {questions}: no step at or after the pre-classification")
    return value


def stop_index(steps: Sequence[Any], tau: float) -> int | None:
    """Index of the step where the confidence stop ends the session (None: not recorded).

    The first step t ≥ 0 whose ``min_confidence`` (the lowest top probability among the
    remaining candidates; 1.0 when none is left) is ≥ τ. A trial that runs out of
    candidates without it stops at its last step.
    """
    last = None
    for j, s in enumerate(steps):
        if _get(s, "step") < 0:
            continue
        m = _get(s, "min_confidence")
        if m is None:
            return None
        last = j
        if m >= tau - _EPS:
            return j
    return last


def trial_metrics(steps: Sequence[Any], owners: int, tau: float = TAU) -> dict[str, Any]:
    """The benchmark's numbers for one trial.

    Parameters
    ----------
    steps : sequence of step dicts or StepRecords (``step, asked, accuracy, ari`` and, for the
        stop, ``min_confidence``), in step order
    owners : int
        U; the ARI is read after U questions.
    tau : float
        τ of the confidence stop.

    Returns
    -------
    dict
        ``q_0.9``, ``q_1.0`` (questions to owner accuracy 0.9 / 1.0, None if never),
        ``questions`` (asked in the whole trial), ``ari_after_u``, ``stop_questions``,
        ``stop_accuracy`` (None without recorded beliefs).
    """
    out: dict[str, Any] = {}
    for th in THRESHOLDS:
        out[f"q_{th:.1f}"] = questions_to_accuracy(steps, th)
    out["questions"] = int(max(_get(s, "asked") for s in steps))
    out["ari_after_u"] = round(ari_after(steps, owners), 9)
    j = stop_index(steps, tau)
    out["stop_questions"] = None if j is None else int(_get(steps[j], "asked"))
    out["stop_accuracy"] = None if j is None else round(float(_get(steps[j], "accuracy")), 9)
    if any(_get(s, "cost") is not None for s in steps):
        out.update(effort_metrics(steps))
    return out


# -- calibration ----------------------------------------------------------------------------
def calibration_counts(
    rows: Iterable[tuple[float, bool]], bins: int = CALIBRATION_BINS
) -> dict[str, list[float]]:
    """Per equal-width bin of the top probability: count, Σ probability, Σ correct.

    Bin b holds probabilities in [b/bins, (b+1)/bins) (the last bin includes 1). Counts from
    different trials add up exactly (:func:`merge_calibration`).
    """
    count = np.zeros(bins)
    conf = np.zeros(bins)
    hits = np.zeros(bins)
    for p, ok in rows:
        b = min(int(p * bins), bins - 1)
        count[b] += 1
        conf[b] += p
        hits[b] += bool(ok)
    return {
        "count": [int(c) for c in count],
        "confidence": [round(float(c), 9) for c in conf],
        "correct": [int(h) for h in hits],
    }


def merge_calibration(parts: Iterable[Mapping[str, Sequence[float]]]) -> dict[str, list[float]]:
    """The bin-wise sum of calibration counts."""
    total: dict[str, np.ndarray] = {}
    for part in parts:
        for k in ("count", "confidence", "correct"):
            v = np.asarray(part[k], dtype=float)
            total[k] = total[k] + v if k in total else v.copy()
    if not total:
        return {k: [0.0] * CALIBRATION_BINS for k in ("count", "confidence", "correct")}
    return {k: [round(float(x), 9) for x in v] for k, v in total.items()}


def reliability(counts: Mapping[str, Sequence[float]]) -> list[dict[str, Any]]:
    """Per non-empty bin: its range, count, mean probability and observed accuracy."""
    n = len(counts["count"])
    out = []
    for b, (c, s, h) in enumerate(
        zip(counts["count"], counts["confidence"], counts["correct"], strict=True)
    ):
        if c > 0:
            out.append(
                {"low": b / n, "high": (b + 1) / n, "count": int(c),
                 "confidence": float(s) / c, "accuracy": float(h) / c}
            )  # fmt: skip
    return out


def expected_calibration_error(counts: Mapping[str, Sequence[float]]) -> float | None:
    """ECE = Σ_b (n_b / n) |accuracy_b − confidence_b| (None when there is no belief)."""
    total = float(sum(counts["count"]))
    if total == 0:
        return None
    return float(
        sum(r["count"] / total * abs(r["accuracy"] - r["confidence"]) for r in reliability(counts))
    )


# -- summaries ------------------------------------------------------------------------------
def _mean(values: Iterable[float | None]) -> float | None:
    v = [float(x) for x in values if x is not None]
    return float(np.mean(v)) if v else None


def censored(metrics: Mapping[str, Any], threshold: float) -> int:
    """Questions to the threshold, a trial that never gets there counting all its questions."""
    q = metrics[f"q_{threshold:.1f}"]
    return int(metrics["questions"] if q is None else q)


def scene_summary(runs: Sequence[Mapping[str, Any]], tau: float = TAU) -> dict[str, Any]:
    """One scene × variant over its trials.

    ``q_0.9``/``q_1.0``: mean questions over the trials that reach the threshold;
    ``never_0.9``/``never_1.0``: trials that never do; ``qc_0.9``/``qc_1.0``: the mean with a
    trial that never gets there counting all its questions (what the comparisons use);
    ``ari_after_u``, ``stop_questions``, ``stop_accuracy``: means; ``stop_ok``: fraction of
    trials whose accuracy at the stop is ≥ 0.9.
    """
    ms = [r["metrics"] for r in runs]
    out: dict[str, Any] = {"trials": len(ms)}
    for th in THRESHOLDS:
        k = f"{th:.1f}"
        out[f"q_{k}"] = _mean(m[f"q_{k}"] for m in ms)
        out[f"never_{k}"] = sum(1 for m in ms if m[f"q_{k}"] is None)
        out[f"qc_{k}"] = _mean(censored(m, th) for m in ms)
    out["questions"] = _mean(m["questions"] for m in ms)
    out["ari_after_u"] = _mean(m["ari_after_u"] for m in ms)
    out["stop_questions"] = _mean(m["stop_questions"] for m in ms)
    out["stop_accuracy"] = _mean(m["stop_accuracy"] for m in ms)
    for name in EFFORT:
        out[name] = _mean(m.get(name) for m in ms)
    for name in ("covered", "coverable"):
        out[name] = sum(m.get(name, 0) for m in ms)
    out["kinds"] = {k: sum(m.get("kinds", {}).get(k, 0) for m in ms) / len(ms) for k in
                    sorted({k for m in ms for k in m.get("kinds", {})})}  # fmt: skip
    levels = [m["level_accuracy"] for m in ms if m.get("level_accuracy") is not None]
    out["level_ok"] = (
        sum(1 for a in levels if a >= TARGET_LEVEL_ACCURACY - _EPS) / len(levels)
        if levels else None
    )  # fmt: skip
    stops = [m["stop_accuracy"] for m in ms if m["stop_accuracy"] is not None]
    out["stop_ok"] = (
        sum(1 for a in stops if a >= THRESHOLDS[0] - _EPS) / len(stops) if stops else None
    )
    return out


#: The effort means of the per-scene summaries (:func:`effort_metrics`).
EFFORT = (
    "seconds_0.9", "seconds", "level_questions", "level_seconds", "level_accuracy",
    "level_set_accuracy", "level_jaccard",
)  # fmt: skip
#: Accuracy a trial must have at the conformal stop to count as a good stop.
TARGET_LEVEL_ACCURACY = 0.95


def relative_saving(ours: float | None, paper: float | None) -> float | None:
    """1 − ours / paper (None when either is missing or the paper needed no question)."""
    if ours is None or paper is None or paper <= 0:
        return None
    return 1.0 - ours / paper


def _group(
    per_scene: Mapping[str, Mapping[str, Mapping[str, Any]]],
    keys: Sequence[str],
    variants: Sequence[str],
) -> dict[str, dict[str, Any]]:
    """Means over the given scenes of the per-scene summaries, per variant.

    Only scenes where both the variant and the paper's finished count (a paired comparison).
    ``saving_0.9`` is the mean over scenes of 1 − q / q_paper (censored questions to accuracy
    0.9), ``saving_0.9_of_means`` the same for the means over scenes.
    """
    out: dict[str, dict[str, Any]] = {}
    for v in variants:
        both = [k for k in keys if v in per_scene.get(k, {}) and PAPER in per_scene[k]]
        if not both:
            continue
        rows = [per_scene[k][v] for k in both]
        paper = [per_scene[k][PAPER] for k in both]
        g: dict[str, Any] = {"scenes": len(rows)}
        for name in ("qc_0.9", "qc_1.0", "ari_after_u", "stop_questions", "stop_accuracy"):
            g[name] = _mean(r[name] for r in rows)
        for name in (*EFFORT, "level_ok"):
            g[name] = _mean(r.get(name) for r in rows)
        cov = sum(r.get("covered", 0) for r in rows), sum(r.get("coverable", 0) for r in rows)
        g["coverage"] = cov[0] / cov[1] if cov[1] else None
        g["kinds"] = {k: _mean(r.get("kinds", {}).get(k, 0.0) for r in rows)
                      for k in sorted({k for r in rows for k in r.get("kinds", {})})}  # fmt: skip
        g["never_0.9"] = sum(r["never_0.9"] for r in rows)
        g["never_1.0"] = sum(r["never_1.0"] for r in rows)
        ok = [
            r["stop_accuracy"] >= THRESHOLDS[0] - _EPS
            for r in rows
            if r["stop_accuracy"] is not None
        ]
        g["stop_ok_scenes"] = sum(ok) / len(ok) if ok else None
        g["saving_0.9"] = _mean(
            relative_saving(r["qc_0.9"], p["qc_0.9"]) for r, p in zip(rows, paper, strict=True)
        )
        g["saving_0.9_of_means"] = relative_saving(g["qc_0.9"], _mean(p["qc_0.9"] for p in paper))
        out[v] = g
    return out


def summarise(
    runs: Sequence[Mapping[str, Any]],
    specs: Sequence[SceneSpec],
    variants: Sequence[str],
    tau: float = TAU,
) -> dict[str, Any]:
    """Every table of the report from the finished runs.

    Returns
    -------
    dict
        ``scenes``: {scene: {variant: scene_summary}}; ``families``, ``bands``:
        {group: {variant: means over its scenes}}; ``overall``: {variant: means over every
        scene}; ``calibration``: {variant: {counts, bins, ece}}; ``best``: the variant with the
        largest mean per-scene saving in questions to accuracy 0.9 over the paper's;
        ``targets``: the three targets with their verdicts.
    """
    by: dict[tuple[str, str], list[Mapping[str, Any]]] = {}
    for r in runs:
        by.setdefault((r["scene"], r["variant"]), []).append(r)
    per_scene: dict[str, dict[str, Any]] = {}
    for spec in specs:
        row = {}
        for v in variants:
            mine = sorted(by.get((spec.key, v), []), key=lambda r: r["trial"])
            if mine:
                row[v] = scene_summary(mine, tau)
        if row:
            per_scene[spec.key] = row
    # comparisons are paired: only scenes where the paper's variant finished
    keys = [s.key for s in specs if PAPER in per_scene.get(s.key, {})]
    fams = {f: [s.key for s in specs if s.family == f and s.key in keys] for f in families(specs)}
    bands = {
        b: [s.key for s in specs if s.band == b and s.key in keys]
        for b in ("small", "medium", "large")
    }
    overall = _group(per_scene, keys, variants)
    calib = {}
    for v in variants:
        counts = merge_calibration(r["calibration"] for r in runs if r["variant"] == v)
        calib[v] = {
            "counts": counts,
            "bins": reliability(counts),
            "ece": expected_calibration_error(counts),
            "ece_all": expected_calibration_error(
                merge_calibration(
                    r["calibration_all"]
                    for r in runs
                    if r["variant"] == v and "calibration_all" in r
                )
            ),
        }
    family_tables = {f: _group(per_scene, k, variants) for f, k in fams.items() if k}
    best = best_variant(overall)
    return {
        "scenes": per_scene,
        "families": family_tables,
        "bands": {b: _group(per_scene, k, variants) for b, k in bands.items() if k},
        "overall": overall,
        "calibration": calib,
        "best": best,
        "targets": targets(overall, family_tables, calib, best),
    }


def profile_summary(
    runs: Sequence[Mapping[str, Any]], specs: Sequence[SceneSpec], variants: Sequence[str]
) -> dict[str, dict[str, Any]]:
    """The profile households per kind and variant, with and without profiles.

    Returns
    -------
    dict
        {kind: {variant: {"households", "without": means, "with": means, "change_0.9",
        "se_0.9"}}}; the means (over households of the mean over trials) are ``qc_0.9``
        (censored questions to owner accuracy 0.9), ``ari_after_u`` and ``subset_after_u``;
        ``change_0.9`` is with / without − 1 of the ``qc_0.9`` means, ``se_0.9`` the standard
        error (in questions) of the paired per-trial difference (None with one pair).
        Only households where both arms finished count.
    """
    by: dict[tuple[str, str, str], list[Mapping[str, Any]]] = {}
    for r in runs:
        by.setdefault((r["scene"], r["variant"], r["arm"]), []).append(r)
    out: dict[str, dict[str, Any]] = {}
    for kind in PROFILE_FAMILIES:
        table: dict[str, Any] = {}
        for v in variants:
            means: dict[str, list[dict[str, float]]] = {arm: [] for arm in ARMS}
            diffs: list[float] = []
            for spec in (s for s in specs if s.profiles == kind):
                pair = {arm: by.get((spec.key, v, arm), []) for arm in ARMS}
                if not all(pair.values()):
                    continue
                trials = {arm: {r["trial"]: r["metrics"] for r in pair[arm]} for arm in ARMS}
                for arm in ARMS:
                    ms = list(trials[arm].values())
                    means[arm].append(
                        {
                            "qc_0.9": float(np.mean([censored(m, THRESHOLDS[0]) for m in ms])),
                            "ari_after_u": float(np.mean([m["ari_after_u"] for m in ms])),
                            "subset_after_u": float(np.mean([m["subset_after_u"] for m in ms])),
                        }
                    )
                for t in sorted(set(trials["with"]) & set(trials["without"])):
                    diffs.append(
                        censored(trials["with"][t], THRESHOLDS[0])
                        - censored(trials["without"][t], THRESHOLDS[0])
                    )
            if not means["with"]:
                continue
            row: dict[str, Any] = {"households": len(means["with"])}
            for arm in ARMS:
                row[arm] = {k: float(np.mean([m[k] for m in means[arm]])) for k in means[arm][0]}
            base = row["without"]["qc_0.9"]
            row["change_0.9"] = row["with"]["qc_0.9"] / base - 1.0 if base > 0 else None
            d = np.asarray(diffs, dtype=float)
            row["se_0.9"] = float(d.std(ddof=1) / np.sqrt(d.size)) if d.size > 1 else None
            table[v] = row
        if table:
            out[kind] = table
    return out


def best_variant(overall: Mapping[str, Mapping[str, Any]]) -> str | None:
    """The non-paper variant with the largest mean saving to accuracy 0.9 (None: none ran)."""
    scored = [
        (g["saving_0.9"], v)
        for v, g in overall.items()
        if v != PAPER and g.get("saving_0.9") is not None
    ]
    return max(scored, key=lambda t: (t[0], -list(overall).index(t[1])))[1] if scored else None


#: The targets the report is checked against.
TARGET_SAVING = 0.25
TARGET_STOP_SCENES = 0.9
TARGET_ECE = 0.05


def targets(
    overall: Mapping[str, Mapping[str, Any]],
    family_tables: Mapping[str, Mapping[str, Mapping[str, Any]]],
    calib: Mapping[str, Mapping[str, Any]],
    best: str | None,
) -> list[dict[str, Any]]:
    """The three targets, each with ``target``, ``value``, ``met`` (True/False/None) and text.

    1. The best variant needs ≥ 25 % fewer questions than the paper's to reach accuracy 0.9
       (mean over scenes of the per-scene saving) and never more on any family.
    2. With τ the best variant stops with accuracy ≥ 0.9 on ≥ 90 % of the scenes.
    3. Its ECE (remaining candidates, every step) is ≤ 0.05.
    """
    out: list[dict[str, Any]] = []
    if best is None:
        return [
            {
                "target": t,
                "value": None,
                "met": None,
                "detail": "no variant besides the paper's ran",
            }
            for t in ("saving", "stop", "ece")
        ]
    g = overall[best]
    saving = g["saving_0.9"]
    worse = [
        f for f, t in family_tables.items()
        if best in t and PAPER in t and t[best]["qc_0.9"] > t[PAPER]["qc_0.9"] + _EPS
    ]  # fmt: skip
    out.append(
        {
            "target": "saving",
            "value": saving,
            "met": bool(saving is not None and saving >= TARGET_SAVING and not worse),
            "detail": f"{best}: mean per-scene saving {_pct(saving)} to accuracy 0.9 "
            f"(ratio of the means: {_pct(g['saving_0.9_of_means'])}); more questions than "
            f"the paper's in {len(worse)} famil{'y' if len(worse) == 1 else 'ies'}"
            + (f" ({', '.join(worse)})" if worse else ""),
            "worse_families": worse,
        }
    )
    ok = g["stop_ok_scenes"]
    out.append(
        {
            "target": "stop",
            "value": ok,
            "met": None if ok is None else bool(ok >= TARGET_STOP_SCENES - _EPS),
            "detail": f"{best}: accuracy at the stop ≥ 0.9 on {_pct(ok)} of the scenes, after "
            f"{_fmt(g['stop_questions'], 1)} questions on average"
            if ok is not None
            else "beliefs were not recorded",
        }
    )
    ece = calib[best]["ece"] if best in calib else None
    out.append(
        {
            "target": "ece",
            "value": ece,
            "met": None if ece is None else bool(ece <= TARGET_ECE + _EPS),
            "detail": f"{best}: ECE {_fmt(ece, 3)} (paper's method: "
            f"{_fmt(calib.get(PAPER, {}).get('ece'), 3)})"
            if ece is not None
            else "beliefs were not recorded",
        }
    )
    return out


def _pct(x: float | None) -> str:
    return "–" if x is None else f"{100 * x:.1f} %"


def _fmt(x: float | None, digits: int = 2) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


# -- the document ---------------------------------------------------------------------------
def run_benchmark(
    *,
    quick: bool = False,
    seed: int = 0,
    variants: Sequence[str] | None = None,
    trials: int | None = None,
    particles: int = 100,
    tau: float = TAU,
    workers: int = 1,
    backend: str = "loky",
    scheduler: str | None = None,
    client: Any | None = None,
    on_start: Callable[[int], None] | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    profiles: bool = True,
) -> dict[str, Any]:
    """Run the suite and return the results document (what ``results.json`` holds).

    The document: ``format``, ``versions``, ``config``, ``complete``, ``suite`` (every scene's
    parameters), ``runs`` (one record per scene × variant × trial, in that order),
    ``summary`` (:func:`summarise`) and ``execution`` (wall time, workers). With
    ``profiles`` (default) also the profile households: ``profile_suite``, ``profile_runs``
    (scene × variant × arm × trial) and ``summary["profiles"]`` (:func:`profile_summary`);
    ``profiles=False`` leaves them out (and those keys). Everything but the ``timing`` and
    ``execution`` keys is identical for the same seed whatever the backend or the number of
    workers.
    """
    from actowl.experiments.harness import timed_execute

    if trials is not None and trials < 1:
        raise BenchmarkError("--trials must be at least 1")
    if particles < 1:
        raise BenchmarkError("--particles must be at least 1")
    if not 0.0 < tau <= 1.0:
        raise BenchmarkError("--tau must be in (0, 1]")
    names = parse_variants(variants)
    specs = suite(quick)
    extra = profile_suite(quick, start=len(specs)) if profiles else []
    tasks = make_tasks(
        [*specs, *extra], names, seed=seed, trials=trials, particles=particles, tau=tau
    )
    if on_start is not None:
        on_start(len(tasks))
    records, interrupted, execution = timed_execute(
        tasks,
        workers=workers,
        backend=backend,
        scheduler=scheduler,
        client=client,
        on_done=on_done,
        run=run_benchmark_task,
        cost=task_cost,
    )
    return build_document(
        specs,
        names,
        tasks,
        records,
        config={
            "quick": quick,
            "seed": seed,
            "variants": names,
            "unavailable": {},
            "trials": trials,
            "particles": particles,
            "tau": tau,
        },
        interrupted=interrupted,
        execution=execution,
        profile_specs=extra if profiles else None,
    )


def build_document(
    specs: Sequence[SceneSpec],
    variants: Sequence[str],
    tasks: Sequence[BenchTask],
    records: Sequence[dict[str, Any]],
    *,
    config: Mapping[str, Any],
    interrupted: bool = False,
    execution: Mapping[str, Any] | None = None,
    profile_specs: Sequence[SceneSpec] | None = None,
) -> dict[str, Any]:
    """Assemble the document from finished records (any completion order); with
    ``profile_specs`` (a list, even empty) the profile households' part too."""
    from actowl.experiments.harness import versions

    rank = {v: i for i, v in enumerate(variants)}
    arm_rank = {"": 0, **{a: i for i, a in enumerate(ARMS)}}

    def order(r: Mapping[str, Any]) -> tuple[int, int, int, int]:
        return (r["index"], rank[r["variant"]], arm_rank[r.get("arm", "")], r["trial"])

    runs = sorted((r for r in records if "arm" not in r), key=order)
    profile_runs = sorted((r for r in records if "arm" in r), key=order)
    scenes = []
    for s in specs:
        sc = _scene(s)
        scenes.append(
            {**s.describe(), "name": sc.name, "classes": len(sc.classes),
             "shared_objects": sum(1 for o in sc.objects if o.owner == "shared")}
        )  # fmt: skip
    doc: dict[str, Any] = {
        "format": FORMAT,
        "versions": versions(),
        "config": dict(config),
        "complete": not interrupted and len(records) == len(tasks),
        "expected": len(tasks),
        "finished": len(records),
        "beliefs": any(r["beliefs"] for r in runs),
        "suite": scenes,
        "runs": runs,
        "summary": summarise(runs, specs, variants, float(config.get("tau", TAU))),
    }
    if profile_specs is not None:
        doc["config"]["profiles"] = True
        doc["profile_suite"] = [s.describe() for s in profile_specs]
        doc["profile_runs"] = profile_runs
        doc["summary"]["profiles"] = profile_summary(profile_runs, profile_specs, variants)
    if execution is not None:
        doc["execution"] = dict(execution)
    return doc

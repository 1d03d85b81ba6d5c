"""The paper's experiments: every method × trial of every experiment, in parallel.

A *task* is one trial of one method (or ablation) on one experiment's scene. It is a pure
function of its fields — the scene is bundled, the trial seed comes from
``trial_seeds(master seed, trials)`` and is the same for every method (a paired comparison) —
so running the tasks one by one, on a local process pool (joblib/loky) or on a Dask cluster
gives the same numbers.

The result is one JSON-able *document* (what ``results.json`` holds)::

    {"format": "actowl-experiment/1",
     "versions": {...}, "config": {...}, "complete": true,
     "experiments": {"exp1": {"scene", "title", "trials", "seeds": [...],
                              "runs": [run, ...],            # one per variant × trial
                              "summary": {variant: [row per step]},
                              "efficiency": {variant: {...}}}},
     "execution": {...}}                                     # wall-clock, workers, backend

Every wall-clock number lives under a key named ``timing`` (in each run) or in the top-level
``execution`` block, so :func:`strip_timing` leaves the deterministic part, which is identical
byte for byte for the same seed whatever the backend or the number of workers.
"""

from __future__ import annotations

import functools
import logging
import os
import platform
import time
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from actowl.engine.settings import Settings, option_name

FORMAT = "actowl-experiment/1"
TIMING_KEYS = ("timing", "execution")
#: Thresholds of the learning-efficiency table (questions needed to reach them).
THRESHOLDS = (0.9, 1.0)
_EPS = 1e-9


class ExperimentError(ValueError):
    """A user mistake in the experiment's options (one-line message)."""


@dataclass(frozen=True)
class Experiment:
    """One of the paper's experiments: a bundled scene and the paper's trial count."""

    key: str
    scene: str
    trials: int
    title: str
    paper_convergence: int


EXPERIMENTS: dict[str, Experiment] = {
    "exp1": Experiment(
        "exp1", "exp1-small-house", 20, "Experiment 1: small house, 3 users, 12 objects", 9
    ),
    "exp2": Experiment(
        "exp2",
        "exp2-small-house",
        20,
        "Experiment 2: small house, 3 users, 20 objects, contradicting colours, owned Box",
        16,
    ),
    "exp3": Experiment(
        "exp3", "exp3-laboratory", 10, "Experiment 3: laboratory, 7 users, 48 objects", 40
    ),
}

#: Variant name -> (method of ``run_trial``, ablation of ``LearnerConfig``).
VARIANTS: dict[str, tuple[str, str | None]] = {
    "actowl": ("actowl", None),
    "ig-min": ("ig-min", None),
    "random": ("random", None),
    "no-llm": ("no-llm", None),
    "llm-only": ("llm-only", None),
    "color-only": ("actowl", "color-only"),
    "position-only": ("actowl", "position-only"),
    "attribute-only": ("actowl", "attribute-only"),
}
#: Methods that are selectors themselves (a --selector cannot act on them).
SELF_SELECTING = ("ig-min", "random")
COMPARISON = ("actowl", "ig-min", "random", "no-llm", "llm-only")
ABLATION_VARIANTS = ("actowl", "color-only", "position-only", "attribute-only")


@dataclass(frozen=True)
class Task:
    """One trial of one variant on one experiment (a pure function of these fields)."""

    experiment: str
    scene: str
    variant: str
    trial: int
    seed: int
    particles: int = 100
    max_questions: int | None = None
    #: Learner settings changed from the paper's (JSON values; particles aside), applied to
    #: the model-based variants; IG-min and Random keep their own selector.
    settings: tuple[tuple[str, Any], ...] = ()


# -- one task -------------------------------------------------------------------------------
@functools.lru_cache(maxsize=8)
def _scene(name: str) -> Any:
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    path = bundled_scene_path(name)
    if path is None:
        raise ExperimentError(f"no bundled scene {name!r}")
    return load_scene(path)


@functools.lru_cache(maxsize=8)
def _priors(name: str) -> tuple[tuple[str, float], ...]:
    from actowl.experiments.simulation import class_priors

    return tuple(sorted(class_priors(_scene(name)).items()))


def _num(x: float | None, digits: int = 9) -> float | None:
    return None if x is None else round(float(x), digits)


def run_task(task: Task) -> dict[str, Any]:
    """Run one task and return its JSON-able record (``runs`` item of the document).

    The record holds the experiment, variant, method, ablation, trial index and seed, every
    step (``step, asked, ari, accuracy, object_id, answer, ig, utility, tied``) and, under
    ``timing``, the task's wall time and the per-step select/update seconds.
    """
    from actowl.engine.heap import keep_freed_memory
    from actowl.experiments.simulation import run_trial

    keep_freed_memory()  # the experiment's worker processes opt in as the CLI does
    method, ablation = VARIANTS[task.variant]
    scene = _scene(task.scene)
    priors = None if method == "no-llm" else dict(_priors(task.scene))
    config = task_settings(task)
    t0, c0 = time.perf_counter(), time.process_time()
    result = run_trial(
        scene, method, task.seed, config, max_questions=task.max_questions, priors=priors
    )
    seconds = time.perf_counter() - t0
    cpu = time.process_time()
    steps = [
        {
            "step": s.step,
            "asked": s.asked,
            "ari": _num(s.ari),
            "accuracy": _num(s.accuracy),
            "object_id": s.object_id,
            "answer": s.answer,
            "ig": _num(s.ig),
            "utility": _num(s.utility),
            "tied": s.tied,
        }
        for s in result.steps
    ]
    return {
        "experiment": task.experiment,
        "variant": task.variant,
        "method": method,
        "ablation": ablation,
        "trial": task.trial,
        "seed": task.seed,
        "steps": steps,
        "timing": {
            "seconds": round(seconds, 6),
            "cpu_seconds": round(cpu - c0, 6),
            # the worker's CPU since it started (imports included), for the run's total
            "worker": os.getpid(),
            "worker_cpu_seconds": round(cpu, 6),
            "select_seconds": [round(s.select_seconds, 6) for s in result.steps],
            "update_seconds": [round(s.update_seconds, 6) for s in result.steps],
        },
    }


def task_settings(task: Task) -> Settings | None:
    """The learner settings of a task's variant (None for LLM-only, which builds none)."""
    method, ablation = VARIANTS[task.variant]
    if method == "llm-only":
        return None
    changes = dict(task.settings)
    if method in SELF_SELECTING:
        changes.pop("selector", None)
    return Settings.from_json({**changes, "particles": task.particles, "ablation": ablation})


def acting_variants(settings: Settings, variants: Sequence[str]) -> list[str]:
    """The variants that a change of the settings acts on.

    Raises
    ------
    ExperimentError
        When a changed setting acts on none of ``variants`` (one line naming both).
    """
    changed = {k for k in settings.changed() if k != "particles"}
    if "ablation" in changed:
        raise ExperimentError(
            "--ablation is chosen by the experiment's variants: use --methods color-only, ..."
        )
    model = [v for v in variants if VARIANTS[v][0] != "llm-only"]
    selecting = [v for v in model if VARIANTS[v][0] not in SELF_SELECTING]
    if "selector" in changed and not selecting:
        raise ExperimentError(
            f"--selector cannot act on --methods {','.join(variants)} "
            "(ig-min and random are selectors themselves, llm-only builds no learner)"
        )
    if changed and not model:
        first = option_name(sorted(changed)[0])
        raise ExperimentError(f"{first} cannot act on --methods llm-only (it builds no learner)")
    return model


# -- the task list --------------------------------------------------------------------------
def parse_experiments(names: Sequence[str]) -> list[str]:
    """``exp1``/``exp2``/``exp3``/``all`` (any mix) → experiment keys in order."""
    keys: list[str] = []
    for name in names:
        for part in str(name).split(","):
            part = part.strip().lower()
            if not part:
                continue
            if part == "all":
                keys.extend(EXPERIMENTS)
            elif part in EXPERIMENTS:
                keys.append(part)
            else:
                raise ExperimentError(
                    f"unknown experiment {part!r} (expected {', '.join(EXPERIMENTS)} or all)"
                )
    if not keys:
        raise ExperimentError("name an experiment: exp1, exp2, exp3 or all")
    return list(dict.fromkeys(keys))


def parse_variants(value: str | Sequence[str] | None) -> list[str]:
    """A comma-separated list (or sequence) of variant names; None → all variants."""
    names = parse_names(value, list(VARIANTS), "--methods", "method", ExperimentError)
    return list(VARIANTS) if names is None else names


def make_tasks(
    experiments: Sequence[str],
    *,
    seed: int = 0,
    trials: int | None = None,
    variants: Sequence[str] | None = None,
    particles: int = 100,
    max_questions: int | None = None,
    settings: Settings | None = None,
) -> list[Task]:
    """Every experiment × variant × trial, in document order.

    ``trials`` None takes each experiment's paper count (20, 20, 10). Every variant of an
    experiment gets the same trial seeds ``trial_seeds(seed, trials)``.
    """
    from actowl.experiments.simulation import trial_seeds

    variants = list(VARIANTS) if variants is None else list(variants)
    changes = _changes(settings, variants)
    tasks = []
    for key in experiments:
        exp = EXPERIMENTS[key]
        n = exp.trials if trials is None else trials
        seeds = trial_seeds(seed, n)
        for variant in variants:
            for j, s in enumerate(seeds):
                tasks.append(Task(key, exp.scene, variant, j, s, particles, max_questions, changes))
    return tasks


def _changes(settings: Settings | None, variants: Sequence[str]) -> tuple[tuple[str, Any], ...]:
    if settings is None:
        return ()
    acting_variants(settings, variants)
    return tuple((k, v) for k, v in settings.changed().items() if k != "particles")


def _cost(task: Task) -> int:
    """The relative cost of a task, to start the longest first so that workers finish together.

    A trial asks Q questions (every candidate: all N objects without the pre-classification,
    the owned ones with it, at most ``max_questions``) and each question costs a rebuild over
    the N objects and a look at the remaining candidates, so the cost is about N·Q; the
    language-only method has no model and costs about a twentieth of that.
    """
    n = len(_scene(task.scene).objects)
    method, _ = VARIANTS[task.variant]
    if method == "no-llm":
        q = n
    else:
        owned = dict(_priors(task.scene))
        q = sum(1 for o in _scene(task.scene).objects if owned.get(o.class_, 1.0) >= 0.5)
    if task.max_questions is not None:
        q = min(q, task.max_questions)
    cost = n * max(q, 1)
    return cost // 20 if method == "llm-only" else cost


# -- executors ------------------------------------------------------------------------------
def _serial(tasks: Sequence[Any], run: Callable[[Any], dict[str, Any]]) -> Iterator[dict[str, Any]]:
    for t in tasks:
        yield run(t)


def _loky(
    tasks: Sequence[Any], workers: int, run: Callable[[Any], dict[str, Any]]
) -> Iterator[dict[str, Any]]:
    from joblib import Parallel, delayed

    parallel = Parallel(
        n_jobs=workers, backend="loky", return_as="generator_unordered", batch_size=1
    )
    yield from parallel(delayed(run)(t) for t in tasks)


def connect_dask(scheduler: str | None, workers: int) -> tuple[Any, Any]:
    """A Dask client: to ``scheduler`` if given, else to a new LocalCluster of ``workers``.

    Returns (client, cluster-or-None). Raises ExperimentError if the scheduler is unreachable
    or Dask is not installed.
    """
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ExperimentError(
            "--backend dask needs dask[distributed] (pip install 'actowl[dask]')"
        ) from exc
    if scheduler:
        try:
            return Client(scheduler, timeout="3s", set_as_default=False), None
        except (OSError, TimeoutError, ValueError) as exc:
            first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise ExperimentError(f"--scheduler: cannot reach {scheduler}: {first}") from exc
    # The workers' own log lines are silenced below CRITICAL: a trial's error reaches the run
    # through its future (and is reported as one line), while a stop (Ctrl-C, SIGTERM) that
    # closes the scheduler first would otherwise let a worker print a heartbeat traceback.
    # The scheduler's own HTTP server (health and metrics; no dashboard) takes another port
    # when its default one is taken, e.g. by another Dask cluster: nothing of the run's.
    with warnings.catch_warnings():
        warnings.filterwarnings(
            "ignore", message=r"Port \d+ is already in use", category=UserWarning
        )
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        )
    return Client(cluster, set_as_default=False), cluster


@contextmanager
def dask_client(backend: str, scheduler: str | None, workers: int) -> Iterator[Any]:
    """The Dask client a run uses (None for ``loky``), closed with its cluster at the end."""
    if backend != "dask":
        yield None
        return
    client, cluster = connect_dask(scheduler, workers)
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def parse_names(
    value: str | Sequence[str] | None,
    known: Sequence[str],
    option: str,
    what: str,
    error: type[ValueError],
) -> list[str] | None:
    """A comma-separated list (or sequence) of names from ``known``, in order, once each;
    None when ``value`` is None. Unknown or no names raise ``error`` naming ``option``."""
    if value is None:
        return None
    items = value.split(",") if isinstance(value, str) else [p for v in value for p in v.split(",")]
    out = []
    for item in (i.strip() for i in items):
        if not item:
            continue
        if item not in known:
            raise error(f"{option}: unknown {what} {item!r} (expected some of {', '.join(known)})")
        out.append(item)
    if not out:
        raise error(f"{option}: name at least one {what}")
    return list(dict.fromkeys(out))


def _dask(
    tasks: Sequence[Any],
    workers: int,
    scheduler: str | None,
    client: Any | None = None,
    run: Callable[[Any], dict[str, Any]] | None = None,
) -> Iterator[dict[str, Any]]:
    from dask.distributed import as_completed

    cluster = None
    own = client is None
    if client is None:
        client, cluster = connect_dask(scheduler, workers)
    futures: list[Any] = []
    try:
        futures = client.map(run or run_task, list(tasks), pure=False)
        for fut in as_completed(futures, loop=client.loop):
            yield fut.result()
    finally:
        for fut in futures:
            fut.cancel()
        if own:
            client.close()
            if cluster is not None:
                cluster.close()


#: The message of joblib's warning that the tasks running when a run stops were cancelled.
_CANCELLED = r".* tasks which were still being processed by the workers have been cancelled"


def execute(
    tasks: Sequence[Any],
    *,
    workers: int = 1,
    backend: str = "loky",
    scheduler: str | None = None,
    client: Any | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    run: Callable[[Any], dict[str, Any]] = run_task,
    cost: Callable[[Any], float] | None = None,
) -> tuple[list[dict[str, Any]], bool]:
    """Run the tasks; return (finished records, interrupted).

    ``run`` (a picklable module-level function: task -> record, default :func:`run_task`)
    and ``cost`` (task -> relative cost, largest first; default the experiment tasks' own)
    let other task kinds (the benchmark's) use the same executors.

    Ctrl-C (KeyboardInterrupt) stops the run; the records finished so far are returned with
    ``interrupted = True``; ``actowl experiment`` and ``actowl benchmark`` turn SIGTERM into
    the same KeyboardInterrupt. On that path the tasks still running are abandoned: the loky
    workers are killed (joblib's abort when its generator is closed or interrupted), Dask's
    futures cancelled. Order of the returned records is completion order.
    """
    if workers < 1:
        raise ExperimentError("--workers must be at least 1")
    if backend not in ("loky", "dask"):
        raise ExperimentError(f"--backend: {backend!r} is not one of loky, dask")
    if scheduler and backend != "dask":
        raise ExperimentError("--scheduler needs --backend dask")
    order = sorted(tasks, key=cost or _cost, reverse=True)
    if backend == "dask":
        iterator = _dask(order, workers, scheduler, client, run)
    elif workers == 1:
        iterator = _serial(order, run)
    else:
        iterator = _loky(order, workers, run)
    done: list[dict[str, Any]] = []
    interrupted = False
    try:
        for record in iterator:
            done.append(record)
            if on_done is not None:
                on_done(record)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        close = getattr(iterator, "close", None)
        if close is not None:
            try:
                with warnings.catch_warnings():
                    # joblib's advice when a generator is left early; here that is the stop
                    warnings.filterwarnings("ignore", _CANCELLED, UserWarning)
                    close()
            except KeyboardInterrupt:  # pragma: no cover - a second Ctrl-C while closing
                interrupted = True
    return done, interrupted


# -- summaries ------------------------------------------------------------------------------
def _values(steps: Sequence[Any], key: str) -> list[tuple[int, float]]:
    out = []
    for s in steps:
        v = s[key] if isinstance(s, Mapping) else getattr(s, key)
        a = s["asked"] if isinstance(s, Mapping) else s.asked
        out.append((int(a), float(v)))
    return out


def questions_to_reach(
    steps: Sequence[Any], threshold: float, metric: str = "ari", *, stay: bool = False
) -> int | None:
    """Questions asked when ``metric`` first reaches ``threshold`` (None: never).

    Parameters
    ----------
    steps : sequence of StepRecord or step dicts, in step order
    threshold : float
        ``metric ≥ threshold`` counts (1.0 is matched up to 1e-9).
    metric : ``ari`` or ``accuracy``
    stay : bool
        Count the first step from which the metric stays at or above the threshold to the end
        of the trial instead of the first step that reaches it.
    """
    vals = _values(steps, metric)
    ok = [v >= threshold - _EPS for _, v in vals]
    if not stay:
        return next((a for (a, _), good in zip(vals, ok) if good), None)
    answer = None
    for (a, _), good in zip(reversed(vals), reversed(ok)):
        if not good:
            break
        answer = a
    return answer


def efficiency(
    trials: Sequence[Any], metric: str = "ari", thresholds: Sequence[float] = THRESHOLDS
) -> dict[str, dict[str, Any]]:
    """The learning-efficiency table of one method: questions needed per threshold.

    Parameters
    ----------
    trials : sequence of TrialResult, or of run records (dicts with ``steps``)
    metric : ``ari`` or ``accuracy``

    Returns
    -------
    dict
        Keyed ``"≥0.9"``/``"=1.0"`` style labels (see :func:`threshold_label`), each with
        ``first_mean`` (mean questions over the trials that reach it, None if none do),
        ``first_never`` (trials that never reach it), ``stay_mean``, ``stay_never`` (the same
        for "from then on stays at or above it") and ``trials``.
    """
    out = {}
    for th in thresholds:
        row: dict[str, Any] = {"trials": len(trials)}
        for kind, stay in (("first", False), ("stay", True)):
            qs = [
                questions_to_reach(
                    t["steps"] if isinstance(t, Mapping) else t.steps, th, metric, stay=stay
                )
                for t in trials
            ]
            got = [q for q in qs if q is not None]
            row[f"{kind}_mean"] = round(float(np.mean(got)), 6) if got else None
            row[f"{kind}_never"] = len(qs) - len(got)
        out[threshold_label(th)] = row
    return out


def threshold_label(threshold: float) -> str:
    return "=1.0" if threshold >= 1.0 - _EPS else f"≥{threshold:g}"


def _stats(values: Sequence[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    a = np.asarray(values, dtype=float)
    return round(float(a.mean()), 6), round(float(a.std()), 6)


def summarise_runs(runs: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per step: ARI mean/std, accuracy mean/std, mean questions asked, and the exact IG of
    the chosen object (mean/std over the trials that asked at that step).

    Trials that stop early carry their last ARI and accuracy forward (as ``summarise``).
    """
    if not runs:
        return []
    longest = max(len(r["steps"]) for r in runs)
    rows = []
    for j in range(longest):
        recs = [r["steps"][min(j, len(r["steps"]) - 1)] for r in runs]
        live = [r["steps"][j] for r in runs if j < len(r["steps"])]
        ari_m, ari_s = _stats([s["ari"] for s in recs])
        acc_m, acc_s = _stats([s["accuracy"] for s in recs])
        igs = [s["ig"] for s in live if s.get("ig") is not None]
        ig_m, ig_s = _stats(igs)
        rows.append(
            {
                "step": j - 1,
                "asked_mean": round(float(np.mean([s["asked"] for s in recs])), 6),
                "ari_mean": ari_m,
                "ari_std": ari_s,
                "accuracy_mean": acc_m,
                "accuracy_std": acc_s,
                "ig_mean": ig_m,
                "ig_std": ig_s,
                "ig_trials": len(igs),
                "tied_trials": sum(1 for s in live if (s.get("tied") or 0) > 1),
            }
        )
    return rows


def timing_medians(runs: Sequence[Mapping[str, Any]]) -> dict[str, float | None]:
    """Median seconds per question of selection and of the model update (steps ≥ 1)."""
    sel, upd, total = [], [], []
    for r in runs:
        t = r.get("timing")
        if not t:
            continue
        sel.extend(t["select_seconds"][2:])
        upd.extend(t["update_seconds"][2:])
        total.append(t["seconds"])
    med = lambda v: round(float(np.median(v)), 6) if v else None  # noqa: E731
    return {
        "select_median_seconds": med(sel),
        "update_median_seconds": med(upd),
        "trial_median_seconds": med(total),
    }


# -- the document ---------------------------------------------------------------------------
def versions() -> dict[str, str]:
    """The versions of Python and of the packages the results depend on (read, not imported)."""
    from importlib.metadata import version

    import actowl

    return {
        "actowl": actowl.__version__,
        "python": platform.python_version(),
        **{name: version(name) for name in ("numpy", "joblib")},
    }


def build_document(
    experiments: Sequence[str],
    tasks: Sequence[Task],
    records: Sequence[dict[str, Any]],
    *,
    seed: int,
    variants: Sequence[str],
    particles: int,
    max_questions: int | None,
    interrupted: bool = False,
    execution: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """Assemble results.json's document from finished records (any completion order).

    The ``config`` block names the learner settings changed from the paper's (``settings``)
    only when some are.
    """
    from actowl.experiments.simulation import trial_seeds

    rank = {v: i for i, v in enumerate(variants)}
    by_exp: dict[str, list[dict[str, Any]]] = {k: [] for k in experiments}
    for r in records:
        by_exp[r["experiment"]].append(r)
    exps: dict[str, Any] = {}
    for key in experiments:
        exp = EXPERIMENTS[key]
        n = sum(1 for t in tasks if t.experiment == key and t.variant == variants[0])
        runs = sorted(by_exp[key], key=lambda r: (rank[r["variant"]], r["trial"]))
        summary, eff, acc_eff, timing = {}, {}, {}, {}
        for v in variants:
            mine = [r for r in runs if r["variant"] == v]
            if not mine:
                continue
            summary[v] = summarise_runs(mine)
            eff[v] = efficiency(mine, "ari")
            acc_eff[v] = efficiency(mine, "accuracy")
            timing[v] = timing_medians(mine)
        scene = _scene(exp.scene)
        exps[key] = {
            "scene": exp.scene,
            "title": exp.title,
            "objects": len(scene.objects),
            "owners": len(scene.owners),
            "trials": n,
            "seeds": trial_seeds(seed, n),
            "finished": len(runs),
            "expected": sum(1 for t in tasks if t.experiment == key),
            "paper_convergence_step": exp.paper_convergence,
            "summary": summary,
            "efficiency": {"ari": eff, "accuracy": acc_eff},
            "timing": timing,
            "runs": runs,
        }
    doc: dict[str, Any] = {
        "format": FORMAT,
        "versions": versions(),
        "config": {
            "experiments": list(experiments),
            "methods": list(variants),
            "seed": seed,
            "particles": particles,
            "max_questions": max_questions,
            "trials": {k: exps[k]["trials"] for k in experiments},
        },
        "complete": not interrupted and len(records) == len(tasks),
        "experiments": exps,
    }
    changed = dict(tasks[0].settings) if tasks else {}
    if changed:
        doc["config"]["settings"] = changed
    if execution is not None:
        doc["execution"] = dict(execution)
    return doc


def strip_timing(doc: Any) -> Any:
    """A copy of the document without any wall-clock field (the deterministic part)."""
    if isinstance(doc, Mapping):
        return {k: strip_timing(v) for k, v in doc.items() if k not in TIMING_KEYS}
    if isinstance(doc, list):
        return [strip_timing(v) for v in doc]
    return doc


def run_experiments(
    experiments: Sequence[str],
    *,
    seed: int = 0,
    trials: int | None = None,
    variants: Sequence[str] | None = None,
    particles: int = 100,
    max_questions: int | None = None,
    settings: Settings | None = None,
    workers: int = 1,
    backend: str = "loky",
    scheduler: str | None = None,
    client: Any | None = None,
    on_start: Callable[[int], None] | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """Run experiments and return the results document (see the module docstring).

    Parameters
    ----------
    experiments : keys of EXPERIMENTS
    trials : int, optional
        Overrides every experiment's paper trial count.
    variants : names of VARIANTS, optional (default all)
    workers : int
        Local processes (loky) or LocalCluster workers (dask without ``scheduler``).
    backend : ``loky`` or ``dask``
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:8786``); with ``backend="dask"`` only.
    client : dask.distributed.Client, optional
        An existing client (the caller keeps ownership).
    on_start, on_done : callables, optional
        Called with the number of tasks, and with every finished record (progress bars).

    The document's ``complete`` is False if the run was interrupted (Ctrl-C); it then holds
    the trials that finished.
    """
    if trials is not None and trials < 1:
        raise ExperimentError("--trials must be at least 1")
    if particles < 1:
        raise ExperimentError("--particles must be at least 1")
    if max_questions is not None and max_questions < 0:
        raise ExperimentError("--max-questions must be at least 0")
    variants = list(VARIANTS) if variants is None else list(variants)
    tasks = make_tasks(
        experiments,
        seed=seed,
        trials=trials,
        variants=variants,
        particles=particles,
        max_questions=max_questions,
        settings=settings,
    )
    if on_start is not None:
        on_start(len(tasks))
    records, interrupted, execution = timed_execute(
        tasks, workers=workers, backend=backend, scheduler=scheduler, client=client, on_done=on_done
    )
    return build_document(
        experiments,
        tasks,
        records,
        seed=seed,
        variants=variants,
        particles=particles,
        max_questions=max_questions,
        interrupted=interrupted,
        execution=execution,
    )


def timed_execute(
    tasks: Sequence[Any], **options: Any
) -> tuple[list[dict[str, Any]], bool, dict[str, Any]]:
    """:func:`execute` the tasks and time it: (records, interrupted, the ``execution`` block).

    ``options`` are :func:`execute`'s; the run commands of ``experiment`` and ``benchmark``
    both go through here, so both report wall and CPU time the same way.
    """
    t0, c0 = time.perf_counter(), time.process_time()
    records, interrupted = execute(tasks, **options)
    execution = execution_record(
        backend=options.get("backend", "loky"),
        workers=options.get("workers", 1),
        scheduler=options.get("scheduler"),
        seconds=time.perf_counter() - t0,
        tasks=len(tasks),
        finished=len(records),
        interrupted=interrupted,
        cpu_seconds=cpu_seconds(records, time.process_time() - c0),
    )
    return records, interrupted, execution


def cpu_seconds(records: Sequence[Mapping[str, Any]], own: float) -> float:
    """CPU seconds of a run: this process's ``own`` plus every other worker's whole life.

    Each record carries its worker's process id and CPU time when the task ended; a worker's
    last record gives its total (start-up and imports included). Tasks run in this process
    are already in ``own``.
    """
    me = os.getpid()
    workers: dict[int, float] = {}
    for rec in records:
        t = rec.get("timing", {})
        pid = t.get("worker")
        if pid is not None and pid != me:
            workers[pid] = max(workers.get(pid, 0.0), float(t["worker_cpu_seconds"]))
    return round(own + sum(workers.values()), 3)


def cpu_count() -> int:
    return os.cpu_count() or 1


def execution_record(
    *,
    backend: str,
    workers: int,
    scheduler: str | None,
    seconds: float,
    tasks: int,
    finished: int,
    interrupted: bool,
    cpu_seconds: float | None = None,
) -> dict[str, Any]:
    """How a run was executed (the ``execution`` block of results.json)."""
    return {
        "backend": backend,
        "workers": workers,
        "scheduler": scheduler,
        "total_seconds": round(seconds, 3),
        "cpu_seconds": cpu_seconds,
        "tasks": tasks,
        "finished": finished,
        "interrupted": interrupted,
        "machine": platform.machine(),
        "processor_count": cpu_count(),
    }


def task_fields(task: Task) -> dict[str, Any]:
    return asdict(task)

"""Every option of the learner in one frozen, declaratively validated value.

:class:`Settings` is the one home of the learner's options. Each field carries its constraint
in its metadata (a :class:`Rule`: the allowed values or bounds, whether ``None`` is allowed,
the help text), in the manner of scikit-learn's ``_parameter_constraints``; ``__post_init__``
checks every field against its rule and then every combination in :data:`REQUIRES` (an option
that cannot act without another is refused, naming both, never silently ignored).

The command line builds its options from the same table (``actowl.cli.options``); stores keep
the settings whole as JSON (:meth:`Settings.to_json` / :meth:`Settings.from_json`); the
benchmark's variants and the experiments' tasks are settings too. Adding an option is one
field here (with its rule), the component that uses it, and its tests.

Named presets (:data:`PRESETS`): ``paper`` is the paper's method (the default of ``simulate``
and ``experiment``); ``recommended`` is the benchmark's best measured combination
(docs/improvements.md), the default of the robot-facing ``ask`` and ``serve`` for new stores.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

# numpy-free modules: the settings (and the command line's --help) load no arrays
from actowl.core.spec import ABLATIONS, Hyperparameters
from actowl.policies.spec import CALIBRATIONS, DEVIATION_PRIOR, check_prior
from actowl.policies.spec import SELECTORS as BUILTIN_SELECTORS

#: Modality weights a scene or the settings may give, and the per-block attribute weights.
MODALITIES = ("position", "attribute", "answer", "use", "embedding")
BLOCKS = ("class", "color", "size", "shape")
#: The most objects one which-mine question may be about (its replies are 2^k subsets).
SUBSET_SIZE_MAX = 8
#: Upper limits of the sizes (a typo of 1e6 particles is refused, not allocated).
MAX_PARTICLES = 100_000
#: How much of an answer an owner profile's guess is worth by default (docs/profiles.md has
#: the measurement that chose it).
PROFILE_WEIGHT = 0.5
MAX_CONCEPTS = 1_000
MAX_PSEUDO_ANSWERS = 10_000
MAX_SWEEPS = 100


def _selectors() -> tuple[str, ...]:
    from actowl.policies.selection import available_selectors

    return tuple(available_selectors())


@dataclass(frozen=True)
class Rule:
    """The constraint of one setting.

    Attributes
    ----------
    help : str
        One line for ``--help`` and the docs.
    choices : tuple of str or callable returning one, optional
        The allowed values of a string setting.
    low, high : float, optional
        Inclusive bounds of a number (``open_low``: the lower bound is excluded).
    kind : type
        ``int``, ``float``, ``str`` or ``bool``; numbers must be finite, bools are never numbers.
    nullable : bool
        ``None`` is allowed (it means "the scene's / the method's default").
    cli : bool
        Offered as a command-line option (``--name-with-dashes``).
    """

    help: str
    kind: type = str
    choices: tuple[str, ...] | Callable[[], tuple[str, ...]] | None = None
    low: float | None = None
    high: float | None = None
    open_low: bool = False
    nullable: bool = False
    cli: bool = True
    #: Values known to be allowed without calling ``choices`` (the built-in selectors: a
    #: plugin's name makes the registry look for entry points).
    known: tuple[str, ...] = ()

    def allowed(self) -> tuple[str, ...] | None:
        return self.choices() if callable(self.choices) else self.choices

    def check(self, name: str, value: Any) -> str | None:
        """The problem with ``value`` (None: it is allowed)."""
        flag = option_name(name)
        if value is None:
            return None if self.nullable else f"{flag}: a value is required"
        if self.kind is bool:
            return None if isinstance(value, bool) else f"{flag}: expected true or false"
        if self.kind in (int, float):
            if isinstance(value, bool) or not isinstance(value, int | float):
                return f"{flag}: expected a number, got {value!r}"
            if self.kind is int and not float(value).is_integer():
                return f"{flag}: expected a whole number, got {value!r}"
            if not math.isfinite(value):
                return f"{flag}: expected a finite number, got {value!r}"
            if self.low is not None and (value <= self.low if self.open_low else value < self.low):
                return (
                    f"{flag}: must be {'>' if self.open_low else '>='} {self.low:g}, got {value:g}"
                )
            if self.high is not None and value > self.high:
                return f"{flag}: must be <= {self.high:g}, got {value:g}"
            return None
        if not isinstance(value, str):
            return f"{flag}: expected a name, got {value!r}"
        if value in self.known:
            return None
        allowed = self.allowed()
        if allowed is not None and value not in allowed:
            return f"{flag}: {value!r} is not one of {', '.join(allowed)}"
        return None


def option_name(name: str) -> str:
    """The command-line spelling of a setting (``pseudo_answers`` → ``--pseudo-answers``)."""
    return "--" + name.replace("_", "-")


class FrozenWeights(Mapping[str, float]):
    """A read-only copy of the modality weights :class:`Settings` was given.

    Equal to any mapping with the same items, and hashable (so that the settings are): the
    caller's dict may change afterwards without changing the settings or escaping their
    validation. Plain data inside (a dict), so that it pickles as the settings do.
    """

    def __init__(self, weights: Mapping[str, float]):
        self._items = dict(weights)

    def __getitem__(self, key: str) -> float:
        return self._items[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __hash__(self) -> int:
        return hash(frozenset(self._items.items()))

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._items!r})"


def _rule(rule: Rule, default: Any = None, factory: Callable[[], Any] | None = None) -> Any:
    if factory is not None:
        return field(default_factory=factory, metadata={"rule": rule})
    return field(default=default, metadata={"rule": rule})


@dataclass(frozen=True)
class Settings:
    """Every option of a learner (each default is the paper's or docs/method.md's).

    Attributes
    ----------
    particles : int
        R (paper: 100).
    selector : str
        ``paper-ig`` (the paper's estimator), ``exact-ig``, ``ig-min``, ``random``,
        ``lookahead`` / ``expected-accuracy`` (the expected change of every owner marginal),
        ``hybrid`` (exact IG plus the chance the current guess is wrong), or a selector a
        plugin registered (:mod:`actowl.policies.selection`).
    pseudo_answers : int
        J for ``paper-ig`` (paper: 10).
    concepts, components : int or None
        L and K; None takes the scene's ``model`` block, else L = U + 1 and K = areas or L.
    weights : mapping, "auto" or None
        Modality weights {position, attribute, answer, use, embedding} and optionally per-block
        attribute weights {class, color, size, shape}; None takes the scene's, else the
        paper's (1, 1, 5). ``"auto"`` learns position and block weights from the answers
        (:mod:`actowl.policies.relevance`). A mapping is kept as a read-only copy
        (:class:`FrozenWeights`), so the settings stay as validated and are hashable.
    pseudo_answer_weight : float or None
        ω of the ``Shared`` pseudo-answers of the pre-classification; None = ω_answer.
    ablation : str or None
        ``color-only``, ``position-only`` or ``attribute-only``.
    rejuvenation : int
        Gibbs sweeps over (C, i) after each UPDATE-MODEL (0 = plain RBPF, as the paper).
    map_rule : {"joint", "weight"}
        Which particle's C_{1:N} is the point estimate for the ARI.
    update : {"auto", "rebuild", "incremental"}
        UPDATE-MODEL after an answer: ``rebuild`` reprocesses every object, answered first;
        ``incremental`` reweights the particles by the answer's predictive and redraws that
        object; ``auto`` rebuilds up to ``REBUILD_MAX_OBJECTS`` objects and is incremental
        beyond (docs/method.md).
    sharedness : {"hard", "soft"}
        How the pre-classification is used: ``hard`` (the paper) never asks a shared-classified
        object; ``soft`` makes the language's confidence a prior and keeps them candidates.
    elimination : float or None
        Strength of the concept → owner matching prior; None = off (the paper).
    reliability : {"trust", "fixed", "learn"}
        How far an answer is believed (docs/people.md).
    reliability_value : float
        With ``fixed``: the probability an answer is right; with ``learn``: the prior mean.
    use_observations : bool
        Use who was seen using an object as a weak modality (weight ``use``, default 1).
    reask_limit : int or None
        How many more times a contradicted object may be asked (None: 0 with ``trust``, 2
        otherwise).
    skip_cooldown : int
        After "I don't know" an object is left out for this many questions.
    calibration : {"none", "deviation"}
        ``deviation`` learns how often objects nobody answered about depart from the model's
        prediction (:mod:`actowl.policies.calibration`); ``none`` reads the model as it is.
    deviation_prior : (mean, strength)
        The prior of that rate: ``strength`` answers' worth at rate ``mean``.
    profile_weight : float in [0, 1]
        How much of an answer the owner prior from the scene's profiles is worth
        (docs/profiles.md; learned from the answers with ``weights="auto"``). Scenes without
        profiles are not affected.
    hyper : Hyperparameters
    """

    particles: int = _rule(Rule("particles R", int, low=1, high=MAX_PARTICLES), 100)
    selector: str = _rule(
        Rule("question selector", choices=_selectors, known=BUILTIN_SELECTORS), "paper-ig"
    )
    pseudo_answers: int = _rule(
        Rule("pseudo-answers J of the paper's IG", int, low=1, high=MAX_PSEUDO_ANSWERS), 10
    )
    concepts: int | None = _rule(
        Rule("concepts L (default: the scene's, else owners + 1)", int, low=1,
             high=MAX_CONCEPTS, nullable=True)
    )  # fmt: skip
    components: int | None = _rule(
        Rule("position components K (default: the scene's areas)", int, low=1,
             high=MAX_CONCEPTS, nullable=True)
    )  # fmt: skip
    weights: Mapping[str, float] | str | None = _rule(
        Rule("modality weights: 'auto' learns position and per-block attribute weights",
             choices=("auto",), nullable=True)
    )  # fmt: skip
    pseudo_answer_weight: float | None = _rule(
        Rule("weight of the Shared pseudo-answers (default: the answer weight)", float,
             low=0.0, high=1e6, nullable=True)
    )  # fmt: skip
    ablation: str | None = _rule(Rule("feature ablation", choices=ABLATIONS, nullable=True))
    rejuvenation: int = _rule(
        Rule("Gibbs sweeps after each update (0: the paper's plain filter)", int, low=0,
             high=MAX_SWEEPS), 0
    )  # fmt: skip
    map_rule: str = _rule(
        Rule("point estimate for ARI: joint (posterior mode among particles) or weight",
             choices=("joint", "weight")), "joint"
    )  # fmt: skip
    update: str = _rule(
        Rule("UPDATE-MODEL after an answer (auto: rebuild up to 200 objects)",
             choices=("auto", "rebuild", "incremental")), "auto"
    )  # fmt: skip
    sharedness: str = _rule(
        Rule(
            "pre-classification: hard (the paper) or soft (P(owned) as a prior)",
            choices=("hard", "soft"),
        ),
        "hard",
    )
    elimination: float | None = _rule(
        Rule("strength of the owner-elimination prior (default: off)", float, low=0.0,
             high=1e6, nullable=True)
    )  # fmt: skip
    reliability: str = _rule(
        Rule("how far answers are believed (trust: the paper)",
             choices=("trust", "fixed", "learn")), "trust"
    )  # fmt: skip
    use_observations: bool = _rule(Rule("use who was seen using an object", bool, cli=False), True)
    reliability_value: float = _rule(
        Rule("with fixed: P(an answer is right); with learn: its prior mean", float, low=0.0,
             high=1.0, open_low=True), 0.9
    )  # fmt: skip
    reask_limit: int | None = _rule(
        Rule("re-asks of a contradicted object (default: 0 with trust, else 2)", int, low=0,
             high=100, nullable=True)
    )  # fmt: skip
    skip_cooldown: int = _rule(
        Rule('questions an object waits after "I don\'t know"', int, low=0, high=10_000), 3
    )
    calibration: str = _rule(
        Rule("read-out calibration (deviation: learn how often objects break the pattern)",
             choices=CALIBRATIONS), "none"
    )  # fmt: skip
    deviation_prior: tuple[float, float] = _rule(
        Rule("prior (mean, strength) of the deviation rate", cli=False), DEVIATION_PRIOR
    )
    profile_weight: float = _rule(
        Rule("how much of an answer an owner profile's guess is worth (0: profiles unused)",
             float, low=0.0, high=1.0), PROFILE_WEIGHT
    )  # fmt: skip
    hyper: Hyperparameters = _rule(
        Rule("hyperparameters of the model", cli=False), factory=Hyperparameters
    )
    # -- conformal owner sets, question kinds, responders (docs/kinds.md) -------------
    stop_level: float | None = _rule(
        Rule("stop when every candidate's conformal owner set at this level is one owner",
             float, low=0.0, high=1.0, open_low=True, nullable=True)
    )  # fmt: skip
    kinds: str = _rule(
        Rule("question kinds the learner may ask, comma-separated (whose, confirm-owner, "
             "which-mine, same-owner)"), "whose"
    )  # fmt: skip
    subset_size: int = _rule(
        Rule("objects of one which-mine question at most", int, low=2, high=SUBSET_SIZE_MAX), 4
    )
    costs: Mapping[str, float] | None = _rule(
        Rule("person-seconds per question kind (default: docs/kinds.md)", cli=False,
             nullable=True)
    )  # fmt: skip
    request: Mapping[str, float] | None = _rule(
        Rule("how often each class is requested (default: every object alike)", cli=False,
             nullable=True)
    )  # fmt: skip

    def __post_init__(self) -> None:
        # a copy of what was given, read-only: the caller's containers may change afterwards
        if isinstance(self.weights, Mapping):
            object.__setattr__(self, "weights", FrozenWeights(self.weights))
        for name in ("costs", "request"):
            if isinstance(getattr(self, name), Mapping):
                object.__setattr__(self, name, FrozenWeights(getattr(self, name)))
        prior = self.deviation_prior
        if isinstance(prior, Iterable) and not isinstance(prior, tuple | str):
            object.__setattr__(self, "deviation_prior", tuple(prior))
        problems = []
        for f in fields(self):
            rule: Rule = f.metadata["rule"]
            value = getattr(self, f.name)
            if f.name == "weights" and isinstance(value, Mapping):
                problems += _weight_problems(value)
            elif f.name == "deviation_prior":
                try:
                    check_prior(tuple(value))
                except (TypeError, ValueError) as exc:
                    problems.append(f"--deviation-prior: {exc}")
            elif f.name in ("kinds", "costs", "request"):
                problems += _kind_problems(f.name, value)
            elif f.name == "hyper":
                if not isinstance(value, Hyperparameters):
                    problems.append("hyper: expected Hyperparameters")
            else:
                problem = rule.check(f.name, value)
                if problem is not None:
                    problems.append(problem)
        if not problems:
            problems += [p for p in (check(self) for check in REQUIRES) if p is not None]
        if problems:
            raise ValueError(problems[0])

    # -- presets and changes ----------------------------------------------------------
    def changed(self) -> dict[str, Any]:
        """The settings that differ from the paper's defaults, as JSON values."""
        base = Settings().to_json()
        return {k: v for k, v in self.to_json().items() if base[k] != v}

    def with_changes(self, **changes: Any) -> Settings:
        """A copy with some settings changed (validated again)."""
        return replace(self, **changes)

    # -- JSON -------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        """Every setting as JSON values (the inverse of :meth:`from_json`)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == "weights" and isinstance(value, Mapping):
                value = {str(k): float(v) for k, v in value.items()}
            elif f.name == "deviation_prior":
                value = [float(v) for v in value]
            elif f.name in ("costs", "request") and isinstance(value, Mapping):
                value = {str(k): float(v) for k, v in value.items()}
            elif f.name == "hyper":
                value = {
                    h.name: (list(getattr(value, h.name)) if h.name == "m0" and
                             getattr(value, h.name) is not None else getattr(value, h.name))
                    for h in fields(value)
                }  # fmt: skip
            out[f.name] = value
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Settings:
        """Settings from :meth:`to_json`'s form; missing keys take the defaults.

        Raises
        ------
        ValueError
            For an unknown key or a value its rule refuses (one line).
        """
        if not isinstance(data, Mapping):
            raise ValueError("settings: expected a mapping")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"settings: unknown setting {unknown[0]!r}")
        values = dict(data)
        if "deviation_prior" in values:
            prior = values["deviation_prior"]
            if not isinstance(prior, list | tuple) or len(prior) != 2:
                raise ValueError("--deviation-prior: expected (mean, strength)")
            values["deviation_prior"] = (prior[0], prior[1])
        if "hyper" in values:
            h = values["hyper"]
            if not isinstance(h, Mapping):
                raise ValueError("hyper: expected a mapping")
            names = {f.name for f in fields(Hyperparameters)}
            if set(h) - names:
                raise ValueError(f"hyper: unknown hyperparameter {sorted(set(h) - names)[0]!r}")
            h = dict(h)
            if h.get("m0") is not None:
                h["m0"] = tuple(h["m0"])
            values["hyper"] = Hyperparameters(**h)
        if isinstance(values.get("weights"), Mapping):
            values["weights"] = dict(values["weights"])
        return cls(**values)


def _weight_problems(weights: Mapping[str, Any]) -> list[str]:
    out = []
    for k, v in weights.items():
        if k not in MODALITIES and k not in BLOCKS:
            out.append(f"--weights: unknown modality weight {k!r}")
        elif isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            out.append(f"--weights: {k} must be a finite number")
        elif v < 0:
            out.append(f"--weights: {k} must be >= 0")
    return out


def _kind_problems(name: str, value: Any) -> list[str]:
    """The problems of the question-kind settings (``kinds``, ``costs``, ``request``)."""
    from actowl.policies.spec import KINDS

    flag = option_name(name)
    if name == "kinds":
        if not isinstance(value, str):
            return [f"{flag}: expected a comma-separated list of kinds"]
        parts = [k.strip() for k in value.split(",")]
        bad = [k for k in parts if k not in KINDS]
        if bad or not parts:
            return [f"{flag}: {bad[0] if bad else value!r} is not one of {', '.join(KINDS)}"]
        if len(set(parts)) != len(parts):
            return [f"{flag}: a kind is listed twice in {value!r}"]
        return []
    if value is None:
        return []
    if not isinstance(value, Mapping) or len(value) > 10_000:
        return [f"{flag}: expected a mapping of names to numbers"]
    for key, v in value.items():
        if not isinstance(key, str) or (name == "costs" and key not in KINDS):
            return [f"{flag}: {key!r} is not one of {', '.join(KINDS)}"]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            return [f"{flag}: {key} must be a finite number"]
        if name == "costs" and not 0.0 < v <= 3600.0:
            return [f"{flag}: {key} must be in (0, 3600] seconds"]
        if name == "request" and not 0.0 <= v <= 1e6:
            return [f"{flag}: {key} must be in [0, 1e6]"]
    return []


def _needs(
    option: str,
    value_ok: Callable[[Settings], bool],
    other: str,
    other_ok: Callable[[Settings], bool],
    what: str,
) -> Callable[[Settings], str | None]:
    def check(s: Settings) -> str | None:
        if value_ok(s) and not other_ok(s):
            return f"{option_name(option)} acts only with {option_name(other)} {what}"
        return None

    return check  # fmt: skip


#: Combinations that cannot work: each names the option and the one it needs.
REQUIRES: tuple[Callable[[Settings], str | None], ...] = (
    _needs("pseudo_answers", lambda s: s.pseudo_answers != 10, "selector",
           lambda s: s.selector == "paper-ig", "paper-ig (the other selectors need no samples)"),
    _needs("reliability_value", lambda s: s.reliability_value != 0.9, "reliability",
           lambda s: s.reliability != "trust", "fixed or learn (trust believes every answer)"),
    _needs("reask_limit", lambda s: bool(s.reask_limit), "reliability",
           lambda s: s.reliability != "trust", "fixed or learn (trusted answers are never contradicted)"),
    _needs("deviation_prior", lambda s: tuple(s.deviation_prior) != DEVIATION_PRIOR, "calibration",
           lambda s: s.calibration == "deviation", "deviation"),
    _needs("update", lambda s: s.update == "incremental", "reliability",
           lambda s: s.reliability == "trust", "trust (weighed answers are recombined by a rebuild)"),
    _needs("kinds", lambda s: s.kinds != "whose", "selector",
           lambda s: s.selector in ("epig", "exact-ig"), "epig or exact-ig (gains per person-second)"),
    _needs("request", lambda s: s.request is not None, "selector",
           lambda s: s.selector == "epig", "epig (the request distribution weighs its targets)"),
    _needs("rejuvenation", lambda s: s.rejuvenation > 0, "update",
           lambda s: s.update != "incremental", "rebuild or auto (sweeps follow a rebuild)"),
)  # fmt: skip

#: Named settings people choose between (``--preset``), each with its reason.
PRESETS: dict[str, Settings] = {
    "paper": Settings(),
    "recommended": Settings(
        selector="hybrid", weights="auto", elimination=3.0, calibration="deviation"
    ),
}
PRESET_HELP = {
    "paper": "the paper's ActOwL (default of simulate and experiment)",
    "recommended": "hybrid selector + learned weights + elimination + deviation calibration: "
    "the benchmark's best (default of ask and serve for a new store)",
}


def from_preset(preset: str | None, changes: Mapping[str, Any], default: str = "paper") -> Settings:
    """A preset (``paper`` when None) with some settings changed.

    Raises
    ------
    ValueError
        For an unknown preset or a setting its rule refuses.
    """
    name = default if preset is None else preset
    if name not in PRESETS:
        raise ValueError(f"--preset: {name!r} is not one of {', '.join(PRESETS)}")
    return replace(PRESETS[name], **dict(changes)) if changes else PRESETS[name]


def preset_of(settings: Settings) -> str | None:
    """The name of the preset these settings are, if any."""
    for name, s in PRESETS.items():
        if s == settings:
            return name
    return None


def settings_table() -> str:
    """Every setting as a Markdown table (name, option, default, rule) — docs/settings.md."""
    rows = ["| setting | option | default | what |", "|---|---|---|---|"]
    defaults = Settings().to_json()
    for f in fields(Settings):
        rule: Rule = f.metadata["rule"]
        flag = f"`{option_name(f.name)}`" if rule.cli else "(library only)"
        allowed = rule.allowed()
        what = rule.help + (f" — one of {', '.join(allowed)}" if allowed else "")
        if rule.low is not None or rule.high is not None:
            low = "" if rule.low is None else f"{'>' if rule.open_low else '≥'} {rule.low:g}"
            high = "" if rule.high is None else f"≤ {rule.high:g}"
            what += f" ({', '.join(b for b in (low, high) if b)})"
        default = defaults[f.name]
        shown = "none" if default is None else f"`{default}`"
        if f.name == "hyper":
            shown = "METHOD.md's"
        rows.append(f"| `{f.name}` | {flag} | {shown} | {what} |")
    return "\n".join(rows)

"""What a session has told the learner, as a value: each step returns a new :class:`Record`.

The learner (:class:`actowl.engine.learner.Learner`) holds three things: its settings, a
:class:`Record` of everything it was told (answers, skips, pseudo-answers, sightings), and the
particle approximation computed from them. The record's steps below are pure; the learner
calls them and then recomputes the particles (UPDATE-MODEL).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType

import numpy as np

Answer = tuple[int, str | None]  # (word index, responder)


def _frozen(d: dict) -> Mapping:
    return MappingProxyType(d)


@dataclass(frozen=True)
class Prediction:
    """What the model said just before the first answer about an object (uncalibrated)."""

    object: int
    word: int
    p_word: float
    p_top: float
    right: bool


@dataclass(frozen=True)
class Record:
    """Everything a session has told the learner, in the order it was told.

    Attributes
    ----------
    answers : mapping of object index -> word index
        The latest answer in effect per object, in answer order.
    history : mapping of object index -> tuple of (word, responder)
        Every answer in effect about an object, oldest first.
    skipped : mapping of object index -> int
        The question count at the last "I don't know".
    skips : mapping of object index -> int
        How many times an object got "I don't know".
    asked : frozenset of int
    questions : int
        Questions answered or skipped so far.
    pseudo : mapping of object index -> (weight, count)
        ``Shared`` pseudo-answers of the pre-classification.
    soft : frozenset of int
        Pseudo-answered objects that stay candidates (soft sharedness).
    sightings : ndarray of shape (N, U)
        Who was seen using each object, counts.
    reliabilities : mapping of responder -> float
        Learned reliabilities (``reliability="learn"``).
    predictions : tuple of Prediction
        With a calibration or a conformal stop: the model's prediction before each first
        answer.
    denials : mapping of object index -> tuple of (word, responder)
        Replies that an object's owner is *not* a word ("no" to "is this Mei's?"), oldest
        first (:mod:`actowl.policies.kinds`).
    """

    answers: Mapping[int, int] = field(default_factory=lambda: _frozen({}))
    history: Mapping[int, tuple[Answer, ...]] = field(default_factory=lambda: _frozen({}))
    skipped: Mapping[int, int] = field(default_factory=lambda: _frozen({}))
    skips: Mapping[int, int] = field(default_factory=lambda: _frozen({}))
    asked: frozenset[int] = frozenset()
    questions: int = 0
    pseudo: Mapping[int, tuple[float, float]] = field(default_factory=lambda: _frozen({}))
    soft: frozenset[int] = frozenset()
    sightings: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    reliabilities: Mapping[str | None, float] = field(default_factory=lambda: _frozen({}))
    predictions: tuple[Prediction, ...] = ()
    denials: Mapping[int, tuple[Answer, ...]] = field(default_factory=lambda: _frozen({}))

    @property
    def n_answers(self) -> int:
        """Answers in effect, counting every answer about an object."""
        return sum(len(h) for h in self.history.values())

    def order(self, n_objects: int) -> list[int]:
        """The order UPDATE-MODEL processes objects: answered (in answer order), then
        pseudo-answered, then the rest."""
        first = [*self.answers, *(n for n in self.pseudo if n not in self.answers)]
        seen = set(first)
        return first + [n for n in range(n_objects) if n not in seen]


def told(record: Record, n: int, word: int, responder: str | None, *, keep_old: bool) -> Record:
    """The record after an answer ``word`` about object ``n``.

    ``keep_old=False`` drops earlier answers about it (they are replaced).
    """
    answers = {k: v for k, v in record.answers.items() if k != n}
    answers[n] = word
    history = dict(record.history)
    old: tuple[Answer, ...] = ()
    if keep_old:
        old = history.get(n, ())
    else:
        history.pop(n, None)
    history[n] = (*old, (word, responder))
    skipped = {k: v for k, v in record.skipped.items() if k != n}
    return replace(
        record,
        answers=_frozen(answers),
        history=_frozen(history),
        skipped=_frozen(skipped),
        asked=record.asked | {n},
        questions=record.questions + 1,
    )


def denied(record: Record, n: int, word: int, responder: str | None) -> Record:
    """The record after a reply that object ``n``'s owner is not ``word``.

    The object stays a candidate (its owner is still unknown); the reply counts as a question.
    """
    denials = dict(record.denials)
    denials[n] = (*denials.get(n, ()), (word, responder))
    return replace(record, denials=_frozen(denials), questions=record.questions + 1)


def skipped(record: Record, n: int) -> Record:
    """The record after "I don't know" about object ``n``."""
    questions = record.questions + 1
    out = replace(record, asked=record.asked | {n}, questions=questions)
    if n in record.history:
        return out
    return replace(
        out,
        skipped=_frozen({**record.skipped, n: questions}),
        skips=_frozen({**record.skips, n: record.skips.get(n, 0) + 1}),
    )


def forgotten(record: Record, n: int) -> Record:
    """The record with every answer about object ``n`` dropped (it may be asked again)."""

    def drop(d: Mapping) -> Mapping:
        return _frozen({k: v for k, v in d.items() if k != n})

    return replace(
        record,
        answers=drop(record.answers),
        history=drop(record.history),
        skipped=drop(record.skipped),
        skips=drop(record.skips),
        denials=drop(record.denials),
        asked=record.asked - {n},
    )


def pseudo_answered(
    record: Record, marks: Mapping[int, tuple[float, float]], *, ask: bool
) -> Record:
    """The record with ``Shared`` pseudo-answers (weight, count) on some objects."""
    return replace(
        record,
        pseudo=_frozen({**record.pseudo, **marks}),
        soft=record.soft | set(marks) if ask else record.soft,
    )


def seen_using(record: Record, n: int, user: int, count: int) -> Record:
    """The record after ``user`` was seen using object ``n`` ``count`` times."""
    sightings = record.sightings.copy()
    sightings[n, user] += count
    return replace(record, sightings=sightings)

"""The ``openai`` language backend: any OpenAI-compatible chat-completions server.

OpenAI itself, or a local vLLM / llama.cpp / Ollama server reached through ``base_url``.
Nothing is sent anywhere unless this backend is constructed and one of its methods is called;
the project's default backend is the offline ``rules`` one.

Failure handling
----------------
* Every call has a total deadline (``deadline`` seconds, default :data:`DEFAULT_DEADLINE`):
  connecting, reading, the retries and the waits between them together never take longer.
  A server that sends its reply one byte at a time is cut off at the deadline like one that
  sends nothing (the request runs in a worker thread whose connection is closed then).
* Timeouts, connection errors, HTTP 429 and 5xx are retried ``max_retries`` times with
  exponential backoff (``backoff * 2**attempt`` seconds, capped at ``max_backoff``), while
  the deadline allows.
* Any other failure (a 4xx, a body that is not JSON, a reply without text) is not retried.
* Every reply is validated strictly against what was asked (the owner list, the class list,
  no coordinates in a question). A server failure or a reply that does not validate is
  logged as a warning and the call is answered by the ``fallback`` backend (``rules`` by
  default); :attr:`Interpretation.reason` then starts with ``"fallback: "``.
* No method raises for a server failure: a session always gets a valid result.

With ``cache_dir`` set, every reply received is stored on disk keyed by the request, so a
second identical call sends nothing (see :mod:`actowl.language.cache`).
"""

from __future__ import annotations

import dataclasses
import logging
import os
import re
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import openai

from actowl.language import prompts
from actowl.language.base import (
    UNKNOWN,
    Interpretation,
    LanguageBackend,
    SceneContext,
    validate_interpretation,
)
from actowl.language.cache import ResponseCache
from actowl.scenes.scene import SHARED, Scene

log = logging.getLogger(__name__)

DEFAULT_MODEL = "gpt-4-0613"
#: Sent when no key is configured: a local server usually checks none, but the client needs one.
PLACEHOLDER_API_KEY = "not-needed"
#: P(owned) for a class the model lists as owned, and for one it does not list.
P_LISTED = 0.9
P_UNLISTED = 0.1
#: Confidence given to an answer the model mapped to a name (the model reports none).
LLM_CONFIDENCE = 0.9
#: Tokens each job may use at most (capped by ``max_tokens``); LLM-only adds per object.
TOKEN_BUDGETS = {"classify": 256, "question": 96, "understand": 32, "predict_all": 64}
#: Jobs whose answer is one line stop at the first blank line (a chatty model goes on).
ONE_LINE_STOP = ["\n\n"]
TOKENS_PER_PREDICTION = 16
#: A generated question longer than this many words is rejected.
MAX_QUESTION_WORDS = 40
#: Seconds one call may take in all (connect, read, retries and the waits between them).
DEFAULT_DEADLINE = 20.0
#: Seconds a single request may wait for the server (within the deadline).
DEFAULT_TIMEOUT = 10.0


# ------------------------------------------------------------------------------------
# Reply parsing: pure functions, each returns None (or a reason) when the reply is unusable
# ------------------------------------------------------------------------------------
def _norm(text: str) -> str:
    """Lower case, ``_``/``-`` as spaces, quotes and outer punctuation dropped, spaces collapsed."""
    text = text.strip().strip("\"'`“”‘’").strip()
    text = re.sub(r"[_\-]+", " ", text.lower())
    text = re.sub(r"\s+", " ", text)
    return text.strip(" .,;:!?")


_PLACEHOLDER = re.compile(r"<[^<>\n]*>|\buser_list\b")
_ANSWER_OUTPUT = re.compile(r"answer_output\s*[=:]\s*(.+)", re.IGNORECASE)


def parse_owner_reply(
    reply: str,
    owners: Sequence[str],
    groups: Sequence[str] = (),
    aliases: Mapping[str, Sequence[str]] | None = None,
) -> str | None:
    """The one owner (or ``"shared"``, or a group label of ``groups``) a Prompt-3 reply names.

    ``None`` when it names no single candidate.

    Accepted: ``answer_output = "taro"`` (the value must name exactly one candidate) or a plain
    reply that contains exactly one of the owner names or ``Shared`` as a whole word
    (case-insensitive). An alias of ``aliases`` counts as its owner (``"Dad"`` → ``taro``).
    Zero or several candidates, a name outside the list, or an echo of the prompt's template
    (``<a name from user_list, or Shared>``) give ``None``.
    """
    if _PLACEHOLDER.search(reply):  # the prompt's template echoed back, not an answer
        return None
    values = {_norm(v) for v in _ANSWER_OUTPUT.findall(reply)}
    if len(values) > 1:
        return None
    match = bool(values)
    text = values.pop() if values else reply
    candidates = [*owners, SHARED]
    found = []
    rest = text
    for label in sorted(groups, key=len, reverse=True):
        pattern = r"(?<![\w+])" + re.escape(label) + r"(?![\w+])"
        if re.search(pattern, rest, flags=re.IGNORECASE):
            found.append(label)
            rest = re.sub(pattern, " ", rest, flags=re.IGNORECASE)
    spoken: dict[str, str] = {}  # the word found -> the candidate it names
    names = [(n, n) for n in candidates]
    names += [(str(a), o) for o, words in (aliases or {}).items() if o in owners for a in words]
    for word, name in sorted(names, key=lambda wn: len(wn[0]), reverse=True):
        pattern = r"(?<![\w])" + re.escape(word) + r"(?![\w])"
        if re.search(pattern, rest, flags=re.IGNORECASE):
            if name not in found:
                found.append(name)
            spoken.setdefault(name, word)
            rest = re.sub(pattern, " ", rest, flags=re.IGNORECASE)
    if len(found) != 1:
        return None
    said = spoken.get(found[0], found[0])
    if match and text not in (_norm(said), _norm(said) + "'s", _norm(found[0])):
        return None
    return found[0]


_OWNER_AND_ASK = re.compile(
    r'(answer_output\s*[=:]\s*"?)([^";]+?)\s*;\s*ask\s*:\s*([^"\n]+?)\s*("?)\s*$',
    re.IGNORECASE | re.MULTILINE,
)


def split_suggestion(reply: str) -> tuple[str, str | None]:
    """``answer_output = "mei; ask: sota"`` → (``answer_output = "mei"``, ``"sota"``): an owner
    named together with someone to ask to be sure. Any other reply is returned as it is."""
    m = _OWNER_AND_ASK.search(reply)
    if m is None:
        return reply, None
    line = f"{m.group(1)}{m.group(2).strip()}{m.group(4)}"
    return reply[: m.start()] + line + reply[m.end() :], m.group(3).strip(" \"'")


_RELATION_REPLY = re.compile(r"^relation\s*:\s*(.+?)\s+of\s+(.+?)$", re.IGNORECASE)


def parse_structured_reply(
    reply: str,
    owners: Sequence[str],
    relations: Mapping[str, Mapping[str, str]],
    aliases: Mapping[str, Sequence[str]] | None = None,
) -> Interpretation | None:
    """A Prompt-3 reply that is not one candidate: a relation nobody listed, or several users.

    ``answer_output = "relation: dad of hanako"`` → ``unknown`` with ``relation="dad"``,
    ``relative_to="hanako"`` (or the owner, when ``relations`` does list that relation: the
    model missed it); ``answer_output = "taro+jiro"`` → that set, as
    :func:`~actowl.language.base.validate_interpretation` reads it. ``None`` for anything else.
    The result is validated by the caller like any other.
    """
    values = {_norm(v) for v in _ANSWER_OUTPUT.findall(reply)}
    if len(values) != 1 or _PLACEHOLDER.search(reply):
        return None
    value = values.pop()
    ask = re.match(r"^\s*ask\s*:\s*(.+?)\s*$", value, re.IGNORECASE)
    if ask:
        # A deferral: unknown, with the user to ask (validated: dropped unless an owner).
        return Interpretation(UNKNOWN, 0.0, "llm: defers", suggest=ask.group(1).strip(" \"'"))
    m = _RELATION_REPLY.match(value)
    if m:
        from actowl.language.rules import _canonical_relation, _relation_map

        word, whose = m.group(1).strip(" \"'"), m.group(2).strip(" \"'")
        named = validate_interpretation(
            Interpretation(UNKNOWN, 0.0, "llm", relation=word, relative_to=whose),
            owners,
            (),
            aliases,
        )
        if named.relative_to is None:
            return None
        known = _relation_map(named.relative_to, owners, relations).get(_canonical_relation(word))
        if known is not None:
            return Interpretation(known, LLM_CONFIDENCE, "llm: a listed relation")
        return Interpretation(
            UNKNOWN,
            0.0,
            f"who {named.relative_to}'s {named.relation} is has not been said yet",
            relation=named.relation,
            relative_to=named.relative_to,
        )
    if "+" in value:
        return Interpretation("+".join(p.strip() for p in value.split("+")), LLM_CONFIDENCE, "llm")
    return None


_OWNED_LIST = re.compile(r"owned_objects?\s*[=:]\s*\[([^\]]*)\]", re.IGNORECASE)


def parse_owned_list(reply: str) -> list[str] | None:
    """The items of the last ``Owned_object = [...]`` in a Prompt-1 reply, else ``None``."""
    matches = _OWNED_LIST.findall(reply)
    if not matches:
        return None
    body = matches[-1]
    return [item for item in (_norm(x) for x in body.split(",")) if item]


def match_class(item: str, classes: Sequence[str]) -> str | None:
    """The class an already-normalised list item names (exact, or a plain plural), else ``None``."""
    table = {_norm(c): c for c in classes}
    for form in (
        item,
        item[:-1] if item.endswith("s") else None,
        item[:-2] if item.endswith("es") else None,
    ):
        if form and form in table:
            return table[form]
    return None


_COORDINATES = re.compile(
    r"\d+\.\d+"  # a decimal number
    r"|-?\d+\s*,\s*-?\d+"  # a pair of numbers
    r"|\bcoordinates?\b|\bpoint\s*\(|\b[xy]\s*[=:]\s*-?\d",
    re.IGNORECASE,
)


def check_question(
    reply: str,
    scene: Scene | None = None,
    target: str | None = None,
    known_owners: Mapping[str, str] | None = None,
) -> tuple[str | None, str]:
    """A Prompt-2 reply as a clean question, or ``(None, why)`` when it must be rejected.

    A question is one line that ends with ``?``, names no coordinates, is at most
    :data:`MAX_QUESTION_WORDS` words long and, given the scene and the target object,
    mentions the target (by its class, or its id) and no owner but those already known as
    the owners of other objects (``known_owners``, which a question may use as landmarks:
    "next to Taro's cup"); the model must not put a name into the household's mouth.
    """
    text = reply.strip()
    text = re.sub(r"^(question|q)\s*[:：]\s*", "", text, flags=re.IGNORECASE).strip()
    text = text.strip("\"'`“”").strip()
    text = re.sub(r"\s+", " ", text)
    if not text:
        return None, "empty question"
    if _COORDINATES.search(text):
        return None, "question mentions coordinates"
    if len(text.split()) > MAX_QUESTION_WORDS:
        return None, f"question longer than {MAX_QUESTION_WORDS} words"
    if not text.endswith("?"):
        return None, "not a question (no '?' at the end)"
    if scene is not None and target is not None:
        obj = scene.object(target)
        low = _norm(text)
        names = {_norm(obj.class_), _norm(obj.id)}
        names |= {n[:-1] for n in names if n.endswith("s")}
        if not any(re.search(r"(?<!\w)" + re.escape(n) + r"(?!\w)", low) for n in names if n):
            return None, f"question does not mention the {obj.class_.lower()} ({target})"
        known = {n for w in (known_owners or {}).values() for n in str(w).split("+")}
        for owner in scene.owners:
            if owner not in known and re.search(
                r"(?<!\w)" + re.escape(_norm(owner)) + r"(?!\w)", low
            ):
                return None, f"question names an owner ({owner})"
    return text, ""


_PREDICTION_LINE = re.compile(r"^\s*[-*]?\s*([^=:\s][^=:]*?)\s*[=:]\s*(.+?)\s*$")


def parse_predictions(
    reply: str, object_ids: Sequence[str], owners: Sequence[str]
) -> dict[str, str]:
    """The ``id = owner`` lines of an LLM-only reply that validate (known id, known owner)."""
    ids = {i.lower(): i for i in object_ids}
    owner_table = {_norm(o): o for o in owners}
    owner_table[SHARED] = SHARED
    out: dict[str, str] = {}
    for line in reply.splitlines():
        m = _PREDICTION_LINE.match(line)
        if not m:
            continue
        oid = ids.get(m.group(1).strip().strip("`\"'").lower())
        owner = owner_table.get(_norm(m.group(2)))
        if oid is not None and owner is not None and oid not in out:
            out[oid] = owner
    return out


# ------------------------------------------------------------------------------------
# A last-resort fallback, used when none is wanted or the rules backend cannot be loaded
# ------------------------------------------------------------------------------------
class NeutralBackend:
    """Answers without any knowledge: P(owned)=0.5, a plain question, ``unknown`` owners.

    Used as ``fallback="none"`` (to measure what a model does on its own) and as the last
    resort should the fallback backend itself fail.
    """

    name = "none"

    def classify(self, classes: Sequence[str], environment: str) -> dict[str, float]:
        return {c: 0.5 for c in classes}

    def question(self, target: str, context: SceneContext) -> str:
        return f"Whose is this {prompts.describe_object(context.scene.object(target))}?"

    def understand(
        self,
        question: str,
        answer_text: str,
        responder: str | None,
        owners: Sequence[str],
        relations: Mapping[str, Mapping[str, str]],
        groups: Sequence[str] = (),
        aliases: Mapping[str, Sequence[str]] | None = None,
    ) -> Interpretation:
        return Interpretation(UNKNOWN, 0.0, "no fallback")

    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        return {o.id: answers.get(o.id, SHARED) for o in scene.objects}


@dataclass(frozen=True)
class ChatResult:
    """The outcome of one chat request: the reply text, or why there is none."""

    text: str | None
    error: str = ""
    cached: bool = False
    attempts: int = 0


def _env(*names: str) -> str | None:
    for name in names:
        value = os.environ.get(name)
        if value:
            return value
    return None


_RETRYABLE: tuple[type[BaseException], ...] = (
    openai.APITimeoutError,
    openai.APIConnectionError,
    openai.InternalServerError,
    openai.RateLimitError,
)


class _PastDeadline(Exception):
    """A request still running when the call's deadline passed."""


def _is_retryable(exc: BaseException) -> bool:
    if isinstance(exc, _RETRYABLE):
        return True
    return isinstance(exc, openai.APIStatusError) and exc.status_code >= 500


def _describe_error(exc: BaseException) -> str:
    if isinstance(exc, openai.APITimeoutError):
        return "timeout"
    if isinstance(exc, openai.APIConnectionError):
        return "connection error"
    if isinstance(exc, openai.APIStatusError):
        return f"HTTP {exc.status_code}"
    if isinstance(exc, ValueError):
        return "malformed response"
    return type(exc).__name__


class OpenAIBackend:
    """A :class:`LanguageBackend` that asks an OpenAI-compatible chat-completions server.

    Parameters
    ----------
    model : str, optional
        Default: env ``ACTOWL_LLM_MODEL``, else ``"gpt-4-0613"`` (the paper's model).
    base_url : str, optional
        Default: env ``ACTOWL_LLM_BASE_URL``, else ``OPENAI_BASE_URL``, else the client's own.
    api_key : str, optional
        Default: env ``ACTOWL_LLM_API_KEY``, else ``OPENAI_API_KEY``, else a placeholder
        (enough for a local server that checks no key).
    timeout : float
        Seconds a request may wait for the server (within the deadline).
    max_retries : int
        Further attempts after a timeout, connection error, 429 or 5xx (within the deadline).
    deadline : float
        Seconds one call may take in all: connecting, reading, retries and the waits
        between them (default :data:`DEFAULT_DEADLINE`). Then the fallback answers.
    cache_dir : str, optional
        Folder of the on-disk reply cache. Default: env ``ACTOWL_LLM_CACHE``, else no cache.
    temperature : float
        Sampling temperature (0: the most reproducible).
    fallback : LanguageBackend or "rules" or "none", optional
        Answers whenever the server fails or a reply does not validate. ``None`` or
        ``"rules"``: the offline rules backend, loaded on first need. ``"none"``:
        :class:`NeutralBackend` (to measure the model alone).
    backoff, max_backoff : float
        Seconds before the first retry, doubling each time, and its cap.
    max_tokens : int
        Upper bound on a reply's length, in tokens. Each job asks for less when it needs less
        (:data:`TOKEN_BUDGETS`), which keeps a slow local server fast.
    environment : str
        Used for the role line of Prompt 3 (which receives no scene).
    sleep : callable
        ``sleep(seconds)``; replaceable in tests.
    """

    name = "openai"

    def __init__(
        self,
        model: str | None = None,
        base_url: str | None = None,
        api_key: str | None = None,
        timeout: float = DEFAULT_TIMEOUT,
        max_retries: int = 3,
        deadline: float | None = None,
        cache_dir: str | os.PathLike[str] | None = None,
        temperature: float = 0.0,
        fallback: LanguageBackend | str | None = None,
        backoff: float = 1.0,
        max_backoff: float = 30.0,
        max_tokens: int = 512,
        environment: str = "household",
        sleep: Callable[[float], None] = time.sleep,
    ):
        self.model = model or _env("ACTOWL_LLM_MODEL") or DEFAULT_MODEL
        self.base_url = base_url or _env("ACTOWL_LLM_BASE_URL", "OPENAI_BASE_URL")
        self._api_key = (
            api_key or _env("ACTOWL_LLM_API_KEY", "OPENAI_API_KEY") or PLACEHOLDER_API_KEY
        )
        self.timeout = float(timeout)
        self.deadline = DEFAULT_DEADLINE if deadline is None else float(deadline)
        if not (self.timeout > 0 and 0 < self.deadline <= 3600):
            raise ValueError("the LLM timeout and deadline must be > 0 seconds (at most 3600)")
        self.max_retries = max(0, int(max_retries))
        self.temperature = float(temperature)
        self.backoff = max(0.0, float(backoff))
        self.max_backoff = float(max_backoff)
        self.max_tokens = int(max_tokens)
        self.environment = environment
        cache = cache_dir if cache_dir is not None else _env("ACTOWL_LLM_CACHE")
        self.cache = ResponseCache(cache) if cache else None
        self._sleep = sleep
        self._fallback_option = fallback
        self._fallback: LanguageBackend | None = (
            None if fallback is None or isinstance(fallback, str) else fallback
        )
        self._client: openai.OpenAI | None = None
        #: Counters for logs and experiments: requests sent, cache hits, fallbacks used.
        self.stats = {"requests": 0, "cache_hits": 0, "fallbacks": 0}

    # -- plumbing -----------------------------------------------------------------------
    @property
    def client(self) -> openai.OpenAI:
        """The OpenAI client, made on first use (it never retries by itself)."""
        if self._client is None:
            self._client = openai.OpenAI(
                base_url=self.base_url, api_key=self._api_key, timeout=self.timeout, max_retries=0
            )
        return self._client

    @property
    def fallback(self) -> LanguageBackend:
        """The backend that answers when the server cannot (loaded on first need)."""
        if self._fallback is None:
            option = self._fallback_option
            if isinstance(option, str) and option.strip().lower() == "none":
                self._fallback = NeutralBackend()
            elif option is None or (isinstance(option, str) and option.strip().lower() == "rules"):
                try:
                    from actowl.language.rules import RulesBackend

                    self._fallback = RulesBackend()
                except Exception as exc:  # the rules backend missing must not stop a session
                    log.warning(
                        "rules backend unavailable (%s); falling back to neutral answers", exc
                    )
                    self._fallback = NeutralBackend()
            else:
                raise ValueError(f"fallback must be 'rules', 'none' or a backend, not {option!r}")
        return self._fallback

    def request_for(
        self,
        messages: list[dict[str, str]],
        max_tokens: int | None = None,
        stop: list[str] | None = None,
    ) -> dict[str, Any]:
        """The request body (also the cache key's input): independent of ``base_url``."""
        limit = self.max_tokens if max_tokens is None else min(self.max_tokens, max_tokens)
        request: dict[str, Any] = {
            "model": self.model,
            "messages": messages,
            "temperature": self.temperature,
            "max_tokens": limit,
        }
        if stop:
            request["stop"] = list(stop)
        return request

    def chat(
        self,
        messages: list[dict[str, str]],
        max_tokens: int | None = None,
        stop: list[str] | None = None,
    ) -> ChatResult:
        """Send one chat request (or read it from the cache). Never raises for a server failure."""
        request = self.request_for(messages, max_tokens, stop)
        if self.cache is not None:
            hit = self.cache.get(request)
            if hit is not None:
                self.stats["cache_hits"] += 1
                return ChatResult(hit, cached=True)
        error = ""
        attempts = 0
        end = time.monotonic() + self.deadline
        for attempt in range(self.max_retries + 1):
            remaining = end - time.monotonic()
            if remaining <= 0.0:
                break
            attempts = attempt + 1
            self.stats["requests"] += 1
            try:
                response = self._create(request, remaining)
                text = response.choices[0].message.content
            except _PastDeadline:
                error = f"no reply within the {self.deadline:g} s deadline"
                log.warning("LLM request failed (%s) after %d attempt(s)", error, attempts)
                return ChatResult(None, error=error, attempts=attempts)
            except Exception as exc:  # every failure of the call is handled here
                error = _describe_error(exc)
                delay = min(self.max_backoff, self.backoff * 2**attempt)
                if (
                    _is_retryable(exc)
                    and attempt < self.max_retries
                    and time.monotonic() + delay < end
                ):
                    log.warning(
                        "LLM request failed (%s), retry %d/%d in %.2f s",
                        error,
                        attempt + 1,
                        self.max_retries,
                        delay,
                    )
                    self._sleep(delay)
                    continue
                if _is_retryable(exc) and attempt < self.max_retries:
                    error += f"; no time left for a retry within the {self.deadline:g} s deadline"
                log.warning("LLM request failed (%s) after %d attempt(s)", error, attempts)
                return ChatResult(None, error=error, attempts=attempts)
            if not isinstance(text, str) or not text.strip():
                log.warning("LLM reply has no text")
                return ChatResult(None, error="empty reply", attempts=attempts)
            if self.cache is not None:
                self.cache.put(request, text)
            return ChatResult(text, attempts=attempts)
        error = error or f"no reply within the {self.deadline:g} s deadline"
        return ChatResult(None, error=error, attempts=attempts)

    def _create(self, request: dict[str, Any], budget: float) -> Any:
        """One chat-completions request, given ``budget`` seconds in all.

        It runs in a daemon thread; past the budget the client (and its connections) is
        closed and dropped, so a server that drips its reply cannot hold the caller.
        """
        client = self.client
        box: dict[str, Any] = {}

        def work() -> None:
            try:
                box["response"] = client.with_options(
                    timeout=min(self.timeout, budget)
                ).chat.completions.create(**request)
            except BaseException as exc:  # handed to the caller
                box["error"] = exc

        worker = threading.Thread(target=work, name="actowl-llm-request", daemon=True)
        worker.start()
        worker.join(budget)
        if worker.is_alive():
            self._client = None
            try:
                client.close()
            except Exception as exc:  # closing a half-read connection may fail; it is gone
                log.debug("closing the LLM client failed (%s)", exc)
            raise _PastDeadline
        if "error" in box:
            raise box["error"]
        return box["response"]

    def _note_fallback(self, job: str, why: str) -> str:
        self.stats["fallbacks"] += 1
        log.warning("openai backend: %s falls back to %s (%s)", job, self.fallback.name, why)
        return f"fallback: {why}"

    # -- Prompt 1 -----------------------------------------------------------------------
    def classify(self, classes: Sequence[str], environment: str) -> dict[str, float]:
        """P(owned) per class: 0.9 if the model lists it as owned, 0.1 if not.

        A reply without an ``Owned_object = [...]`` list is answered by the fallback. When
        the list holds names that match no class, the classes it does not list are taken
        from the fallback too (the list is then not trusted to be complete).
        """
        classes = list(classes)
        if not classes:
            return {}
        result = self.chat(
            prompts.classification_messages(classes, environment), TOKEN_BUDGETS["classify"]
        )
        items = parse_owned_list(result.text) if result.text is not None else None
        if items is None:
            self._note_fallback("classify", result.error or "no Owned_object list in reply")
            return self._fallback_classify(classes, environment)
        matched = {c for c in (match_class(i, classes) for i in items) if c is not None}
        unmatched = [i for i in items if match_class(i, classes) is None]
        out = {c: (P_LISTED if c in matched else P_UNLISTED) for c in classes}
        if unmatched:
            self._note_fallback("classify", f"unknown classes in reply: {', '.join(unmatched)}")
            rest = self._fallback_classify([c for c in classes if c not in matched], environment)
            out.update(rest)
        return out

    def _fallback_classify(self, classes: Sequence[str], environment: str) -> dict[str, float]:
        try:
            got = self.fallback.classify(classes, environment)
            return {c: float(got.get(c, 0.5)) for c in classes}
        except Exception as exc:
            log.warning("fallback classify failed (%s)", exc)
            return NeutralBackend().classify(classes, environment)

    # -- the profile prior (docs/profiles.md) ---------------------------------------------
    def profile_prior(self, scene: Scene) -> dict[str, dict[str, float]]:
        """P(owner | class, profiles) from the server's JSON reply, validated; a class it
        misses or gets wrong, or every class when the call fails, takes the rules prior
        (:func:`~actowl.language.profiles.llm_prior`)."""
        from actowl.language.profiles import llm_prior

        return llm_prior(self, scene)

    # -- Prompt 2 -----------------------------------------------------------------------
    def question(self, target: str, context: SceneContext) -> str:
        """One brief question about ``target``; the fallback's when the reply is unusable."""
        result = self.chat(
            prompts.question_messages(context.scene, target, dict(context.known_owners)),
            TOKEN_BUDGETS["question"],
            ONE_LINE_STOP,
        )
        if result.text is not None:
            text, why = check_question(
                result.text, context.scene, target, dict(context.known_owners)
            )
            if text is not None:
                return text
        else:
            why = result.error
        self._note_fallback("question", why)
        try:
            return self.fallback.question(target, context)
        except Exception as exc:
            log.warning("fallback question failed (%s)", exc)
            return NeutralBackend().question(target, context)

    # -- Prompt 3 -----------------------------------------------------------------------
    def understand(
        self,
        question: str,
        answer_text: str,
        responder: str | None,
        owners: Sequence[str],
        relations: Mapping[str, Mapping[str, str]],
        groups: Sequence[str] = (),
        aliases: Mapping[str, Sequence[str]] | None = None,
    ) -> Interpretation:
        """The owner an answer names; the fallback's interpretation when the reply is unusable.

        ``groups`` (the scene's group labels) and ``aliases`` (other names of the owners) are
        offered to the model only when given; each adds one line to the prompt. A reply
        ``relation: <word> of <user>`` is an unresolved relation, a reply naming several
        users a set of them (:func:`parse_structured_reply`); every result is validated as
        the rules backend's is (never a name outside the owners, aliases and groups).
        """
        groups = tuple(str(g) for g in groups or ())
        alias_map = {str(k): tuple(str(a) for a in v) for k, v in (aliases or {}).items()}
        messages = prompts.understanding_messages(
            question, answer_text, responder, owners, relations, self.environment, groups,
            alias_map or None,
        )  # fmt: skip
        result = self.chat(messages, TOKEN_BUDGETS["understand"], ONE_LINE_STOP)
        if result.text is not None:
            reason = "llm (cached)" if result.cached else "llm"
            text, suggest = split_suggestion(result.text)
            owner = parse_owner_reply(text, owners, groups, alias_map)
            if owner is not None:
                return validate_interpretation(
                    Interpretation(owner, LLM_CONFIDENCE, reason, suggest=suggest),
                    owners,
                    groups,
                    alias_map,
                )
            structured = parse_structured_reply(result.text, owners, relations, alias_map)
            if structured is not None:
                return validate_interpretation(structured, owners, groups, alias_map)
            why = f"reply names no single user: {result.text.strip()[:60]!r}"
        else:
            why = result.error
        prefix = self._note_fallback("understand", why)
        try:
            extra: dict[str, Any] = {"groups": groups} if groups else {}
            if alias_map:
                extra["aliases"] = alias_map
            got = self.fallback.understand(
                question, answer_text, responder, owners, relations, **extra
            )
        except Exception as exc:
            log.warning("fallback understand failed (%s)", exc)
            got = Interpretation(UNKNOWN, 0.0, "fallback failed")
        got = validate_interpretation(got, owners, groups, alias_map)
        return dataclasses.replace(got, reason=f"{prefix}; {got.reason}".rstrip("; "))

    # -- LLM-only -----------------------------------------------------------------------
    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        """Every object's owner (or ``shared``); answered objects keep their answer.

        Objects the reply leaves out, or gives an owner outside the list, take the fallback's
        prediction.
        """
        budget = TOKEN_BUDGETS["predict_all"] + TOKENS_PER_PREDICTION * len(scene.objects)
        result = self.chat(prompts.prediction_messages(scene, answers), budget)
        got = (
            parse_predictions(result.text, scene.object_ids, scene.owners)
            if result.text is not None
            else {}
        )
        missing = [o for o in scene.object_ids if o not in got and o not in answers]
        out: dict[str, str] = {}
        if missing:
            why = result.error or f"no valid owner for {len(missing)} object(s)"
            self._note_fallback("predict_all", why)
            try:
                fb = self.fallback.predict_all(scene, answers)
            except Exception as exc:
                log.warning("fallback predict_all failed (%s)", exc)
                fb = NeutralBackend().predict_all(scene, answers)
            valid = {*scene.owners, SHARED}
            out.update({o: fb[o] for o in missing if fb.get(o) in valid})
            out.update({o: SHARED for o in missing if o not in out})
        for oid in scene.object_ids:
            if oid in answers:
                out[oid] = answers[oid]
            elif oid in got:
                out[oid] = got[oid]
        return {oid: out[oid] for oid in scene.object_ids}

"""The openai backend against a scripted OpenAI-compatible server on 127.0.0.1.

Every failure path must end in a valid result from the fallback, reported in the reason; the
server counts requests so that retries and cache hits are checked exactly.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator, Mapping, Sequence
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import pytest

from actowl.language import prompts
from actowl.language.base import UNKNOWN, Interpretation, LanguageBackend, SceneContext
from actowl.language.cache import ResponseCache, request_key
from actowl.language.openai_backend import (
    NeutralBackend,
    OpenAIBackend,
    check_question,
    parse_owned_list,
    parse_owner_reply,
    parse_predictions,
)
from actowl.scenes.scene import SHARED, Scene, load_scene

SCENE_PATH = Path(__file__).resolve().parents[1] / "src/actowl/data/scenes/example-small-house.yaml"
OWNERS = ("taro", "hanako", "jiro")
RELATIONS = {"hanako": {"father": "taro", "brother": "jiro"}}


# ------------------------------------------------------------------------------------
# A scripted server
# ------------------------------------------------------------------------------------
def completion(content: str) -> dict[str, Any]:
    return {
        "id": "chatcmpl-test",
        "object": "chat.completion",
        "created": 0,
        "model": "test-model",
        "choices": [
            {
                "index": 0,
                "message": {"role": "assistant", "content": content},
                "finish_reason": "stop",
            }
        ],
    }


class ScriptedServer:
    """Answers POSTs from a script of steps; the last step repeats.

    Steps: ``("reply", text)``, ``("status", code)``, ``("raw", bytes)``, ``("sleep", s)``,
    ``("call", f)`` (the reply text is ``f(request body)``: a stand-in model, for
    benchmarks/openai_v2.py).
    """

    def __init__(self) -> None:
        self.script: list[tuple[str, Any]] = [("reply", 'answer_output = "taro"')]
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        self.lock = threading.Lock()
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                length = int(self.headers.get("content-length", 0))
                body = self.rfile.read(length)
                with server.lock:
                    index = len(server.requests)
                    server.requests.append(json.loads(body or b"{}"))
                    server.headers.append({k.lower(): v for k, v in self.headers.items()})
                    kind, value = server.script[min(index, len(server.script) - 1)]
                if kind == "sleep":
                    time.sleep(value)
                    kind, value = "reply", 'answer_output = "taro"'
                if kind == "call":
                    kind, value = "reply", value(server.requests[index])
                if kind == "status":
                    payload = json.dumps({"error": {"message": "boom"}}).encode()
                    self._send(value, payload)
                elif kind == "raw":
                    self._send(200, value)
                else:
                    self._send(200, json.dumps(completion(value)).encode())

            def _send(self, code: int, payload: bytes) -> None:
                try:
                    self.send_response(code)
                    self.send_header("content-type", "application/json")
                    self.send_header("content-length", str(len(payload)))
                    self.end_headers()
                    self.wfile.write(payload)
                except OSError:  # the client gave up (timeout test)
                    pass

            def log_message(self, *args: object) -> None:
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.httpd.block_on_close = False  # type: ignore[attr-defined]
        self.thread = threading.Thread(
            target=self.httpd.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True
        )

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"

    @property
    def count(self) -> int:
        with self.lock:
            return len(self.requests)


@pytest.fixture
def server() -> Iterator[ScriptedServer]:
    srv = ScriptedServer()
    srv.thread.start()
    try:
        yield srv
    finally:
        srv.httpd.shutdown()
        srv.httpd.server_close()
        srv.thread.join(timeout=5)


@pytest.fixture(autouse=True)
def _no_env(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in (
        "ACTOWL_LLM_MODEL",
        "ACTOWL_LLM_BASE_URL",
        "OPENAI_BASE_URL",
        "ACTOWL_LLM_API_KEY",
        "OPENAI_API_KEY",
        "ACTOWL_LLM_CACHE",
    ):
        monkeypatch.delenv(name, raising=False)


class StubFallback:
    """Recognisable answers, and a record of which jobs fell back."""

    name = "stub"

    def __init__(self) -> None:
        self.calls: list[str] = []

    def classify(self, classes: Sequence[str], environment: str) -> dict[str, float]:
        self.calls.append("classify")
        return {c: 0.3 for c in classes}

    def question(self, target: str, context: SceneContext) -> str:
        self.calls.append("question")
        return f"stub question about {target}?"

    def understand(
        self,
        question: str,
        answer_text: str,
        responder: str | None,
        owners: Sequence[str],
        relations: Mapping[str, Mapping[str, str]],
    ) -> Interpretation:
        self.calls.append("understand")
        return Interpretation("jiro", 0.5, "stub rule")

    def predict_all(self, scene: Scene, answers: Mapping[str, str]) -> dict[str, str]:
        self.calls.append("predict_all")
        return {o.id: "jiro" for o in scene.objects}


class Sleeps:
    def __init__(self) -> None:
        self.delays: list[float] = []

    def __call__(self, seconds: float) -> None:
        self.delays.append(seconds)


def make(server: ScriptedServer, **options: Any) -> tuple[OpenAIBackend, StubFallback, Sleeps]:
    fallback = StubFallback()
    sleeps = Sleeps()
    options.setdefault("timeout", 2.0)
    options.setdefault("max_retries", 2)
    options.setdefault("backoff", 0.25)
    backend = OpenAIBackend(
        base_url=server.base_url, model="test-model", fallback=fallback, sleep=sleeps, **options
    )
    return backend, fallback, sleeps


def understand(backend: OpenAIBackend, text: str = "it's my father's") -> Interpretation:
    return backend.understand("Whose red cup is this?", text, "hanako", OWNERS, RELATIONS)


@pytest.fixture(scope="module")
def scene() -> Scene:
    return load_scene(SCENE_PATH)


# ------------------------------------------------------------------------------------
# Good replies
# ------------------------------------------------------------------------------------
def test_good_reply_is_parsed_and_request_is_well_formed(server: ScriptedServer) -> None:
    backend, fallback, sleeps = make(server)
    result = understand(backend)
    assert result == Interpretation("taro", 0.9, "llm")
    assert server.count == 1 and fallback.calls == [] and sleeps.delays == []
    body = server.requests[0]
    assert body["model"] == "test-model"
    assert body["temperature"] == 0.0
    assert body["max_tokens"] == 32 and body["stop"] == ["\n\n"]
    assert [m["role"] for m in body["messages"]] == ["system", "user"]
    user = body["messages"][1]["content"]
    assert 'Responding user: "hanako"' in user and "it's my father's" in user
    assert "hanako's father is taro" in user
    # no key configured: a placeholder is sent, never an empty header
    assert server.headers[0]["authorization"] == "Bearer not-needed"


def test_api_key_model_and_base_url_from_environment(
    server: ScriptedServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ACTOWL_LLM_BASE_URL", server.base_url)
    monkeypatch.setenv("OPENAI_BASE_URL", "http://127.0.0.1:9/v1")  # the ACTOWL_ one wins
    monkeypatch.setenv("ACTOWL_LLM_MODEL", "local-gguf")
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test")
    backend = OpenAIBackend(fallback=StubFallback())
    assert understand(backend).owner == "taro"
    assert server.requests[0]["model"] == "local-gguf"
    assert server.headers[0]["authorization"] == "Bearer sk-test"


def test_default_model_is_the_papers() -> None:
    assert OpenAIBackend().model == "gpt-4-0613"


def test_shared_reply(server: ScriptedServer) -> None:
    server.script = [("reply", 'answer_output = "Shared"')]
    backend, _, _ = make(server)
    assert understand(backend, "we all use it").owner == SHARED


def test_classify_good_list(server: ScriptedServer) -> None:
    server.script = [("reply", "Owned_object = [cup, Books, 'Laptop']")]
    backend, fallback, _ = make(server)
    got = backend.classify(["Cup", "Book", "Laptop", "Clock", "Potted Plant"], "laboratory")
    assert got == {"Cup": 0.9, "Book": 0.9, "Laptop": 0.9, "Clock": 0.1, "Potted Plant": 0.1}
    assert fallback.calls == []
    prompt = server.requests[0]["messages"][1]["content"]
    assert "university laboratory" in prompt and "shared space for meetings" in prompt
    assert "existing_object = [Cup, Book, Laptop, Clock, Potted Plant]" in prompt


def test_classify_household_phrase(server: ScriptedServer) -> None:
    server.script = [("reply", "Owned_object = []")]
    backend, fallback, _ = make(server)
    assert backend.classify(["Cup", "Clock"], "household") == {"Cup": 0.1, "Clock": 0.1}
    assert "family household" in server.requests[0]["messages"][1]["content"]
    assert fallback.calls == []


def test_classify_unmatched_names_fall_back_for_the_unlisted(server: ScriptedServer) -> None:
    server.script = [("reply", "Owned_object = [Cup, Labtop]")]
    backend, fallback, _ = make(server)
    got = backend.classify(["Cup", "Laptop", "Clock"], "household")
    assert got == {"Cup": 0.9, "Laptop": 0.3, "Clock": 0.3}
    assert fallback.calls == ["classify"]


def test_classify_without_list_falls_back(server: ScriptedServer) -> None:
    server.script = [("reply", "Cups are usually personal, clocks are shared.")]
    backend, fallback, _ = make(server)
    assert backend.classify(["Cup", "Clock"], "household") == {"Cup": 0.3, "Clock": 0.3}
    assert fallback.calls == ["classify"]


def test_question_good_and_rejected(server: ScriptedServer, scene: Scene) -> None:
    context = SceneContext(scene, {"book-1": "hanako"})
    server.script = [
        ("reply", '"Is the small red cup by the reading desk yours?"'),
        ("reply", "Is the red cup at (-8.8, 2.2) yours?"),
        ("reply", "Whose " + "very " * 40 + "red cup is it?"),
    ]
    backend, fallback, _ = make(server)
    assert backend.question("cup-1", context) == "Is the small red cup by the reading desk yours?"
    assert backend.question("cup-1", context) == "stub question about cup-1?"
    assert backend.question("cup-1", context) == "stub question about cup-1?"
    assert fallback.calls == ["question", "question"]
    prompt = server.requests[0]["messages"][1]["content"]
    assert "observed user: hanako" in prompt and "No coordinates" in prompt


def test_predict_all_good_partial_and_answers_kept(server: ScriptedServer, scene: Scene) -> None:
    ids = scene.object_ids
    full = "\n".join(f"{oid} = {'Shared' if i >= 9 else 'taro'}" for i, oid in enumerate(ids))
    server.script = [("reply", full), ("reply", f"{ids[0]} = hanako\n{ids[1]} = nobody")]
    backend, fallback, _ = make(server)
    got = backend.predict_all(scene, {ids[2]: "jiro"})
    assert got == {
        oid: ("jiro" if i == 2 else SHARED if i >= 9 else "taro") for i, oid in enumerate(ids)
    }
    assert fallback.calls == []
    got = backend.predict_all(scene, {})
    assert got == {oid: ("hanako" if i == 0 else "jiro") for i, oid in enumerate(ids)}
    assert fallback.calls == ["predict_all"]


# ------------------------------------------------------------------------------------
# Failures
# ------------------------------------------------------------------------------------
def test_timeout_is_retried_then_falls_back(server: ScriptedServer) -> None:
    server.script = [("sleep", 1.5)]
    backend, fallback, sleeps = make(server, timeout=0.3, max_retries=1)
    start = time.monotonic()
    result = understand(backend)
    elapsed = time.monotonic() - start
    assert server.count == 2
    assert sleeps.delays == [0.25]
    assert result.owner == "jiro" and result.reason == "fallback: timeout; stub rule"
    assert fallback.calls == ["understand"]
    assert elapsed < 1.4  # two client timeouts, not the server's sleep


def test_500_then_success_is_retried(server: ScriptedServer) -> None:
    server.script = [("status", 500), ("status", 503), ("reply", 'answer_output = "hanako"')]
    backend, fallback, sleeps = make(server, max_retries=2)
    assert understand(backend, "mine").owner == "hanako"
    assert server.count == 3
    assert sleeps.delays == [0.25, 0.5]  # exponential backoff
    assert fallback.calls == []


def test_persistent_500_falls_back_after_max_retries(server: ScriptedServer) -> None:
    server.script = [("status", 500)]
    backend, _fallback, sleeps = make(server, max_retries=3, backoff=1.0, max_backoff=3.0)
    result = understand(backend)
    assert server.count == 4
    assert sleeps.delays == [1.0, 2.0, 3.0]
    assert result.reason.startswith("fallback: HTTP 500")
    assert backend.stats == {"requests": 4, "cache_hits": 0, "fallbacks": 1}


def test_4xx_is_not_retried(server: ScriptedServer) -> None:
    server.script = [("status", 400)]
    backend, _fallback, sleeps = make(server)
    result = understand(backend)
    assert server.count == 1 and sleeps.delays == []
    assert result.reason.startswith("fallback: HTTP 400")


def test_connection_refused_falls_back() -> None:
    fallback = StubFallback()
    sleeps = Sleeps()
    backend = OpenAIBackend(
        base_url="http://127.0.0.1:9/v1",
        fallback=fallback,
        max_retries=2,
        backoff=0.1,
        sleep=sleeps,
    )
    result = understand(backend)
    assert result.reason.startswith("fallback: connection error")
    assert sleeps.delays == [0.1, 0.2]


@pytest.mark.parametrize(
    ("reply", "why"),
    [
        ('answer_output = "saburo"', "not in the list"),
        ("Let me think step by step about who this object could belong to.", "prose"),
        ("It is either taro's or hanako's.", "two names"),
        ('answer_output = "taro"\nanswer_output = "jiro"', "two answers"),
        ('answer_output = "taro, probably"', "value is not a name"),
        ("   ", "blank"),
        ("\n<a name from user_list, or Shared>", "template echoed"),
        ('answer_output = "<a name from user_list, or Shared>"', "template echoed"),
    ],
)
def test_unusable_understanding_reply_falls_back(
    server: ScriptedServer, reply: str, why: str
) -> None:
    server.script = [("reply", reply)]
    backend, _fallback, sleeps = make(server)
    result = understand(backend)
    assert result.owner == "jiro", why
    assert result.reason.startswith("fallback: "), why
    assert server.count == 1 and sleeps.delays == []  # a bad reply is not retried


def test_malformed_json_falls_back(server: ScriptedServer) -> None:
    server.script = [("raw", b'{"choices": [ not json')]
    backend, _fallback, _ = make(server)
    result = understand(backend)
    assert result.reason == "fallback: malformed response; stub rule"
    assert server.count == 1


def test_json_without_choices_falls_back(server: ScriptedServer) -> None:
    server.script = [("raw", b'{"object": "chat.completion"}')]
    backend, _, _ = make(server)
    assert understand(backend).reason.startswith("fallback: ")


# ------------------------------------------------------------------------------------
# A session never crashes
# ------------------------------------------------------------------------------------
FAILURES = [
    [("status", 500)],
    [("status", 404)],
    [("raw", b"<html>not json</html>")],
    [("reply", "I am a helpful assistant. 12.5, 3.1, 'x'")],
    [("reply", "")],
]


@pytest.mark.parametrize("script", FAILURES)
@pytest.mark.parametrize("fallback", ["stub", "none", "broken"])
def test_every_job_returns_a_valid_result_on_failure(
    server: ScriptedServer, scene: Scene, script: list[tuple[str, Any]], fallback: str
) -> None:
    server.script = script

    class Broken(StubFallback):
        def understand(self, *args: Any, **kwargs: Any) -> Interpretation:
            raise RuntimeError("bug in the fallback")

        def classify(self, *args: Any, **kwargs: Any) -> dict[str, float]:
            raise RuntimeError("bug in the fallback")

        def question(self, *args: Any, **kwargs: Any) -> str:
            raise RuntimeError("bug in the fallback")

        def predict_all(self, *args: Any, **kwargs: Any) -> dict[str, str]:
            raise RuntimeError("bug in the fallback")

    chosen: Any = {"stub": StubFallback(), "none": "none", "broken": Broken()}[fallback]
    backend = OpenAIBackend(
        base_url=server.base_url, fallback=chosen, max_retries=1, backoff=0.0, timeout=2.0
    )
    interp = backend.understand("Whose cup?", "mine", "hanako", scene.owners, scene.relations)
    assert isinstance(interp, Interpretation)
    assert interp.owner in {*scene.owners, SHARED, UNKNOWN}
    assert 0.0 <= interp.confidence <= 1.0 and interp.reason.startswith("fallback: ")
    probs = backend.classify(scene.classes, scene.environment)
    assert set(probs) == set(scene.classes) and all(0.0 <= p <= 1.0 for p in probs.values())
    question = backend.question("cup-1", SceneContext(scene, {}))
    assert isinstance(question, str) and question.strip() and check_question(question)[0]
    predicted = backend.predict_all(scene, {"cup-1": "hanako"})
    assert list(predicted) == scene.object_ids and predicted["cup-1"] == "hanako"
    assert set(predicted.values()) <= {*scene.owners, SHARED}


def test_neutral_fallback_is_a_language_backend() -> None:
    assert isinstance(NeutralBackend(), LanguageBackend)
    assert isinstance(OpenAIBackend(), LanguageBackend)


# ------------------------------------------------------------------------------------
# Cache
# ------------------------------------------------------------------------------------
def test_cache_hit_sends_no_request(server: ScriptedServer, tmp_path: Path) -> None:
    backend, _, _ = make(server, cache_dir=tmp_path / "cache")
    first = understand(backend)
    assert first.reason == "llm" and server.count == 1
    second = understand(backend)
    assert second.owner == "taro" and second.reason == "llm (cached)"
    assert server.count == 1
    understand(backend, "a different answer")
    assert server.count == 2
    files = sorted((tmp_path / "cache").iterdir())
    assert len(files) == 2 and all(f.suffix == ".json" and len(f.stem) == 64 for f in files)
    entry = json.loads(files[0].read_text())
    assert set(entry) == {"request", "reply"}
    assert backend.stats["cache_hits"] == 1


def test_cache_is_independent_of_base_url_and_env(
    server: ScriptedServer, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    backend, _, _ = make(server, cache_dir=tmp_path)
    understand(backend)
    monkeypatch.setenv("ACTOWL_LLM_CACHE", str(tmp_path))
    offline = OpenAIBackend(base_url="http://127.0.0.1:9/v1", model="test-model", max_retries=0)
    assert understand(offline) == Interpretation("taro", 0.9, "llm (cached)")
    assert server.count == 1


def test_failures_are_not_cached(server: ScriptedServer, tmp_path: Path) -> None:
    server.script = [("status", 500), ("reply", 'answer_output = "hanako"')]
    backend, _, _ = make(server, cache_dir=tmp_path, max_retries=0)
    assert understand(backend).reason.startswith("fallback: HTTP 500")
    assert understand(backend).owner == "hanako"
    assert understand(backend).reason == "llm (cached)"
    assert server.count == 2


def test_cache_key_and_corrupt_entry(tmp_path: Path) -> None:
    request = {"model": "m", "messages": [{"role": "user", "content": "hi"}], "temperature": 0}
    reordered = {"temperature": 0, "messages": [{"content": "hi", "role": "user"}], "model": "m"}
    assert request_key(request) == request_key(reordered)
    assert request_key(request) != request_key({**request, "temperature": 0.5})
    cache = ResponseCache(tmp_path / "c")
    assert cache.get(request) is None and len(cache) == 0
    cache.put(request, "reply text")
    assert cache.get(reordered) == "reply text" and len(cache) == 1
    assert not list((tmp_path / "c").glob(".tmp-*"))
    cache.path_for(request).write_text("{truncated")
    assert cache.get(request) is None


# ------------------------------------------------------------------------------------
# Nothing is sent unless this backend is chosen and used
# ------------------------------------------------------------------------------------
def test_nothing_is_sent_by_default(
    server: ScriptedServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ACTOWL_LLM_BASE_URL", server.base_url)
    monkeypatch.setenv("OPENAI_BASE_URL", server.base_url)
    import actowl.language  # noqa: F401

    OpenAIBackend()  # constructing sends nothing either
    from actowl.language.registry import get_backend

    default = get_backend("rules")
    answer = default.understand("Whose cup?", "mine", "hanako", OWNERS, RELATIONS)
    assert answer.owner == "hanako"  # understood offline, by the rules
    assert server.count == 0


def test_default_fallback_is_rules(server: ScriptedServer) -> None:
    from actowl.language import rules

    server.script = [("status", 500)]
    backend = OpenAIBackend(base_url=server.base_url, max_retries=0)
    assert isinstance(backend.fallback, rules.RulesBackend)
    result = understand(backend, "it's my father's")
    assert result.reason.startswith("fallback: HTTP 500")
    assert result.owner in {*OWNERS, SHARED, UNKNOWN}


# ------------------------------------------------------------------------------------
# Parsers alone
# ------------------------------------------------------------------------------------
def test_parsers() -> None:
    assert parse_owner_reply('answer_output = "Hanako"', OWNERS) == "hanako"
    assert parse_owner_reply("answer_output = hanako's", OWNERS) == "hanako"
    assert parse_owner_reply("jiro", OWNERS) == "jiro"
    assert parse_owner_reply("It belongs to jiro.", OWNERS) == "jiro"
    assert parse_owner_reply("jirokichi", OWNERS) is None
    assert parse_owner_reply("shared", OWNERS) == SHARED
    assert parse_owned_list("thinking...\nOwned_object = [a]\nOwned_object = [b, c]") == ["b", "c"]
    assert parse_owned_list("no list") is None
    assert check_question("Question: Is this blue cup yours?") == ("Is this blue cup yours?", "")
    assert check_question("Is the cup at x=3 yours?")[0] is None
    assert check_question("Is the cup near 1, 2 yours?")[0] is None
    assert check_question("Is one of the 2 cups yours?")[0] == "Is one of the 2 cups yours?"
    ids = ["cup-1", "cup-2"]
    assert parse_predictions("- cup-1: Taro\ncup-2 = Shared\ncup-3 = jiro", ids, OWNERS) == {
        "cup-1": "taro",
        "cup-2": SHARED,
    }


def test_prompts_follow_the_paper(scene: Scene) -> None:
    msgs = prompts.understanding_messages("Whose?", "mine", None, OWNERS, {})
    assert 'Responding user: "unknown"' in msgs[1]["content"]
    assert 'user_list = ["taro", "hanako", "jiro"]' in msgs[1]["content"]
    assert prompts.environment_phrase("a ship's galley") == "The environment is a ship's galley."
    q = prompts.question_messages(scene, "cup-1", {})[1]["content"]
    target = q.split("Object in question:")[1]
    assert "Cup (red, small, round)" in target and "near the reading desk in the bedroom" in target
    assert "cup-1" not in q  # ids are not shown to the question writer
    p = prompts.prediction_messages(scene, {"cup-1": "hanako"})[1]["content"]
    assert "cup-1: Cup (red, small, round)" in p and "observed user: hanako" in p


def test_an_owner_with_someone_to_ask(server: ScriptedServer) -> None:
    from actowl.language.openai_backend import split_suggestion

    assert split_suggestion('answer_output = "taro; ask: jiro"') == (
        'answer_output = "taro"',
        "jiro",
    )
    assert split_suggestion('answer_output = "taro"') == ('answer_output = "taro"', None)
    server.script = [("reply", 'answer_output = "taro; ask: jiro"')]
    backend, fallback, _ = make(server)
    got = understand(backend, "Probably Taro's, but ask Jiro to be sure.")
    assert (got.owner, got.suggest, fallback.calls) == ("taro", "jiro", [])
    server.script = [("reply", 'answer_output = "taro; ask: nobody"')]
    assert understand(backend, "x").suggest is None  # validated: not an owner

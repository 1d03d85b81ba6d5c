"""The OpenAI-compatible backend on the tuning corpora, through the scripted server of its tests.

Run:  python benchmarks/openai_v2.py [--model oracle|rules] [--out docs/results/language/openai_v2.txt]

No language model runs: tests/test_openai_backend.py's ScriptedServer answers every Prompt 3 with
a stand-in, and the backend has no fallback (``fallback="none"``: what is scored is the backend
alone). ``oracle`` replies the corpus label itself in the reply format the prompt asks for
(``answer_output = "mei"``, ``"ask: mei"`` for a deferral, ``"mei; ask: mei"`` for both, ``"a+b"`` for several owners,
``"unknown"``); ``rules`` replies what the offline rules backend reads. What is measured is
what the backend adds or loses between a model's reply and the stored understanding: the prompt
carries the answer, responder, owners, relations and groups (the stand-in finds its case from the
prompt alone), the reply is parsed and validated, groups and deferrals survive. A score below
100 % with ``oracle`` is a loss in the backend, not in a model. The same scoring as
benchmarks/understanding_v2.py (tests/v2_scoring.py).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

from _table import emit

from actowl.language.base import CONFIRM_THRESHOLD
from actowl.language.openai_backend import OpenAIBackend
from actowl.language.rules import RulesBackend

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from test_openai_backend import ScriptedServer  # noqa: E402
from v2_scoring import TUNING, load, score  # noqa: E402

_ANSWER = re.compile(r'^Answer: "(.*)"$', re.MULTILINE | re.DOTALL)
_RESPONDER = re.compile(r'^Responding user: "([^"]*)"', re.MULTILINE)
_USERS = re.compile(r"^user_list = \[(.*)\]$", re.MULTILINE)


def stand_in(model: str) -> Any:
    """The reply function: the prompt's answer, responder and owners → a reply line."""
    cases: dict[tuple[str, str, tuple[str, ...]], dict[str, Any]] = {}
    scenes: dict[str, dict[str, Any]] = {}
    for path in TUNING:
        sc, cs = load(path)
        scenes.update(sc)
        for c in cs:
            owners = tuple(str(o) for o in sc[c["scene"]]["owners"])
            cases[(str(c["answer"]), str(c["responder"]), owners)] = c
    rules = RulesBackend(embeddings="off")

    def reply(request: dict[str, Any]) -> str:
        text = request["messages"][-1]["content"]
        answer = _ANSWER.search(text.split("\nWork out")[0] + "\n")
        who = _RESPONDER.search(text)
        users = _USERS.search(text)
        if not (answer and who and users):
            return 'answer_output = "unknown"'
        owners = tuple(u.strip().strip('"') for u in users.group(1).split(","))
        case = cases.get((answer.group(1).rstrip('"').rstrip(), who.group(1), owners))
        if case is None:
            return 'answer_output = "unknown"'
        if model == "oracle":
            if case.get("suggest") and case["expected"] != "unknown":
                return f'answer_output = "{case["expected"]}; ask: {case["suggest"]}"'
            if case.get("suggest"):
                return f'answer_output = "ask: {case["suggest"]}"'
            return f'answer_output = "{case["expected"]}"'
        scene = scenes[case["scene"]]
        got = rules.understand("", case["answer"], case["responder"], list(owners),
                               scene.get("relations") or {}, tuple(scene.get("groups") or ()))  # fmt: skip
        if got.owner != "unknown" and got.suggest:
            return f'answer_output = "{got.owner}; ask: {got.suggest}"'
        if got.owner == "unknown" and got.suggest:
            return f'answer_output = "ask: {got.suggest}"'
        if got.owner == "unknown" and got.members:
            return f'answer_output = "{"+".join(got.members)}"'
        return f'answer_output = "{got.owner}"'

    return reply


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", choices=("oracle", "rules"), default="oracle")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    server = ScriptedServer()
    server.script = [("call", stand_in(args.model))]
    server.thread.start()
    try:
        backend = OpenAIBackend(base_url=server.base_url, model="stand-in", timeout=10.0,
                                max_retries=0, fallback="none")  # fmt: skip
        rows = [r for path in TUNING for r in score(backend, path)]
    finally:
        server.httpd.shutdown()
        server.httpd.server_close()
    right = sum(r.right for r in rows)
    wrong = [r for r in rows if r.definite_wrong]
    lines = [
        f"openai backend, stand-in model {args.model!r} behind the scripted test server, "
        f"tuning data ({', '.join(p.name for p in TUNING)})",
        "",
        f"right: {right} / {len(rows)} ({right / len(rows):.1%}); requests: {server.count}",
        f"definite wrong owners: {len(wrong)}; at or above the threshold {CONFIRM_THRESHOLD}: "
        f"{sum(r.confidence >= CONFIRM_THRESHOLD for r in wrong)}",
        "",
        "| kind | right | accuracy |",
        "|---|---|---|",
    ]
    kinds: dict[str, list[bool]] = defaultdict(list)
    for r in rows:
        kinds[str(r.case["kind"])].append(r.right)
    lines += [
        f"| {k} | {sum(v)} / {len(v)} | {sum(v) / len(v):.1%} |" for k, v in sorted(kinds.items())
    ]
    lines += ["", "misses:"]
    lines += [
        f"- {r.case['id']} ({r.case['responder']}): {r.case['answer']!r} -> {r.owner} "
        f"members={list(r.members)} suggest={r.suggest}; expected {r.case['expected']} "
        f"suggest={r.case.get('suggest')}"
        for r in rows
        if not r.right
    ]
    emit(lines, args.out)


if __name__ == "__main__":
    main()

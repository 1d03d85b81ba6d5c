"""The allocator setting of actowl.engine.heap: freed work arrays stay mapped between questions.

Each case runs in a fresh interpreter, because the setting is made once per process and the
environment decides whether it is made. Page faults are counted, not timed: a question that
reuses the heap touches no new pages, one whose memory went back to the system touches its
whole working set again.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from actowl.engine import heap

pytestmark = pytest.mark.skipif(not heap._glibc(), reason="the setting is glibc's mallopt")

PROBE = """
import json, resource
from actowl.engine.heap import keep_freed_memory
from actowl.engine.learner import Learner
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

scene = load_scene(bundled_scene_path("exp3-laboratory"))
truth = scene.ground_truth()
learner = Learner(scene, Settings(selector="lookahead", elimination=3.0), seed=0)
for oid in scene.object_ids[:10]:
    learner.tell(oid, truth[oid])
learner.ask()  # warm-up: the heap grows to the question's working set
faults = []
for _ in range(5):
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    learner.ask()
    faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
print(json.dumps({"decided": keep_freed_memory(), "faults": sorted(faults)[2]}))
"""


def probe(**env_changes: str) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    env.pop("GLIBC_TUNABLES", None)
    env.update(env_changes)
    env["OPENBLAS_NUM_THREADS"] = "1"
    out = subprocess.run(
        [sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True
    )
    return json.loads(out.stdout)


def test_a_question_reuses_the_heap():
    kept = probe()
    assert kept["decided"] == "set"
    # the look-ahead with elimination frees ~12 MB per question: ~3 000 pages if returned
    assert kept["faults"] < 100, kept


def test_the_environment_keeps_its_own_allocator_settings():
    # glibc's default trim threshold, set explicitly: the allocator is left alone, and then
    # every question maps its working set afresh
    system = probe(MALLOC_TRIM_THRESHOLD_="131072")
    assert system["decided"] == "environment"
    assert system["faults"] > 1000, system
    tuned = probe(GLIBC_TUNABLES="glibc.malloc.trim_threshold=131072")
    assert tuned["decided"] == "environment"


def test_the_first_answer_stands(monkeypatch):
    monkeypatch.setattr(heap, "_decided", "not glibc")
    assert heap.keep_freed_memory() == "not glibc"

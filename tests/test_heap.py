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
import json, resource, sys
from actowl.engine import heap
from actowl.engine.heap import keep_freed_memory
if sys.argv[1] == "opt-in":
    keep_freed_memory()  # what the actowl command does first
from actowl.engine.learner import Learner
from actowl.engine.snapshot import dump_learner, load_learner
from actowl.engine.settings import Settings
from actowl.scenes.bundled import bundled_scene_path
from actowl.scenes.scene import load_scene

scene = load_scene(bundled_scene_path("exp3-laboratory"))
truth = scene.ground_truth()
learner = Learner(scene, Settings(selector="lookahead", elimination=3.0), seed=0)
for oid in scene.object_ids[:10]:
    learner.tell(oid, truth[oid])
learner.ask()  # warm-up: the heap grows to the question's working set
learner = load_learner(dump_learner(learner))
faults = []
for _ in range(5):
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    learner.ask()
    faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
untouched = heap._decided is None
print(json.dumps({"untouched": untouched, "decided": keep_freed_memory(), "faults": sorted(faults)[2]}))
"""


def probe(opt_in: bool = True, **env_changes: str) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    env.pop("GLIBC_TUNABLES", None)
    env.update(env_changes)
    env["OPENBLAS_NUM_THREADS"] = "1"
    out = subprocess.run(
        [sys.executable, "-c", PROBE, "opt-in" if opt_in else "library"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout)


def test_a_question_reuses_the_heap():
    kept = probe()
    assert kept["decided"] == "set"
    # the look-ahead with elimination frees ~12 MB per question: ~3 000 pages if returned
    assert kept["faults"] < 100, kept


def test_the_library_leaves_the_allocator_alone():
    # a learner made, taught, asked and read back from a snapshot never sets the allocator:
    # the process-wide setting is the application's (then each question maps afresh)
    alone = probe(opt_in=False)
    assert alone["untouched"] is True
    assert alone["faults"] > 1000, alone


def test_the_environment_keeps_its_own_allocator_settings():
    # glibc's default trim threshold, set explicitly: the allocator is left alone, and then
    # every question maps its working set afresh
    system = probe(MALLOC_TRIM_THRESHOLD_="131072")
    assert system["decided"] == "environment"
    assert system["faults"] > 1000, system
    tuned = probe(GLIBC_TUNABLES="glibc.malloc.trim_threshold=131072")
    assert tuned["decided"] == "environment"


class FakeLibc:
    """Records every mallopt call; answers each with ``ok`` (1: accepted, 0: refused)."""

    def __init__(self, ok: int = 1):
        self.ok = ok
        self.calls: list[tuple[int, int]] = []

    def mallopt(self, param: int, value: int) -> int:
        self.calls.append((param, value))
        return self.ok


@pytest.fixture
def fake_libc(monkeypatch):
    import ctypes

    libc = FakeLibc()
    monkeypatch.setattr(ctypes, "CDLL", lambda name: libc)
    monkeypatch.setattr(heap, "_decided", None)
    monkeypatch.setattr(heap, "_glibc", lambda: True)
    for name in (*heap._ALLOCATOR_VARIABLES, "GLIBC_TUNABLES"):
        monkeypatch.delenv(name, raising=False)
    return libc


def test_the_first_answer_stands(fake_libc, monkeypatch):
    # the first call pins both thresholds; later calls change nothing, even when the
    # environment now configures the allocator
    assert heap.keep_freed_memory() == "set"
    assert fake_libc.calls == [(-3, 32 << 20), (-1, 64 << 20)]  # M_MMAP_, M_TRIM_THRESHOLD
    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "131072")
    assert heap.keep_freed_memory() == "set"
    assert len(fake_libc.calls) == 2


def test_an_environment_setting_is_decided_once_and_mallopt_never_called(fake_libc, monkeypatch):
    monkeypatch.setenv("GLIBC_TUNABLES", "glibc.malloc.mmap_threshold=4096")
    assert heap.keep_freed_memory() == "environment"
    monkeypatch.delenv("GLIBC_TUNABLES")
    assert heap.keep_freed_memory() == "environment" and fake_libc.calls == []


def test_a_refused_value_is_reported(fake_libc):
    fake_libc.ok = 0
    assert heap.keep_freed_memory() == "refused"
    assert len(fake_libc.calls) == 2  # both were tried


def test_the_actowl_command_opts_in(fake_libc):
    from typer.testing import CliRunner

    from actowl.cli.main import app

    assert CliRunner().invoke(app, ["scenes"]).exit_code == 0
    assert heap._decided == "set"
    assert fake_libc.calls == [(-3, 32 << 20), (-1, 64 << 20)]


def test_the_experiment_workers_opt_in(fake_libc):
    from actowl.experiments.harness import make_tasks, run_task

    task = make_tasks(["exp1"], trials=1, variants=["random"], max_questions=1)[0]
    run_task(task)
    assert heap._decided == "set" and len(fake_libc.calls) == 2

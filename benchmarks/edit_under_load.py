"""Answers during an edit that rewrites the past: do they keep flowing?

A served store with the ``--preset`` settings (default ``recommended``, what ``actowl serve``
gives a new store) whose log holds ``--answers`` answers (default 400, each committed alone)
about a generated 60-object home with 4 owners (objects in turn, owners at random, as
``benchmarks/write_cost.py`` fills its log). The store is built once and kept in
``--cache`` (default: a folder of the system's temporary directory); each scenario runs on a
copy of it. Per scenario the server is started on 127.0.0.1 (``actowl serve``, the offline
rules backend, no token), then ``--clients`` threads post structured answers in a loop
(a random object and owner, as ``benchmarks/load.py``; a fresh ``Idempotency-Key`` each; 10 s client
timeout; no retry) for ``--seconds``; ``--edit-at`` seconds in, one edit that rewrites the
past is issued:

* ``move``: ``PATCH /api/objects/{id}``, an answered object moved to another area (its
  answers go stale);
* ``undo``: ``POST /api/undo`` (the last answer of the log is taken back);
* ``owner``: ``POST /api/objects/{id}/owner``, "this is now X's" about an answered object
  (its answers are superseded);
* ``edit-process``: ``actowl edit move`` in a process of its own while ``serve`` runs.

Printed per scenario: how long the edit took (its request, or the ``actowl edit`` process;
for that one its CPU time too) and how soon after it was issued its event was committed, the
answers acknowledged (200), stored (their keys in the log afterwards) and lost (acknowledged
but not stored), the client timeouts and the other statuses, answer latency p50 / p99 / max
and the answers slower than 1 s, the replies that said ``rebuilding`` and the answers the log
holds as queued behind a rebuild, the server's CPU seconds during the run, how long after the
clients stopped the served state was no longer provisional (``rebuilding``, where the server
reports it; this includes the 1 s the log must stay still), and whether the served
ownership at the end equals a full replay of the log (every probability to 6 places; when
not, the store and the served ownership are kept in the cache folder). Targets: p99 <= 1 s,
0 timeouts, 0 lost, equal to a replay.

    python benchmarks/edit_under_load.py                        # every scenario, 30 s each
    python benchmarks/edit_under_load.py --scenario move --seconds 20

Loopback only; bounded: at most 50 clients and 120 s per scenario (and 180 s of waiting
for the server to start and to finish its rebuild).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from datetime import UTC, datetime
from pathlib import Path

import httpx
import numpy as np

from actowl.app.events import parse_time
from actowl.app.replay import ownership_json
from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import PRESETS
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import Scene, scene_from_data

TIMEOUT = 10.0
SCENARIOS = ("move", "undo", "owner", "edit-process")
#: Longest wait for the server to start (it may rebuild from the log) and, after the run, to
#: finish a rebuild under way.
WAIT = 180.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def raw_events(db: Path, sql: str) -> list:
    raw = sqlite3.connect(db)
    try:
        return raw.execute(sql).fetchall()
    finally:
        raw.close()


def cpu_seconds(pid: int) -> float:
    """User + system CPU of a running process (Linux /proc)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def home(seed: int) -> Scene:
    return scene_from_data(generate_scene("household", owners=4, objects=60, seed=seed))


def cached_store(cache: Path, preset: str, answers: int, seed: int) -> Path:
    """The store with ``answers`` answers, built once (each answer committed alone)."""
    cache.mkdir(parents=True, exist_ok=True)
    path = cache / f"home-{preset}-{answers}-seed{seed}-random.sqlite"
    if path.is_file():
        return path
    scene = home(seed)
    rng = random.Random(seed)
    tmp = cache / f".building-{os.getpid()}.sqlite"
    for suffix in ("", "-wal", "-shm"):
        Path(f"{tmp}{suffix}").unlink(missing_ok=True)
    print(f"building the store ({answers} answers, {preset}) in {path} ...", flush=True)
    start = time.monotonic()
    store = Store.create(tmp, scene, StoreConfig(settings=PRESETS[preset]), seed=seed)
    try:
        ids, owners = scene.object_ids, list(scene.owners)
        for n in range(answers):
            who = rng.choice(owners)
            store.record_answer(ids[n % len(ids)], text=who, responder=None, owner=who,
                                confidence=1.0, effect="tell")  # fmt: skip
    finally:
        store.close()
    db = sqlite3.connect(tmp)
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    db.close()
    os.replace(tmp, path)
    for suffix in ("-wal", "-shm"):
        Path(f"{tmp}{suffix}").unlink(missing_ok=True)
    print(f"  built in {time.monotonic() - start:.0f} s", flush=True)
    return path


class Tally:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.statuses: Counter[str] = Counter()
        self.latencies: list[float] = []
        self.acknowledged: list[str] = []
        self.rebuilding = 0  # replies that said the state served is provisional


def client(url: str, scene: Scene, stop: float, seed: int, tally: Tally) -> None:
    rng = random.Random(seed)
    ids, owners = scene.object_ids, list(scene.owners)
    with httpx.Client(base_url=url, timeout=TIMEOUT) as http:
        n = 0
        while time.monotonic() < stop:
            n += 1
            key = f"c{seed}-{n}"
            body = {"object": rng.choice(ids), "answer": rng.choice(owners)}
            start = time.monotonic()
            try:
                r = http.post("/api/answer", json=body, headers={"Idempotency-Key": key})
                status = str(r.status_code)
            except httpx.TimeoutException:
                status, r = "timeout", None
            except httpx.HTTPError:
                status, r = "error", None
            took = time.monotonic() - start
            with tally.lock:
                tally.statuses[status] += 1
                tally.latencies.append(took)
                if status == "200":
                    tally.acknowledged.append(key)
                    if r is not None and r.json().get("rebuilding"):
                        tally.rebuilding += 1
            if status not in ("200", "timeout", "error"):
                time.sleep(0.05)  # a 503 or the like: do not spin


def answered_object(db: Path, scene: Scene) -> tuple[str, str]:
    """An object with answers, and an area other than its own."""
    raw = sqlite3.connect(db)
    rows = raw.execute("SELECT object_id FROM events WHERE kind = 'answer'").fetchall()
    raw.close()
    counts = Counter(str(r[0]) for r in rows)
    object_id = counts.most_common(1)[0][0]
    obj = scene.object(object_id)
    mine = scene.area_of(obj)
    other = next(a for a in scene.areas if mine is None or a.name != mine.name)
    return object_id, other.name


def issue_edit(scenario: str, url: str, db: Path, scene: Scene, out: dict) -> None:
    object_id, area = answered_object(db, scene)
    target = next(a for a in scene.areas if a.name == area)
    x, y = target.center
    owner = next(o for o in scene.owners if o != scene.object(object_id).owner)
    start = time.monotonic()
    out["issued"] = datetime.now(UTC)
    try:
        if scenario == "edit-process":
            actowl = str(Path(sys.executable).parent / "actowl")
            proc = subprocess.Popen(
                [actowl, "edit", "move", object_id, "--db", str(db), "--x", str(x),
                 "--y", str(y), "--area", area],
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            )  # fmt: skip
            _, status, usage = os.wait4(proc.pid, 0)
            proc.returncode = os.waitstatus_to_exitcode(status)
            out["status"] = f"exit {proc.returncode}"
            out["cpu"] = usage.ru_utime + usage.ru_stime
            if proc.returncode != 0 and proc.stderr is not None:
                out["status"] += ": " + proc.stderr.read().strip()[-200:]
        else:
            with httpx.Client(base_url=url, timeout=WAIT) as http:
                if scenario == "move":
                    r = http.patch(f"/api/objects/{object_id}",
                                   json={"x": x, "y": y, "area": area})  # fmt: skip
                elif scenario == "undo":
                    r = http.post("/api/undo", json={})
                else:
                    r = http.post(f"/api/objects/{object_id}/owner", json={"owner": owner})
                out["status"] = str(r.status_code)
    except httpx.HTTPError as exc:
        out["status"] = type(exc).__name__
    out["took"] = time.monotonic() - start


def last_seq(db: Path) -> int:
    raw = sqlite3.connect(f"{db.resolve().as_uri()}?mode=ro", uri=True)
    try:
        return int(raw.execute("SELECT MAX(seq) FROM events").fetchone()[0] or 0)
    finally:
        raw.close()


def served_state(url: str, db: Path) -> tuple[dict, bool]:
    """The served ownership once the log is still (requests whose clients gave up may still
    be committed), and whether the server says its state is provisional."""
    with httpx.Client(base_url=url, timeout=WAIT) as http:  # it may be catching up
        while True:
            before = last_seq(db)
            time.sleep(1.0)
            q = http.get("/api/question").json()
            own = http.get("/api/ownership").json()
            if last_seq(db) == before:
                return own, bool(q.get("rebuilding")) or bool(own.get("rebuilding"))


def replay_ownership(db: Path) -> dict:
    """The ownership a full replay of the log gives (no snapshot)."""
    store = Store.open(db, readonly=True)
    try:
        return ownership_json(store.learner(store.events()))
    finally:
        store.close()


def run(scenario: str, source: Path, args: argparse.Namespace) -> dict:
    scene = home(args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "home.sqlite"
        shutil.copyfile(source, db)
        port = free_port()
        url = f"http://127.0.0.1:{port}"
        actowl = str(Path(sys.executable).parent / "actowl")
        server = subprocess.Popen(
            [actowl, "serve", "--db", str(db), "--host", "127.0.0.1", "--port", str(port)],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            env={**os.environ, "ACTOWL_TOKEN": ""},
        )  # fmt: skip
        result: dict = {"scenario": scenario}
        try:
            deadline = time.monotonic() + WAIT
            while True:
                try:
                    if httpx.get(url + "/api/ownership", timeout=2).status_code == 200:
                        break
                except httpx.HTTPError:
                    pass
                if time.monotonic() > deadline or server.poll() is not None:
                    sys.exit("edit_under_load: the server did not start")
                time.sleep(0.2)
            tally = Tally()
            cpu0 = cpu_seconds(server.pid)
            started = time.monotonic()
            stop = started + args.seconds
            threads = [
                threading.Thread(target=client, args=(url, scene, stop, j, tally), daemon=True)
                for j in range(args.clients)
            ]
            for t in threads:
                t.start()
            time.sleep(args.edit_at)
            edit: dict = {}
            editor = threading.Thread(target=issue_edit, args=(scenario, url, db, scene, edit),
                                      daemon=True)  # fmt: skip
            editor.start()
            for t in threads:
                t.join(args.seconds + 2 * TIMEOUT)
            result["cpu"] = cpu_seconds(server.pid) - cpu0
            editor.join(WAIT)
            stopped = time.monotonic()
            deadline = stopped + WAIT
            own, rebuilding = served_state(url, db)
            while rebuilding and time.monotonic() < deadline:
                time.sleep(0.5)
                own, rebuilding = served_state(url, db)
            result["settled"] = time.monotonic() - stopped
            result["still_rebuilding"] = rebuilding
            result["edit"] = edit
            result["tally"] = tally
        finally:
            server.send_signal(signal.SIGTERM)
            try:
                server.wait(timeout=30)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait()
        raw = sqlite3.connect(db)
        keys = {str(k) for (k,) in raw.execute("SELECT key FROM idempotency").fetchall()}
        datas = [
            json.loads(d) for (d,) in raw.execute("SELECT data FROM events WHERE kind = 'answer'")
        ]
        raw.close()
        result["queued"] = sum(1 for d in datas if d.get("queued"))
        edit = result["edit"]
        row = raw_events(db, "SELECT time FROM events WHERE kind != 'answer' ORDER BY seq DESC")
        edit["committed"] = (
            (parse_time(row[0][0]) - edit["issued"]).total_seconds() if row else None
        )
        result["stored"] = len([k for k in keys if k.startswith("c")])
        result["lost"] = len([k for k in set(tally.acknowledged) if k not in keys])
        replayed = replay_ownership(db)
        result["equal"] = replayed["objects"] == own["objects"]
        if not result["equal"]:  # kept for a look: the log and what was served
            keep = args.cache / f"differs-{scenario}-{os.getpid()}"
            keep.mkdir(parents=True, exist_ok=True)
            for suffix in ("", "-wal"):
                if Path(f"{db}{suffix}").is_file():
                    shutil.copyfile(f"{db}{suffix}", keep / f"home.sqlite{suffix}")
            (keep / "served.json").write_text(json.dumps(own))
            result["kept"] = str(keep)
    return result


def report(r: dict) -> None:
    tally, edit = r["tally"], r["edit"]
    lat = np.array(tally.latencies) if tally.latencies else np.zeros(1)
    others = {s: n for s, n in sorted(tally.statuses.items()) if s not in ("200", "timeout")}
    cpu = f", {edit['cpu']:.1f} CPU-s" if "cpu" in edit else ""
    committed = edit.get("committed")
    when = "" if committed is None else f", committed after {committed:.2f} s"
    print(f"{r['scenario']}: edit took {edit.get('took', float('nan')):.2f} s{when} "
          f"({edit.get('status', '?')}{cpu}); answers acked {len(set(tally.acknowledged))}, "
          f"stored {r['stored']}, lost {r['lost']}; timeouts {tally.statuses['timeout']}; "
          f"other statuses {json.dumps(others)}; answer latency p50 "
          f"{np.percentile(lat, 50):.3f} s, p99 {np.percentile(lat, 99):.3f} s, max "
          f"{lat.max():.2f} s, over 1 s {int((lat > 1.0).sum())}; replies marked rebuilding "
          f"{tally.rebuilding}, answers queued behind a rebuild {r['queued']}; serve CPU "
          f"{r['cpu']:.1f} s; settled {r['settled']:.1f} s after the clients"
          f"{' (STILL REBUILDING)' if r['still_rebuilding'] else ''}; equals a replay: "
          f"{'yes' if r['equal'] else 'NO (kept in ' + r['kept'] + ')'}", flush=True)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", choices=SCENARIOS, action="append")
    parser.add_argument("--clients", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--edit-at", type=float, default=5.0)
    parser.add_argument("--answers", type=int, default=400)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--preset", choices=sorted(PRESETS), default="recommended")
    parser.add_argument(
        "--cache", type=Path, default=Path(tempfile.gettempdir()) / "actowl-edit-under-load"
    )
    args = parser.parse_args()
    if not (1 <= args.clients <= 50 and 1 <= args.seconds <= 120):
        parser.error("--clients in 1..50, --seconds in 1..120")
    if not 0 <= args.edit_at < args.seconds or not 1 <= args.answers <= 2000:
        parser.error("--edit-at in [0, --seconds), --answers in 1..2000")
    source = cached_store(args.cache, args.preset, args.answers, args.seed)
    print(f"{args.clients} clients answering in a loop for {args.seconds:g} s, the edit at "
          f"{args.edit_at:g} s; {args.answers} answers in the log, preset {args.preset}, "
          f"client timeout {TIMEOUT:g} s, loopback; load average "
          f"{open('/proc/loadavg').read().strip()}", flush=True)  # fmt: skip
    for scenario in args.scenario or SCENARIOS:
        report(run(scenario, source, args))
    print(f"load average at the end: {open('/proc/loadavg').read().strip()}")


if __name__ == "__main__":
    main()

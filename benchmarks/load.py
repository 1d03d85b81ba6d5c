"""Load on ``actowl serve``: N concurrent clients for T seconds against a 60-object home.

Starts the server itself on 127.0.0.1 (a free port, a fresh store of a generated household
with 60 objects and 4 owners, the offline rules backend, the learner settings of
``--preset``: by default ``recommended``, what ``actowl serve`` gives a new store), runs ``--clients`` threads for
``--seconds``, then stops the server with SIGTERM. Each client repeats one request chosen at
random, then waits ``--think`` seconds on average (uniform in [0, 2 × think]; 0: no wait):

* 40 % ``GET /api/ownership``, 20 % ``GET /api/question``, 10 % ``GET /api/answers``,
  10 % ``POST /api/resolve``, 20 % ``POST /api/answer`` (a structured answer about a random
  object, with a fresh ``Idempotency-Key``; on a timeout or a connection error the client
  retries once with the same key, as a robot would).

Every request has a 10 s client timeout. Printed: requests, status counts, timeouts, p50 and
p99 latency, answers acknowledged (a 200 reply), and from the store file afterwards: answers
lost (acknowledged but not in the log) and duplicated (one key stored more than once, or
answer events without a key), how many model updates the stored answers took (answers
committed together as one batch share one), and how long the server took to stop.

    python benchmarks/load.py                        # 50 clients, 60 s, think 1 s
    python benchmarks/load.py --clients 50 --seconds 60 --think 0
    python benchmarks/load.py --preset paper

Loopback only; bounded: at most 200 clients and 600 s.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path

import httpx
import numpy as np

from actowl.app.store import Store, StoreConfig
from actowl.engine.settings import PRESETS
from actowl.scenes.generate import generate_scene
from actowl.scenes.scene import scene_from_data

TIMEOUT = 10.0
MIX = (("ownership", 0.4), ("question", 0.2), ("answers", 0.1), ("resolve", 0.1),
       ("answer", 0.2))  # fmt: skip


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Tally:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.statuses: Counter[str] = Counter()
        self.latencies: list[float] = []
        self.by_kind: dict[str, list[float]] = {}
        self.acknowledged: list[str] = []
        self.timeouts = 0

    def note(self, status: str, seconds: float, kind: str) -> None:
        with self.lock:
            self.statuses[status] += 1
            self.latencies.append(seconds)
            self.by_kind.setdefault(kind, []).append(seconds)
            if status == "timeout":
                self.timeouts += 1


def client(url: str, scene, stop: float, think: float, seed: int, tally: Tally) -> None:
    rng = random.Random(seed)
    kinds, weights = zip(*MIX, strict=True)
    ids, owners = scene.object_ids, list(scene.owners)
    with httpx.Client(base_url=url, timeout=TIMEOUT) as http:
        n = 0
        while time.monotonic() < stop:
            kind = rng.choices(kinds, weights)[0]
            n += 1
            if kind == "answer":
                key = f"c{seed}-{n}"
                body = {"object": rng.choice(ids), "answer": rng.choice(owners)}
                for _attempt in range(2):
                    status = request(http, "POST", "/api/answer", body, {"Idempotency-Key": key},
                                     tally)  # fmt: skip
                    if status == "200":
                        with tally.lock:
                            tally.acknowledged.append(key)
                    if status not in ("timeout", "error"):
                        break
            elif kind == "resolve":
                body = {"text": "bring me my cup", "speaker": rng.choice(owners)}
                request(http, "POST", "/api/resolve", body, {}, tally)
            else:
                request(http, "GET", f"/api/{kind}", None, {}, tally)
            if think > 0:
                time.sleep(rng.uniform(0, 2 * think))


def request(http: httpx.Client, method: str, path: str, body, headers, tally: Tally) -> str:
    start = time.monotonic()
    try:
        r = http.request(method, path, json=body, headers=headers)
        status = str(r.status_code)
    except httpx.TimeoutException:
        status = "timeout"
    except httpx.HTTPError:
        status = "error"
    tally.note(status, time.monotonic() - start, f"{method} {path}")
    return status


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=50)
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--think", type=float, default=1.0, help="Mean wait between requests.")
    parser.add_argument("--objects", type=int, default=60)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--preset",
        choices=sorted(PRESETS),
        default="recommended",
        help="The store's learner settings (default: serve's for a new store).",
    )
    args = parser.parse_args()
    if not (1 <= args.clients <= 200 and 1 <= args.seconds <= 600 and 0 <= args.think <= 60):
        parser.error("--clients in 1..200, --seconds in 1..600, --think in 0..60")
    scene = scene_from_data(
        generate_scene("household", owners=4, objects=args.objects, seed=args.seed)
    )
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "home.sqlite"
        config = StoreConfig(settings=PRESETS[args.preset])
        Store.create(db, scene, config, seed=args.seed).close()
        port = free_port()
        url = f"http://127.0.0.1:{port}"
        actowl = str(Path(sys.executable).parent / "actowl")
        server = subprocess.Popen(
            [actowl, "serve", "--db", str(db), "--host", "127.0.0.1", "--port", str(port)],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
            env={**os.environ, "ACTOWL_TOKEN": ""},
        )  # fmt: skip
        try:
            deadline = time.monotonic() + 60
            while True:
                try:
                    if httpx.get(url + "/api/ownership", timeout=2).status_code == 200:
                        break
                except httpx.HTTPError:
                    pass
                if time.monotonic() > deadline or server.poll() is not None:
                    sys.exit("load: the server did not start")
                time.sleep(0.2)
            tally = Tally()
            stop = time.monotonic() + args.seconds
            threads = [
                threading.Thread(target=client, args=(url, scene, stop, args.think, j, tally),
                                 daemon=True)
                for j in range(args.clients)
            ]  # fmt: skip
            started = time.monotonic()
            for t in threads:
                t.start()
            for t in threads:
                t.join(args.seconds + 4 * TIMEOUT)
            elapsed = time.monotonic() - started
        finally:
            t0 = time.monotonic()
            server.send_signal(signal.SIGTERM)
            try:
                server.wait(timeout=30)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait()
            stop_seconds = time.monotonic() - t0
        raw = sqlite3.connect(db)
        keys = dict(raw.execute("SELECT key, seq FROM idempotency").fetchall())
        answer_rows = raw.execute("SELECT seq, data FROM events WHERE kind = 'answer'").fetchall()
        answer_seqs = [s for s, _ in answer_rows]
        updates = len({json.loads(d).get("batch", s) for s, d in answer_rows})
        raw.close()
    lat = np.array(tally.latencies) if tally.latencies else np.zeros(1)
    acknowledged = set(tally.acknowledged)
    lost = len([k for k in acknowledged if k not in keys])
    duplicated = len(answer_seqs) - len(set(keys.values()))
    five = sum(n for s, n in tally.statuses.items() if s.startswith("5"))
    print(f"{args.clients} clients, {args.seconds:g} s, think {args.think:g} s, "
          f"{args.objects}-object home, preset {args.preset}, client timeout {TIMEOUT:g} s, loopback")  # fmt: skip
    print(f"requests: {len(tally.latencies)} in {elapsed:.1f} s "
          f"({len(tally.latencies) / elapsed:.1f}/s)")  # fmt: skip
    print("status counts: " + json.dumps(dict(sorted(tally.statuses.items()))))
    print(f"timeouts: {tally.timeouts}; 5xx: {five}")
    print(f"latency p50 {np.percentile(lat, 50):.3f} s, p99 {np.percentile(lat, 99):.3f} s, "
          f"max {lat.max():.3f} s")  # fmt: skip
    for kind, values in sorted(tally.by_kind.items()):
        v = np.array(values)
        print(f"  {kind:<22} n {len(v):>5}  p50 {np.percentile(v, 50):.3f} s  "
              f"p99 {np.percentile(v, 99):.3f} s")  # fmt: skip
    print(f"answers acknowledged: {len(acknowledged)}; stored: {len(answer_seqs)}; "
          f"lost: {lost}; duplicated: {duplicated}")  # fmt: skip
    print(f"answers stored in {updates} model updates (answers arriving together are one batch)")
    print(f"server stopped {stop_seconds:.2f} s after SIGTERM; load average at the end "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")  # fmt: skip


if __name__ == "__main__":
    main()

"""Start-up cost of the command line and the library, and which heavy packages each path loads.

Every command runs in a fresh process ``--repeat`` times; the script prints the median wall
time and the median CPU time (user + system of the child, which a busy machine inflates less
than the wall time), and the heavy packages each path imported.

    python benchmarks/bench_startup.py [--repeat 9]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time

HEAVY = ("numpy", "scipy", "sklearn", "matplotlib", "pydantic", "fastapi", "openai", "joblib")

CASES = {
    "import actowl": [sys.executable, "-c", "import actowl"],
    "actowl --help": [sys.executable, "-m", "actowl.cli", "--help"],
    "actowl simulate --help": [sys.executable, "-m", "actowl.cli", "simulate", "--help"],
}

#: Which heavy packages a path loads: each snippet prints the top-level packages it imported.
PROBES = {
    "import actowl": "import actowl",
    "CLI (--help)": "import actowl.cli.main",
    "simulate (library)": "import actowl.experiments.simulation",
    "learner": "import actowl.engine.learner",
}


def run_once(cmd: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of one run of ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def loaded(snippet: str) -> list[str]:
    code = (
        f"{snippet}\nimport sys, json\n"
        f"print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r}))))"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    return list(json.loads(out.stdout))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args()
    env_note = f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}"
    print(f"# start-up, median of {args.repeat} runs ({env_note})")
    print(f"{'command':28s} {'wall s':>8s} {'CPU s':>8s}")
    for name, cmd in CASES.items():
        runs = [run_once(cmd) for _ in range(args.repeat)]
        wall = statistics.median(w for w, _ in runs)
        cpu = statistics.median(c for _, c in runs)
        print(f"{name:28s} {wall:8.3f} {cpu:8.3f}")
    print("\n# heavy packages loaded")
    for name, snippet in PROBES.items():
        print(f"{name:28s} {', '.join(loaded(snippet)) or '-'}")


if __name__ == "__main__":
    main()

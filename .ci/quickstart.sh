#!/usr/bin/env bash
# The README's Quick start, every line run as written, one after the other (CI runs this from
# .ci/run on a fresh clone, after the README's setup line). The lines are read from README.md
# itself, so the Quick start cannot drift from what is tested. Two lines need a person or a
# client: `actowl ask` gets two answers on stdin ("it's mine", then "stop"), and `actowl serve`
# runs in the background until its page and API answer, then is stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${VIRTUAL_ENV:-}" && -f .venv/bin/activate ]]; then . .venv/bin/activate; fi

mapfile -t lines < <(python3 - <<'PY'
import re
text = open("README.md", encoding="utf-8").read()
block = re.search(r"^## Quick start\n.*?^```\n(.*?)^```", text, re.S | re.M)
if block is None:
    raise SystemExit("quickstart: README.md has no ## Quick start code block")
for line in block.group(1).splitlines():
    command = re.split(r"\s{2,}#", line)[0].strip()  # drop the aligned comments
    if command:
        print(command)
PY
)
[[ ${#lines[@]} -gt 0 ]] || { echo "quickstart: no commands found"; exit 1; }

wait_for_server() {  # $1: URL; up to 60 s
    python3 - "$1" <<'PY'
import sys, time, urllib.request
url = sys.argv[1]
for _ in range(120):
    try:
        with urllib.request.urlopen(url + "/", timeout=2) as page:
            body = page.read().decode("utf-8")
        with urllib.request.urlopen(url + "/api/question", timeout=5) as api:
            api.read()
        if 'id="question-text"' in body:
            sys.exit(0)
    except OSError:
        time.sleep(0.5)
sys.exit("quickstart: the server did not answer")
PY
}

for command in "${lines[@]}"; do
    echo "== quickstart: $command"
    case "$command" in
        "actowl serve "*)
            eval "exec $command" &  # exec: the job is the server itself, so kill stops it
            server=$!
            trap 'kill "$server" 2>/dev/null || true' EXIT
            wait_for_server "http://127.0.0.1:8000"
            kill "$server"
            wait "$server" 2>/dev/null || true
            trap - EXIT
            ;;
        "actowl ask "*)
            printf "it's mine\nstop\n" | eval "$command"
            ;;
        "actowl resolve "*)  # exit 1: no object chosen, a clarification instead (documented)
            status=0
            eval "$command" </dev/null || status=$?
            [[ $status -le 1 ]] || exit "$status"
            ;;
        *)
            eval "$command" </dev/null
            ;;
    esac
done
echo "== quickstart: all ${#lines[@]} commands ran"

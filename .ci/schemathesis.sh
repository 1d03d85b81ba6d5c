#!/usr/bin/env bash
# Schemathesis against `actowl serve` on 127.0.0.1: every operation of /openapi.json, with a
# bounded number of examples and a fixed seed; any failure (a 5xx, an undeclared status, a
# reply that breaks the schema, valid data refused, invalid data accepted) fails CI.
# Runs inside the venv of .ci/run; stops the server it started, whatever happens.
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(mktemp -d)
port=$(python -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
actowl serve --db "$work/h.sqlite" --scene example-small-house --host 127.0.0.1 --port "$port" \
    >"$work/serve.log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true; wait "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 1 150); do
    if python -c "import httpx, sys; httpx.get('http://127.0.0.1:$port/openapi.json', timeout=1)" 2>/dev/null; then
        break
    fi
    kill -0 "$server" 2>/dev/null || { cat "$work/serve.log"; exit 1; }
    sleep 0.2
done
cd "$work"  # its cache goes with the temporary folder
timeout 240 schemathesis run "http://127.0.0.1:$port/openapi.json" \
    --max-examples "${ACTOWL_SCHEMATHESIS_EXAMPLES:-40}" --seed 1 --request-timeout 30 --workers 1

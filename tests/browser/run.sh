#!/usr/bin/env bash
# The training page's real-browser test: starts `fido serve` (the binary is $1, e.g.
# build/src/cli/fido) on a free port with a known token and a temporary model file, waits for it
# to answer, runs tests/browser/page.test.mjs in Debian's chromium, stops the server, and exits
# with the test's status. Run from anywhere; screenshots go to $FIDO_ARTIFACTS
# (default tests/browser/artifacts/).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ $# -lt 1 ]; then echo "usage: $0 path/to/fido" >&2; exit 2; fi
fido="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
[ -x "$fido" ] || { echo "run.sh: $1 is not an executable" >&2; exit 2; }

bash "$here/setup.sh"

tmp="$(mktemp -d)"
server_pid=""
cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT

token="browsertest$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')"
free_port() {
  node -e 'const s=require("net").createServer().listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})'
}

# A port found free can be taken before the server binds it: try a few.
for attempt in 1 2 3; do
  port="$(free_port)"
  "$fido" serve --robot sim --task drive --host 127.0.0.1 --port "$port" --token "$token" \
    --model "$tmp/drive.fido" --actions-per-reward 1 --mode train --seed 1 \
    >"$tmp/server.log" 2>&1 &
  server_pid=$!
  up=""
  for _ in $(seq 100); do
    if ! kill -0 "$server_pid" 2>/dev/null; then break; fi
    if FIDO_PROBE="http://127.0.0.1:$port/api/status" FIDO_TOKEN="$token" node -e '
        fetch(process.env.FIDO_PROBE, { headers: { Authorization: "Bearer " + process.env.FIDO_TOKEN } })
          .then((r) => process.exit(r.ok ? 0 : 1), () => process.exit(1))' 2>/dev/null; then
      up=1; break
    fi
    sleep 0.1
  done
  [ -n "$up" ] && break
  echo "run.sh: the server did not come up on port $port (attempt $attempt):" >&2
  cat "$tmp/server.log" >&2
  kill -KILL "$server_pid" 2>/dev/null || true
  server_pid=""
done
[ -n "$up" ] || exit 1

status=0
FIDO_URL="http://127.0.0.1:$port" FIDO_TOKEN="$token" FIDO_MODEL="$tmp/drive.fido" \
  FIDO_ARTIFACTS="${FIDO_ARTIFACTS:-$here/artifacts}" \
  node --test --test-reporter=spec "$here/page.test.mjs" || status=$?
if [ "$status" -ne 0 ]; then
  echo "run.sh: the browser test failed; the server's log:" >&2
  cat "$tmp/server.log" >&2
fi
exit "$status"

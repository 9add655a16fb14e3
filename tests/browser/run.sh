#!/usr/bin/env bash
# The training page's real-browser tests (the fido binary is $1, e.g. build/src/cli/fido), in
# Debian's chromium, each against `fido serve` on a free port with a known token and a temporary
# model file:
#   page.test.mjs   the simulator (--robot sim --task drive);
#   robot.test.mjs  a real robot over the robot protocol (docs/robot-protocol.md):
#                   examples/robots/line_robot.py, and tests/robots/bad_robot.py --mode silent
#                   --after 1 (it never answers an act) for the fault banner;
#   hardware.test.mjs  the paper's hardware tasks in the simulator: fetch (Thing Two's kiwi
#                   body, its ball, the unplug buttons), line-following (its draggable line),
#                   draw-square and ping-pong (Thing Three's arm, from above and the side);
#   tasks.test.mjs  the other hardware tasks, a server each: stay-still and drive-to-point
#                   (Thing One's differential drive), drive-straight, limping-line-following
#                   and limping-line-following-fresh (Thing Two, the limping ones with motor 2
#                   unplugged): the body drawn, what may be dragged, two rewards by hand.
#   live.test.mjs   the live pace (--pace live): examples/robots/line_robot.py keeps moving, a
#                   reward marks the actions it was credited to on the timeline, STOP.
# support.mjs holds what the suites share.
# All run, one after the other; the exit status is non-zero when any failed. Run from
# anywhere; screenshots go to $FIDO_ARTIFACTS (default tests/browser/artifacts/). `npm test --
# path/to/fido` in tests/browser runs this script (package.json).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [ $# -lt 1 ]; then echo "usage: $0 path/to/fido" >&2; exit 2; fi
fido="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
[ -x "$fido" ] || { echo "run.sh: $1 is not an executable" >&2; exit 2; }

bash "$here/setup.sh"

tmp="$(mktemp -d)"
pids=()
stop_server() {
  local pid="$1"
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
}
cleanup() {
  for pid in "${pids[@]}"; do stop_server "$pid"; done
  rm -rf "$tmp"
}
trap cleanup EXIT

token="browsertest$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')"
free_port() {
  node -e 'const s=require("net").createServer().listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})'
}

# start_server LOG ARGS...: `fido serve ARGS...` on a free port with the token; waits until it
# answers, and sets $port and $server_pid. A port found free can be taken before the server binds
# it: tries a few.
start_server() {
  local log="$1" attempt up=""
  shift
  for attempt in 1 2 3; do
    port="$(free_port)"
    "$fido" serve "$@" --host 127.0.0.1 --port "$port" --token "$token" >"$log" 2>&1 &
    server_pid=$!
    pids+=("$server_pid")
    for _ in $(seq 150); do
      if ! kill -0 "$server_pid" 2>/dev/null; then break; fi
      if FIDO_PROBE="http://127.0.0.1:$port/api/status" FIDO_TOKEN="$token" node -e '
          fetch(process.env.FIDO_PROBE, { headers: { Authorization: "Bearer " + process.env.FIDO_TOKEN } })
            .then((r) => process.exit(r.ok ? 0 : 1), () => process.exit(1))' 2>/dev/null; then
        up=1; break
      fi
      sleep 0.1
    done
    [ -n "$up" ] && return 0
    echo "run.sh: the server did not come up on port $port (attempt $attempt):" >&2
    cat "$log" >&2
    stop_server "$server_pid"
  done
  return 1
}

artifacts="${FIDO_ARTIFACTS:-$here/artifacts}"
status=0

# run_suite WHAT FILE LOG...: runs tests/browser/FILE in node (with the FIDO_* variables set before
# the call), and when it fails prints each server LOG and keeps the first failing status.
run_suite() {
  local what="$1" file="$2" rc=0
  shift 2
  FIDO_TOKEN="$token" FIDO_ARTIFACTS="$artifacts" \
    node --test --test-reporter=spec "$here/$file" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "run.sh: $what browser test failed; the servers' logs:" >&2
    for log in "$@"; do echo "--- $log" >&2; cat "$log" >&2; done
    [ "$status" -ne 0 ] || status="$rc"
  fi
}

# 1. The simulator.
start_server "$tmp/sim.log" --robot sim --task drive \
  --model "$tmp/drive.fido" --actions-per-reward 1 --mode train --seed 1 || exit 1
sim_pid="$server_pid"
FIDO_URL="http://127.0.0.1:$port" FIDO_MODEL="$tmp/drive.fido" \
  run_suite "the simulator's" page.test.mjs "$tmp/sim.log"
stop_server "$sim_pid"

# 2. A real robot over exec:, and one that stops answering (each command is run by /bin/sh -c).
repo="$(cd "$here/../.." && pwd)"
line_robot="$repo/examples/robots/line_robot.py"
bad_robot="$repo/tests/robots/bad_robot.py"
for f in "$line_robot" "$bad_robot"; do
  [ -f "$f" ] || { echo "run.sh: $f is missing" >&2; exit 2; }
done
start_server "$tmp/line.log" --robot "exec:python3 $(printf %q "$line_robot") --seed 1" \
  --robot-timeout 2000 --model "$tmp/line.fido" --actions-per-reward 1 --mode train --seed 1 || exit 1
line_port="$port"
line_pid="$server_pid"
start_server "$tmp/bad.log" --robot "exec:python3 $(printf %q "$bad_robot") --mode silent --after 1" \
  --robot-timeout 2000 --model "$tmp/bad.fido" --mode paused --seed 1 || exit 1
bad_port="$port"
bad_pid="$server_pid"
FIDO_URL="http://127.0.0.1:$line_port" FIDO_FAULT_URL="http://127.0.0.1:$bad_port" \
  run_suite "the real robot's" robot.test.mjs "$tmp/line.log" "$tmp/bad.log"
stop_server "$line_pid"
stop_server "$bad_pid"

# 2b. The live pace: the line robot keeps moving; rewards are credited late.
start_server "$tmp/live.log" --robot "exec:python3 $(printf %q "$line_robot") --seed 1" \
  --robot-timeout 2000 --model "$tmp/live.fido" --pace live --rate 10 --mode paused --seed 1 || exit 1
live_pid="$server_pid"
FIDO_URL="http://127.0.0.1:$port" run_suite "the live pace's" live.test.mjs "$tmp/live.log"
stop_server "$live_pid"

# 3. The hardware tasks: Thing Two fetching its ball and following its line, Thing Three's arm
#    drawing its square and playing ping-pong.
start_server "$tmp/fetch.log" --robot sim --task fetch \
  --model "$tmp/fetch.fido" --actions-per-reward 1 --mode paused --seed 1 || exit 1
fetch_port="$port"
fetch_pid="$server_pid"
start_server "$tmp/square.log" --robot sim --task draw-square \
  --model "$tmp/square.fido" --actions-per-reward 1 --mode paused --seed 1 || exit 1
square_port="$port"
square_pid="$server_pid"
start_server "$tmp/pong.log" --robot sim --task ping-pong \
  --model "$tmp/pong.fido" --mode paused --seed 1 || exit 1
pong_port="$port"
pong_pid="$server_pid"
start_server "$tmp/line-following.log" --robot sim --task line-following \
  --model "$tmp/line-following.fido" --mode paused --seed 1 || exit 1
line_following_port="$port"
line_following_pid="$server_pid"
FIDO_URL="http://127.0.0.1:$fetch_port" FIDO_SQUARE_URL="http://127.0.0.1:$square_port" \
  FIDO_PONG_URL="http://127.0.0.1:$pong_port" FIDO_LINE_URL="http://127.0.0.1:$line_following_port" \
  run_suite "the hardware tasks'" hardware.test.mjs "$tmp/fetch.log" "$tmp/square.log" \
  "$tmp/pong.log" "$tmp/line-following.log"
for pid in "$fetch_pid" "$square_pid" "$pong_pid" "$line_following_pid"; do stop_server "$pid"; done

# 4. The other hardware tasks, a server each: Thing One staying still and driving to its point,
#    Thing Two driving straight and following its line with a motor unplugged. The suite gets
#    their URLs as one JSON object, task name to URL. Each waits for a reward after the actions
#    its task asks: 4 in drive-to-point (docs/hardware-tasks.md), 1 in the others.
task_urls="" task_pids=() task_logs=()
for task in stay-still drive-to-point drive-straight limping-line-following limping-line-following-fresh; do
  start_server "$tmp/$task.log" --robot sim --task "$task" \
    --model "$tmp/$task.fido" --mode paused --seed 1 || exit 1
  task_urls+="${task_urls:+,}\"$task\":\"http://127.0.0.1:$port\""
  task_pids+=("$server_pid")
  task_logs+=("$tmp/$task.log")
done
FIDO_TASK_URLS="{$task_urls}" run_suite "the other hardware tasks'" tasks.test.mjs "${task_logs[@]}"
for pid in "${task_pids[@]}"; do stop_server "$pid"; done
exit "$status"

#!/usr/bin/env python3
"""A simulated line-following robot that speaks Fido's robot protocol (docs/robot-protocol.md).

    fido serve --robot exec:"python3 examples/robots/line_robot.py --self-reward"
    fido serve --robot exec:"python3 examples/robots/line_robot.py" --pace live --rate 10

It simulates 0.1 s per act, so at --rate 10 it moves in real time: at the live pace it keeps
driving while the person rewards late (docs/live-training.md); in lockstep it halts at each stop.

A differential-drive robot next to a straight line. Sensors: `offset`, the line's lateral distance
from the robot's centre (+1 = LINE_SCALE units to the robot's left, -1 = as far to its right) and
`heading`, the robot's angle to the line in radians (+ = turned left); both clamped to [-1, 1].
Actuators: `left` and `right` wheel speeds in [-1, 1], stop 0. A good policy brings |offset| from
0.8 to below 0.1 in about 8-12 steps. A trial ends when the line is lost (|offset| > 1) or after
--trial-steps steps; the robot is then put down at a new place (|offset| 0.3..0.9, |heading| < 0.2).

--self-reward: each sense carries "reward" for the step it answers, like a bumper on the robot:
-1 when the line was lost; 0.5..1 when |offset| shrank while driving forward (1 for a shrink of
0.1 or more); -0.5..-0.9 when |offset| grew (the more, the lower); 0 otherwise.
--log FILE appends one JSON line per event: {"event":"hello"}, {"event":"act","motors":[l,r]},
{"event":"stop","motors":[0,0],"why":"fido"|"watchdog"|"eof"}.
"""
import argparse, json, math, os, random, select, sys, time


# ---- The protocol core: hello, first sense, then one sense per act; stop needs no answer. ----
def serve(robot, messages):
    send(robot.hello())
    send({"sense": robot.sense()})
    for msg in messages:                         # one JSON object per line from Fido
        act = msg.get("act")
        if isinstance(act, list) and len(act) == 2 and all(type(v) in (int, float) for v in act):
            reward = robot.act(act)              # drive the wheels for one step
            answer = {"sense": robot.sense()}    # ...and answer with exactly one sense
            if reward is not None:
                answer["reward"] = reward
            send(answer)
        elif msg.get("stop") is True:
            robot.stop("fido")                   # output the stop values; no answer
        else:
            print(f"line_robot: ignoring {json.dumps(msg)[:80]}", file=sys.stderr)
    robot.stop("eof")                            # stdin closed: Fido has gone


def send(obj):
    sys.stdout.write(json.dumps(obj, separators=(",", ":")) + "\n")
    sys.stdout.flush()


def messages(robot, watchdog_s):
    """Yield Fido's messages from stdin; stop the wheels when no line arrives for watchdog_s."""
    buf, last_line = b"", time.monotonic()
    while True:
        wait = last_line + watchdog_s - time.monotonic()
        if wait <= 0 or not select.select([0], [], [], wait)[0]:
            robot.stop("watchdog")               # the dead-man switch
            last_line = time.monotonic()
            continue
        chunk = os.read(0, 65536)
        if not chunk:
            return                               # EOF
        *lines, buf = (buf + chunk).split(b"\n")
        for line in lines:
            last_line = time.monotonic()
            try:
                msg = json.loads(line)           # a trailing \r is JSON whitespace
            except ValueError:
                msg = None
            if isinstance(msg, dict):
                yield msg
            elif line.strip():
                print(f"line_robot: not a JSON object: {line[:80]!r}", file=sys.stderr)


# ---- The simulated robot. ----
DT = 0.1          # seconds per step
SPEED = 1.5       # forward speed v = (l + r) / 2 * SPEED, units per second
TURN = 3.0        # turn rate w = (r - l) * TURN, radians per second
LINE_SCALE = 0.5  # offset 1.0 = the line 0.5 units to the left of the robot's centre


def clamp(x, lo=-1.0, hi=1.0):
    return max(lo, min(hi, x))


class LineRobot:
    def __init__(self, seed, trial_steps, watchdog_ms, self_reward, log):
        self.rng, self.trial_steps, self.watchdog_ms = random.Random(seed), trial_steps, watchdog_ms
        self.self_reward, self.log_file, self.stopped = self_reward, log, True
        self.place()

    def hello(self):
        self.log(event="hello")
        wheel = {"min": -1, "max": 1, "stop": 0}
        return {"fido": 1, "name": "line-robot", "watchdog_ms": self.watchdog_ms,
                "sensors": [{"name": "offset", "min": -1, "max": 1},
                            {"name": "heading", "min": -1, "max": 1}],
                "actuators": [{"name": "left", **wheel}, {"name": "right", **wheel}]}

    def place(self):
        """Start a new trial: put the robot down near the line."""
        self.y = self.rng.choice((-1, 1)) * self.rng.uniform(0.3, 0.9) * LINE_SCALE
        self.heading, self.steps = self.rng.uniform(-0.2, 0.2), 0

    def offset(self):
        return -self.y / LINE_SCALE              # the robot is at y; the line is at y = 0

    def sense(self):
        return [round(clamp(self.offset()), 5), round(clamp(self.heading), 5)]

    def act(self, values):
        left, right = (clamp(float(v)) for v in values)
        self.stopped = False
        self.log(event="act", motors=[left, right])
        before = abs(self.offset())
        v, w = (left + right) / 2 * SPEED, (right - left) * TURN
        self.heading = math.remainder(self.heading + w * DT, 2 * math.pi)
        self.y += v * math.sin(self.heading) * DT
        self.steps += 1
        after = abs(self.offset())
        lost = after > 1
        if lost or self.steps >= self.trial_steps:
            self.place()
        if not self.self_reward:
            return None
        size = min(1.0, abs(after - before) / 0.1)   # how much |offset| changed, 0..1
        if lost:
            return -1.0
        if after < before and v > 0:
            return round(0.5 + 0.5 * size, 3)
        return round(-0.5 - 0.4 * size, 3) if after > before else 0.0

    def stop(self, why):
        if why == "watchdog" and self.stopped:
            return                               # already standing still
        self.stopped = True
        self.log(event="stop", motors=[0, 0], why=why)

    def log(self, **event):
        if self.log_file:
            self.log_file.write(json.dumps(event) + "\n")
            self.log_file.flush()


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--seed", type=int, default=1, help="seed for the start placements")
    p.add_argument("--trial-steps", type=int, default=60, help="steps before a new placement")
    p.add_argument("--watchdog-ms", type=int, default=1000, help="stop after this much silence")
    p.add_argument("--self-reward", action="store_true", help="send a reward with each sense")
    p.add_argument("--log", metavar="FILE", help="append one JSON line per event to FILE")
    a = p.parse_args()
    robot = LineRobot(a.seed, a.trial_steps, a.watchdog_ms, a.self_reward,
                      open(a.log, "a") if a.log else None)
    try:
        serve(robot, messages(robot, a.watchdog_ms / 1000))
    except BrokenPipeError:                      # Fido closed our stdout
        robot.stop("eof")
        sys.stdout = None                        # nothing left to flush at exit


if __name__ == "__main__":
    main()

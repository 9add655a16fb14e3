#!/usr/bin/env python3
"""End to end: `fido serve --robot exec:"python3 examples/robots/line_robot.py"` trained by a person
through the HTTP API, as the page does it.

    python3 tests/robots/train_line_robot.py build/src/cli/fido [--seeds 1,...,16] [--rewards 100]

For each seed it starts fido serve (the kernel learner, a new model) with the example robot, and a
"person" (this script) watches /api/status and rewards each action as it is taken, from what the
page shows: steering towards the line while driving forward (person_reward). Then it switches to
run mode and measures the trained greedy policy over 400 steps, beside the untrained greedy policy
of a new model on the same robot: the mean reward the person would have given, and the share of
steps that end with the line under the robot (|offset| < 0.25).

It passes when on every seed the trained policy's mean reward beats the untrained one's by MARGIN
and the model was saved at exit, and on at least --min-on-line of the seeds the trained robot has
the line under it in ON_LINE_SHARE of its steps. Exit 0 on success, 1 on a failed check.

Measured over seeds 1-24 with the kernel learner's default exploration weight of 1.5: every seed
gains at least 0.6 in mean reward. With the local scale searched (the default; "Choices" in
docs/algorithm.md), 9 of the 24 keep the line under the robot in 60 % of the steps (7 of seeds
1-16, 1 of seeds 1-8); with it fixed at 1, 11 of 24 (5 of seeds 1-8). Seeds 1-8 alone are too few
to tell the two apart, so the default runs seeds 1-16 (about 75 s) and asks for 4 of them.
"""
import argparse, json, math, os, subprocess, sys, tempfile, time, urllib.request, urllib.error

HERE = os.path.dirname(os.path.abspath(__file__))
ROBOT = os.path.join(HERE, "..", "..", "examples", "robots", "line_robot.py")
# More `fido serve` options, e.g. FIDO_SERVE_EXTRA="--learner fido".
EXTRA = os.environ.get("FIDO_SERVE_EXTRA", "").split()
TOKEN = "trainlinerobot0123456789"
ON_LINE = 0.25     # |offset| below this: the line is under the robot
MARGIN = 0.5       # the trained greedy policy's mean reward - the untrained one's, at least
ON_LINE_SHARE = 0.6  # and the share of its steps with the line under the robot, at least


class Server:
    def __init__(self, fido, seed, model, extra=()):
        self.log = tempfile.TemporaryFile()
        robot = f"exec:python3 {ROBOT} --seed {seed} --trial-steps 40"
        self.proc = subprocess.Popen(
            [fido, "serve", "--robot", robot, "--port", "0", "--no-qr", "--token", TOKEN,
             "--rate", "200", "--seed", str(seed), "--model", model, "--autosave", "0", *extra, *EXTRA],
            stdout=subprocess.PIPE, stderr=self.log, text=True)
        line = ""
        deadline = time.monotonic() + 20
        while "token=" not in line:
            line = self.proc.stdout.readline()
            if not line or time.monotonic() > deadline:
                self.log.seek(0)
                raise RuntimeError("fido serve did not start: " + self.log.read().decode()[-2000:])
        self.base = line.split("fido serve: ")[1].split("/?")[0]

    def call(self, path, body=None):
        req = urllib.request.Request(self.base + path, method="POST" if body is not None else "GET",
                                     data=json.dumps(body).encode() if body is not None else None,
                                     headers={"Authorization": "Bearer " + TOKEN})
        try:
            with urllib.request.urlopen(req, timeout=10) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read() or b"{}")

    def status(self):
        return self.call("/api/status")[1]

    def close(self):
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()


def offset(status):
    return status["sensors"][0]["value"]


def person_reward(status):
    """What a person watching gives: steering towards the line (the heading it has now against
    one that closes on it without overshooting) while driving forward. From what the page shows:
    the sensors, and the action just taken."""
    offset, heading = (x["value"] for x in status["sensors"])
    left, right = status["action"]                  # what it just did (the motors now rest)
    wanted = max(-0.6, min(0.6, 1.5 * offset))      # turn left when the line is to the left
    steering = 1.0 - 2.0 * abs(heading - wanted)
    forward = (left + right) / 2
    return max(-1.0, min(1.0, 0.5 * steering + 0.5 * forward))


def train(server, rewards):
    """Rewards each action as it is taken."""
    given, seen = 0, -1
    before = server.status()["sensors"][0]["value"]
    while given < rewards:
        s = server.status()
        if s["fault"]:
            raise RuntimeError("robot fault while training: " + s["fault"])
        if not s["waiting_for_reward"] or s["actions"] == seen:
            time.sleep(0.002)
            continue
        seen = s["actions"]
        code, body = server.call("/api/reward", {"reward": person_reward(s)})
        if code != 200:
            raise RuntimeError(f"reward refused: {code} {body}")
        before = s["sensors"][0]["value"]
        given += 1


def greedy_run(server, steps):
    """Runs the greedy policy for `steps` actions. Returns the mean reward the person would have
    given for them, and the share of them that ended with the line under the robot."""
    server.call("/api/mode", {"mode": "run"})
    start = server.status()["actions"]
    samples, on, reward, last = 0, 0, 0.0, None
    while True:
        s = server.status()
        if s["fault"]:
            raise RuntimeError("robot fault while running: " + s["fault"])
        if s["actions"] - start >= steps:
            break
        # Only actions taken in run mode: a fresh session's first status has none yet (an empty
        # "action"), and the one before `start` was chosen in the previous mode.
        if s["actions"] != last and s["actions"] > start:
            last = s["actions"]
            samples += 1
            on += abs(s["sensors"][0]["value"]) < ON_LINE
            reward += person_reward(s)
        time.sleep(0.004)
    server.call("/api/stop", {})
    return reward / max(samples, 1), on / max(samples, 1)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("fido")
    p.add_argument("--seeds", default=",".join(str(k) for k in range(1, 17)))
    p.add_argument("--min-on-line", type=int, default=4, help="seeds that must follow the line")
    p.add_argument("--rewards", type=int, default=100)
    p.add_argument("--run-steps", type=int, default=400)
    a = p.parse_args()
    failed, following = False, 0
    with tempfile.TemporaryDirectory() as tmp:
        for seed in (int(x) for x in a.seeds.split(",")):
            untrained = Server(a.fido, seed, os.path.join(tmp, f"fresh{seed}.fido"))
            try:
                before, on_before = greedy_run(untrained, a.run_steps)
            finally:
                untrained.close()
            model = os.path.join(tmp, f"line{seed}.fido")
            server = Server(a.fido, seed, model)
            try:
                t0 = time.monotonic()
                train(server, a.rewards)
                seconds = time.monotonic() - t0
                after, on_after = greedy_run(server, a.run_steps)
                rewards = server.status()["rewards"]
            finally:
                server.close()
            ok = after >= before + MARGIN and rewards >= a.rewards
            failed |= not ok
            following += on_after >= ON_LINE_SHARE
            print(f"seed {seed}: mean reward of the greedy policy {before:.2f} untrained, "
                  f"{after:.2f} after {rewards} rewards ({seconds:.1f} s of training); on the line "
                  f"{on_before:.2f} -> {on_after:.2f} of its steps {'ok' if ok else 'FAILED'}",
                  flush=True)
            if not os.path.exists(model):
                print(f"seed {seed}: the model was not saved at exit: FAILED")
                failed = True
    print(f"{following} of the seeds follow the line in {ON_LINE_SHARE:.0%} of their steps "
          f"(at least {a.min_on_line} must)")
    return 1 if failed or following < a.min_on_line else 0


if __name__ == "__main__":
    sys.exit(main())

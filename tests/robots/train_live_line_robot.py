#!/usr/bin/env python3
"""End to end at the live pace: `fido serve --pace live --rate 10` drives
examples/robots/line_robot.py without stopping, and a simulated person rewards it over the HTTP
API the way people do: late and now and then.

    python3 tests/robots/train_live_line_robot.py build/src/cli/fido [--seeds 1,2,3,4] [--seconds 25]

The person watches /api/status (every 20 ms, as the page's events would show it) and keeps what it
saw. Every 1 s +- 0.3 s (uniform) it rates what it saw d seconds before, d uniform in [0.3, 0.9]
(TAMER's human delays), with the lockstep test's person_reward (train_line_robot.py), and posts
that reward. Fido credits it over --credit-window (the default 0.2-1.0 s). The seeds train at
once, a server each, for --seconds of wall time.

Then each trained model, and a new one for the baseline, runs greedily (`--mode run`, lockstep at
200 Hz, so that it is quick) for --run-steps actions; the score is the mean reward the person would
have given. It passes when the trained policy's score beats the untrained one's by at least
MEAN_GAIN on average over the seeds, and every trained server kept moving (at least 80 % of the actions
--rate asks for) and saved its model at exit. Exit 0 on success, 1 on a failed check.

It does not assert that the robot follows the line, because it does not: measured at commit
c97cd2f (kernel learner, seeds 1-4, 25 s, ~23 rewards each), the greedy mean person reward went
from -0.49/-0.45/-0.46/-0.43 untrained to -0.38/0.35/0.23/-0.11 trained, but the share of steps on
the line from 0.18/0.28/0.25/0.26 to 0.00/0.07/0.22/0.02: live credit teaches driving forward, not
steering. The offline replay (sim_live_line_robot.py, 16 seeds) agrees, with every exploration
mode tried (docs/live-training.md, "Coherent exploration"). Both shares are printed, with their
means, so that a change that makes it follow the line shows here.
"""
import argparse, os, random, subprocess, sys, tempfile, threading, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from train_line_robot import ROBOT, TOKEN, person_reward  # noqa: E402
import train_line_robot as lockstep  # noqa: E402

# The bar, from measurement (commit a6224c5, kernel learner, 25 s): the gain (trained score -
# untrained score) of one seed is 0.45 on average with a spread of about 0.34 (the offline replay,
# sim_live_line_robot.py, seeds 1-32: 23 of 32 gain >= 0.2); the mean gain of 4 seeds was 0.19-0.72
# over its 8 groups of 4, and 0.48 and 0.38 in two runs of this test. The earlier bar, a gain >= 0.2
# on 3 of 4 seeds, fails about one run in three at that rate (2 of 4 in one of those runs). The mean
# of 4 seeds falls below 0.1 about one run in 50; an untrained policy's gain is 0.
MEAN_GAIN = 0.1
MARGIN = 0.2     # reported: the seeds whose gain is at least this
RATE = 10.0      # Hz: the robot's step (line_robot.py simulates 0.1 s per step)


class LiveServer(lockstep.Server):
    """fido serve --pace live at RATE Hz, otherwise as the lockstep test's server."""

    def __init__(self, fido, seed, model):
        self.log = tempfile.TemporaryFile()
        robot = f"exec:python3 {ROBOT} --seed {seed} --trial-steps 40"
        self.proc = subprocess.Popen(
            [fido, "serve", "--robot", robot, "--port", "0", "--no-qr", "--token", TOKEN,
             "--pace", "live", "--rate", str(RATE), "--seed", str(seed), "--model", model,
             "--autosave", "0", "--mode", "paused"],
            stdout=subprocess.PIPE, stderr=self.log, text=True)
        line = ""
        deadline = time.monotonic() + 20
        while "token=" not in line:
            line = self.proc.stdout.readline()
            if not line or time.monotonic() > deadline:
                self.log.seek(0)
                raise RuntimeError("fido serve did not start: " + self.log.read().decode()[-2000:])
        self.base = line.split("fido serve: ")[1].split("/?")[0]


def live_person(server, seconds, rng, out):
    """Watches and rewards late for `seconds`; puts (rewards posted, steps credited, actions taken,
    status at the end) in `out`."""
    seen = []  # (time, status)
    start = time.monotonic()
    code, st = server.call("/api/mode", {"mode": "train"})
    if code != 200:
        raise RuntimeError(f"train refused: {code} {st}")
    actions0 = st["actions"]
    next_reward = start + rng.uniform(0.7, 1.3)
    posted = credited = 0
    while time.monotonic() - start < seconds:
        st = server.status()
        now = time.monotonic()
        if st["fault"]:
            raise RuntimeError("robot fault while training: " + st["fault"])
        if st["action"]:
            seen.append((now, st))
        if now >= next_reward and seen:
            d = rng.uniform(0.3, 0.9)
            _, rated = min(seen, key=lambda p: abs(p[0] - (now - d)))
            code, body = server.call("/api/reward", {"reward": person_reward(rated)})
            if code != 200:
                raise RuntimeError(f"reward refused: {code} {body}")
            posted += 1
            credited += body["last_credited"]
            next_reward = now + rng.uniform(0.7, 1.3)
            seen = [p for p in seen if p[0] > now - 2.0]
        time.sleep(0.02)
    code, st = server.call("/api/stop", {})
    out.update(posted=posted, credited=credited, actions=st["actions"] - actions0,
               seconds=time.monotonic() - start, status=st)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("fido")
    p.add_argument("--seeds", default="1,2,3,4")
    p.add_argument("--seconds", type=float, default=25.0, help="wall time of live training")
    p.add_argument("--min-gain", type=float, default=MEAN_GAIN,
                   help="the mean gain over the seeds the trained policy must reach")
    p.add_argument("--run-steps", type=int, default=300)
    a = p.parse_args()
    seeds = [int(x) for x in a.seeds.split(",")]
    failed, better = False, 0
    on_shares = []  # (untrained, trained) share of greedy steps on the line, per seed
    gains = []  # trained score - untrained score, per seed
    with tempfile.TemporaryDirectory() as tmp:
        servers = {s: LiveServer(a.fido, s, os.path.join(tmp, f"live{s}.fido")) for s in seeds}
        results = {s: {} for s in seeds}
        errors = []

        def run(seed):
            try:
                live_person(servers[seed], a.seconds, random.Random(seed), results[seed])
            except Exception as e:  # reported below
                errors.append(f"seed {seed}: {e}")

        threads = [threading.Thread(target=run, args=(s,)) for s in seeds]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for s in seeds:
            servers[s].close()  # SIGTERM: saves the model
        for e in errors:
            print(e + ": FAILED")
        failed |= bool(errors)
        for seed in seeds:
            r = results[seed]
            if not r:
                continue
            model = os.path.join(tmp, f"live{seed}.fido")
            fresh = lockstep.Server(a.fido, seed, os.path.join(tmp, f"fresh{seed}.fido"))
            try:
                before, on_before = lockstep.greedy_run(fresh, a.run_steps)
            finally:
                fresh.close()
            if not os.path.exists(model):
                print(f"seed {seed}: the model was not saved at exit: FAILED")
                failed = True
                continue
            trained = lockstep.Server(a.fido, seed, model)
            try:
                after, on_after = lockstep.greedy_run(trained, a.run_steps)
            finally:
                trained.close()
            moving = r["actions"] >= 0.8 * RATE * r["seconds"]
            failed |= not moving
            better += after >= before + MARGIN
            gains.append(after - before)
            on_shares.append((on_before, on_after))
            print(f"seed {seed}: {r['posted']} rewards posted late, {r['credited']} steps credited, "
                  f"{r['actions']} actions in {r['seconds']:.1f} s ({'moving' if moving else 'NOT MOVING: FAILED'}); "
                  f"greedy mean person reward {before:.2f} untrained -> {after:.2f} trained; on the "
                  f"line {on_before:.2f} -> {on_after:.2f}", flush=True)
    if on_shares:
        print("mean share on the line: untrained %.2f, trained %.2f" % (
            sum(b for b, _ in on_shares) / len(on_shares), sum(t for _, t in on_shares) / len(on_shares)))
    mean_gain = sum(gains) / len(gains) if gains else float("nan")
    print(f"{better} of {len(seeds)} seeds beat the untrained policy by {MARGIN}; mean gain "
          f"{mean_gain:.2f} (at least {a.min_gain} must)")
    return 1 if failed or len(gains) < len(seeds) or not mean_gain >= a.min_gain else 0


if __name__ == "__main__":
    sys.exit(main())

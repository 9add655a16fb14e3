#!/usr/bin/env python3
"""End to end at the live pace: `fido serve --pace live --rate 10` drives
examples/robots/line_robot.py without stopping, and a simulated person rewards it over the HTTP
API the way people do: late and now and then.

    python3 tests/robots/train_live_line_robot.py build/src/cli/fido [--seeds 1,2,3,4] [--seconds 100]
        [--credit-rule mixture]

The person watches /api/status (every 20 ms, as the page's events would show it) and keeps what it
saw. Every 1 s +- 0.3 s (uniform) it rates what it saw d seconds before, d uniform in [0.3, 0.9]
(TAMER's human delays), with the lockstep test's person_reward (train_line_robot.py), and posts
that reward. Fido credits it over --credit-window (the default 0.2-1.0 s) by the credit rule
mixture (the kernel learner's learn_credited, with its live memory of 384 points). The seeds train
at once, a server each, for --seconds of wall time (about 100 rewards each).

Then each trained model, and a new one for the baseline, runs greedily (`--mode run`, lockstep at
200 Hz, so that it is quick) for --run-steps actions. It passes when the trained policies are on
the line in at least MEAN_SHARE of their greedy steps on average over the seeds (untrained: about
0.2), their mean person reward beats the untrained one's by at least MEAN_GAIN on average, every
trained server kept moving (at least 80 % of the actions --rate asks for) and saved its model at
exit. Exit 0 on success, 1 on a failed check.

Measured (the kernel learner, 100 s, this machine): with mixture, the share on the line went from
0.18/0.28/0.24/0.25 untrained to 0.89/0.80/0.87/0.90 trained on seeds 1-4, and to
0.84/0.63/0.89/0.21 on seeds 5-8 (7 of 8 seeds follow the line: on it in 60 % of the steps or
more). With the kernel learner's default rule, scaled (--credit-rule ""), seeds 1-4 went to
0.17/0.02/0.06/0.00: it learns to drive forward, not to steer (docs/live-training.md).
"""
import argparse, os, random, subprocess, sys, tempfile, threading, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from train_line_robot import ROBOT, TOKEN, person_reward  # noqa: E402
import train_line_robot as lockstep  # noqa: E402

# The gain (trained score - untrained score) of one seed was 0.58-1.38 with mixture at 100 s (the
# 8 seeds above); at 25 s with the rule scaled it was 0.45 on average with a spread of about 0.34
# (commit a6224c5), which set this bar. An untrained policy's gain is 0.
MEAN_GAIN = 0.1
MARGIN = 0.2     # reported: the seeds whose gain is at least this
# The bar on the mean share on the line of 4 trained seeds: the 8 seeds above average 0.75 (seeds
# 1-4: 0.87, 5-8: 0.64); the offline replay (sim_live_line_robot.py) puts 22 of 32 held-out seeds
# on the line in 60 % of the steps or more, with a mean share of 0.67. Untrained: about 0.2.
MEAN_SHARE = 0.5
FOLLOWING = 0.6  # reported: a seed whose greedy policy is on the line in this share of steps follows it
RATE = 10.0      # Hz: the robot's step (line_robot.py simulates 0.1 s per step)


class LiveServer(lockstep.Server):
    """fido serve --pace live at RATE Hz, otherwise as the lockstep test's server."""

    def __init__(self, fido, seed, model, credit_rule):
        self.log = tempfile.TemporaryFile()
        robot = f"exec:python3 {ROBOT} --seed {seed} --trial-steps 40"
        rule = ["--credit-rule", credit_rule] if credit_rule else []
        self.proc = subprocess.Popen(
            [fido, "serve", "--robot", robot, "--port", "0", "--no-qr", "--token", TOKEN,
             "--pace", "live", "--rate", str(RATE), "--seed", str(seed), "--model", model,
             "--autosave", "0", "--mode", "paused"] + rule,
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
    p.add_argument("--seconds", type=float, default=100.0, help="wall time of live training")
    p.add_argument("--credit-rule", default="mixture",
                   help="fido serve --credit-rule; empty: the learner's default")
    p.add_argument("--min-gain", type=float, default=MEAN_GAIN,
                   help="the mean gain over the seeds the trained policy must reach")
    p.add_argument("--min-share", type=float, default=MEAN_SHARE,
                   help="the mean share of greedy steps on the line the trained policies must reach")
    p.add_argument("--run-steps", type=int, default=300)
    a = p.parse_args()
    seeds = [int(x) for x in a.seeds.split(",")]
    failed, better = False, 0
    on_shares = []  # (untrained, trained) share of greedy steps on the line, per seed
    gains = []  # trained score - untrained score, per seed
    with tempfile.TemporaryDirectory() as tmp:
        servers = {s: LiveServer(a.fido, s, os.path.join(tmp, f"live{s}.fido"), a.credit_rule) for s in seeds}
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
    mean_share = sum(t for _, t in on_shares) / len(on_shares) if on_shares else float("nan")
    if on_shares:
        following = sum(t >= FOLLOWING for _, t in on_shares)
        print("mean share on the line: untrained %.2f, trained %.2f (at least %.2f must); %d of %d "
              "seeds follow it (on it in %.0f %% of the steps or more)" % (
                  sum(b for b, _ in on_shares) / len(on_shares), mean_share, a.min_share, following,
                  len(on_shares), 100 * FOLLOWING))
    mean_gain = sum(gains) / len(gains) if gains else float("nan")
    print(f"{better} of {len(seeds)} seeds beat the untrained policy by {MARGIN}; mean gain "
          f"{mean_gain:.2f} (at least {a.min_gain} must)")
    ok = not failed and len(gains) == len(seeds) and mean_gain >= a.min_gain and mean_share >= a.min_share
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

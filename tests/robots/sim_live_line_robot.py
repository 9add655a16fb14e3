#!/usr/bin/env python3
"""Offline replay of train_live_line_robot.py in simulated time (a diagnosis tool, not a test):
line_robot.py at 10 Hz, a person rewarding every 1 s +- 0.3 s what it saw 0.3-0.9 s before, the
credit through fido.DelayedCredit, then 300 greedy steps. docs/live-training.md has its figures.

    python3 tests/robots/sim_live_line_robot.py BUILD/python --mode live|oracle|mean|lockstep \
        [--rule RULE] [--seconds 25] [--seeds 1,...,8] [--explore every|hold:H|offset:H|repeat:H|episodes:P:H] \
        [--learner kernel|fido] [--delay LO,HI] [--window MIN,MAX] [--rate HZ]

--mode mean: one learn() per reward at the credit-weighted mean state, action and next state
(TAMER's credit on features); --explore: see Explorer (fido::LiveExplorer's modes, in Python).
"""
import sys, os, random, math, argparse, statistics
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'examples', 'robots'))
sys.path.insert(0, sys.argv[1] if len(sys.argv) > 1 and not sys.argv[1].startswith('-') else 'build/python')
import fido
from line_robot import LineRobot

def preward(readings, action):
    offset, heading = readings
    left, right = action
    wanted = max(-0.6, min(0.6, 1.5 * offset))
    steering = 1.0 - 2.0 * abs(heading - wanted)
    forward = (left + right) / 2
    return max(-1.0, min(1.0, 0.5 * steering + 0.5 * forward))

LEARNER = 'kernel'

def make(seed, kw):
    if LEARNER == 'fido':
        return fido.ControlSystem(state_dims=2, action_min=[-1, -1], action_max=[1, 1], seed=seed, **kw)
    return fido.KernelQLearner(state_dims=2, action_min=[-1, -1], action_max=[1, 1], seed=seed, **kw)

def greedy(learner, seed, steps=300):
    robot = LineRobot(seed + 1000, 40, 1000, False, None)
    tot = on = 0
    for _ in range(steps):
        s = robot.sense(); a = learner.best_action(s); robot.act(a); n = robot.sense()
        tot += preward(n, a); on += abs(n[0]) < 0.25
    return tot / steps, on / steps

class Explorer:
    """How the learner acts at each tick while training: 'every' (choose_action every tick),
    'hold:H' (choose_action once per H s, best_action between), 'offset:H' (choose_action once per
    H s; between, best_action plus the offset it had from best_action, clipped), 'repeat:H' (the
    same action for H s), 'episodes:P:H' (greedy; with probability P per tick an exploring offset
    held for H s)."""
    def __init__(self, spec, learner, rng):
        parts = spec.split(':')
        self.kind = parts[0]; self.L = learner; self.rng = rng
        self.hold = float(parts[-1]) if len(parts) > 1 else 0.0
        self.p = float(parts[1]) if self.kind == 'episodes' else 0.0
        self.until = -1.0; self.offset = None; self.action = None

    def act(self, t, s):
        L = self.L
        if self.kind == 'every':
            return L.choose_action(s)
        if self.kind == 'repeat':
            if t >= self.until - 1e-9:
                self.action = list(L.choose_action(s)); self.until = t + self.hold
            return self.action
        if self.kind == 'hold':
            if t >= self.until - 1e-9:
                self.until = t + self.hold
                return L.choose_action(s)
            return L.best_action(s)
        if self.kind == 'offset':
            if t >= self.until - 1e-9:
                a = list(L.choose_action(s)); b = list(L.best_action(s))
                self.offset = [x - y for x, y in zip(a, b)]; self.until = t + self.hold
                return a
            b = L.best_action(s)
            return [max(-1.0, min(1.0, x + o)) for x, o in zip(b, self.offset)]
        if self.kind == 'episodes':
            if t >= self.until - 1e-9:
                self.offset = None
                if self.rng.random() < self.p:
                    a = list(L.choose_action(s)); b = list(L.best_action(s))
                    self.offset = [x - y for x, y in zip(a, b)]; self.until = t + self.hold
                    return a
            b = L.best_action(s)
            if self.offset is None:
                return b
            return [max(-1.0, min(1.0, x + o)) for x, o in zip(b, self.offset)]
        raise ValueError(spec)


def train(seed, seconds, mode, rule, kw, period=(0.7, 1.3), delay=(0.3, 0.9), window=(0.2, 1.0), lag=0.0,
          explore='every', dt=0.1):
    rng = random.Random(seed)
    robot = LineRobot(seed, 40, 1000, False, None)
    L = make(seed, kw)
    if mode == 'lockstep':
        for _ in range(int(seconds)):
            s = robot.sense(); a = L.choose_action(s); robot.act(a); n = robot.sense()
            L.learn(s, a, preward(n, a), n)
        return L, int(seconds)
    credit = fido.DelayedCredit(window_min=window[0], window_max=window[1], rule=rule)
    t, k = 0.0, 0
    views = []  # (t, readings, action, state)
    nxt = rng.uniform(*period); nrew = 0
    ex = Explorer(explore, L, random.Random(seed + 7))
    while t < seconds:
        s = robot.sense(); a = ex.act(t, s); robot.act(a); n = robot.sense()
        credit.record(t, s, a, n); views.append((t, n, a, s))
        t1 = t + dt  # the robot still simulates 0.1 s per act: below 10 Hz it moves in slow motion
        while nxt < t1:
            d = rng.uniform(*delay)
            at = nxt - d
            v = max((v for v in views if v[0] <= at), key=lambda v: v[0], default=None)
            if v is not None:
                r = preward(v[1], v[2])
                rt = max(nxt + lag, t)
                if mode == 'oracle':
                    L.learn(v[3], v[2], r, v[1])
                elif mode == 'mean':  # TAMER's credit on features: one point, the weighted mean
                    got = []
                    credit.reward(rt, r, lambda s_, a_, r_, n_: got.append((list(s_), list(a_), list(n_))))
                    w = list(credit.last_credited_weights())
                    if got:
                        tw = sum(w)
                        mean = lambda i: [sum(wj * g[i][d] for wj, g in zip(w, got)) / tw
                                          for d in range(len(got[0][i]))]
                        L.learn(mean(0), mean(1), r, mean(2))
                else:
                    credit.reward(rt, r, L)
                nrew += 1
            nxt += rng.uniform(*period)
        t = t1
    return L, nrew

if __name__ == '__main__':
    p = argparse.ArgumentParser()
    p.add_argument('py', nargs='?')
    p.add_argument('--mode', default='live')
    p.add_argument('--rule', default='relative')
    p.add_argument('--seconds', type=float, default=25)
    p.add_argument('--seeds', default='1,2,3,4,5,6,7,8')
    p.add_argument('--kw', default='{}')
    p.add_argument('--explore', default='every')
    p.add_argument('--learner', default='kernel')
    p.add_argument('--delay', default='0.3,0.9', help="the person's delay, LO,HI seconds (uniform)")
    p.add_argument('--window', default='0.2,1.0', help='the credit window, MIN,MAX seconds')
    p.add_argument('--rate', type=float, default=10.0, help='control steps per second')
    a = p.parse_args()
    pair = lambda text: tuple(float(x) for x in text.split(','))
    kw = eval(a.kw)
    LEARNER = a.learner
    res = []
    for seed in [int(x) for x in a.seeds.split(',')]:
        L, n = train(seed, a.seconds, a.mode, a.rule, kw, explore=a.explore, delay=pair(a.delay),
                     window=pair(a.window), dt=1.0 / a.rate)
        b = greedy(make(seed, kw), seed); g = greedy(L, seed)
        res.append((b, g))
        print(f"seed {seed}: {n} rewards  reward {b[0]:.2f}->{g[0]:.2f}  online {b[1]:.2f}->{g[1]:.2f}", flush=True)
    print('mean online', statistics.mean(r[1][1] for r in res), 'n>=0.6:', sum(r[1][1] >= 0.6 for r in res), 'mean reward', statistics.mean(r[1][0] for r in res))

#!/usr/bin/env python3
"""The Python bindings' cost per call: choose_action() from Python against the same call in C++.

Each shape's ControlSystem (or KernelQLearner, with --learner kernel; state dims x action dims,
every action box [0, 1], default config) is warmed up with 300 choose_action + reward steps of
bench/learner_bench.cpp's task (action j copies state j % dims), as the C++ micro-benchmark does,
so both time a learner in the same state. Then choose_action is timed for a state passed as a
list, a tuple and a NumPy array, cycling through 1024 pre-drawn states: the median over
--repetitions of --calls calls each. With --cxx, the C++ figure is BM_ControlSystem_Choose
(BM_KernelQ_Choose) of fido_bench_micro (median of 5 repetitions) and the overhead is the
difference. The kernel learner is timed on the state its last reward() was given, on both sides:
the robot loop's call, whose action reward() prepared; any other state costs a full action search
whose time depends on the points the learner keeps, which two learners warmed up on different
random states do not share (the C++ side's states come from fido::Rng). The target is an overhead of at most 3 us. Times are this thread's CPU time (both
sides), which a shared machine's other load disturbs far less than wall time; --wall for wall time.

    python3 bench/python/binding_overhead.py --cxx build/bench/fido_bench_micro
    python3 bench/python/binding_overhead.py --cxx build/bench/fido_bench_micro --learner kernel
(with PYTHONPATH=build/python, or the package installed).
"""
import argparse
import json
import random
import statistics
import subprocess
import sys
import time
import timeit

import numpy as np

import fido

WARMUP = 300
POOL = 1024
# --learner: the Python class and its C++ micro-benchmark.
LEARNERS = {"fido": (fido.ControlSystem, "BM_ControlSystem_Choose"),
            "kernel": (fido.KernelQLearner, "BM_KernelQ_Choose")}


def warmed_learner(cls, state_dims, action_dims, seed=1):
    learner = cls(state_dims=state_dims, action_min=[0.0] * action_dims,
                  action_max=[1.0] * action_dims, seed=seed)
    rng = random.Random(seed)
    state = [rng.random() for _ in range(state_dims)]
    for _ in range(WARMUP):
        action = learner.choose_action(state)
        error = sum(abs(action[j] - state[j % state_dims]) for j in range(action_dims))
        state = [rng.random() for _ in range(state_dims)]
        learner.reward(1.0 - 2.0 * error / action_dims, state)
    return learner, rng, state


def time_per_call(function, states, calls, repetitions, timer):
    """Median seconds per call of function(state), cycling through `states`."""
    count = len(states)
    loop = "for i in range(calls): f(states[i % count])"
    times = timeit.repeat(loop, globals={"f": function, "states": states, "calls": calls, "count": count},
                          number=1, repeat=repetitions, timer=timer)
    return statistics.median(times) / calls


def cxx_choose_us(binary, benchmark, state_dims, action_dims, wall):
    name = f"{benchmark}/state_dims:{state_dims}/action_dims:{action_dims}"
    out = subprocess.run([binary, f"--benchmark_filter=^{name}$", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    if not out.startswith("{"):
        sys.exit(f"{binary} has no benchmark {name} (its shapes are 1x1, 4x1, 16x1, 4x2, 4x4)")
    runs = json.loads(out)["benchmarks"]
    median = next(r for r in runs if r.get("aggregate_name") == "median")
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[median["time_unit"]]
    return median["real_time" if wall else "cpu_time"] * scale


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cxx", help="fido_bench_micro, for the C++ figure")
    parser.add_argument("--learner", default="fido", choices=list(LEARNERS),
                        help="fido: ControlSystem; kernel: KernelQLearner")
    parser.add_argument("--shapes", default="1x1,16x1,4x4", help="state x action dims, comma separated")
    parser.add_argument("--calls", type=int, default=20000)
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--wall", action="store_true", help="wall time instead of CPU time")
    parser.add_argument("--quick", action="store_true", help="a few calls only (a smoke run)")
    args = parser.parse_args(argv)
    if args.quick:
        args.calls, args.repetitions = 200, 1

    cls, benchmark = LEARNERS[args.learner]
    print(f"{cls.__name__}: fido {fido.__version__}, Python {sys.version.split()[0]}, "
          f"NumPy {np.__version__}; "
          f"median of {args.repetitions} x {args.calls} calls, {'wall' if args.wall else 'CPU'} time")
    timer = time.perf_counter if args.wall else time.thread_time
    print("| shape | input | Python choose_action | C++ choose_action | overhead |")
    print("|---|---|---|---|---|")
    worst = 0.0
    for shape in args.shapes.split(","):
        state_dims, action_dims = (int(n) for n in shape.split("x"))
        learner, rng, last = warmed_learner(cls, state_dims, action_dims)
        lists = [[rng.random() for _ in range(state_dims)] for _ in range(POOL)]
        if cls is fido.KernelQLearner:
            lists = [last]  # the state reward() prepared the action for
        inputs = {"list": lists, "tuple": [tuple(s) for s in lists], "ndarray": [np.array(s) for s in lists]}
        cxx = (cxx_choose_us(args.cxx, benchmark, state_dims, action_dims, args.wall)
               if args.cxx else None)
        for kind, states in inputs.items():
            python_us = 1e6 * time_per_call(learner.choose_action, states, args.calls, args.repetitions, timer)
            overhead = python_us - cxx if cxx is not None else None
            if overhead is not None:
                worst = max(worst, overhead)
            print(f"| ({state_dims}, {action_dims}) | {kind} | {python_us:.2f} us | "
                  + (f"{cxx:.2f} us | {overhead:.2f} us |" if cxx is not None else "- | - |"))
    if args.cxx:
        verdict = "met" if worst <= 3.0 else f"missed by {worst - 3.0:.2f} us"
        print(f"worst overhead {worst:.2f} us; target <= 3 us: {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

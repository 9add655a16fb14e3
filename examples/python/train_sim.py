#!/usr/bin/env python3
"""Train a learner on one of the simulator's benchmark tasks, through the Python bindings.

The benchmark protocol (docs/benchmark.md): the task's taskmaster rewards every action (or the
last of each task.actions_per_reward), and the run stops when the learner's greedy policy passes
the task's solved predicate. A task with a pretraining_task() (limping-line-following) first trains
the learner on that one, uncounted.

    python3 train_sim.py --task drive --runs 5
    python3 train_sim.py --task flash --learner discrete
    python3 train_sim.py --task line --learner kernel
"""
import argparse
import statistics
import sys

import fido
import fido.sim


def make_learner(kind, task, seed):
    if kind == "fido":
        return fido.ControlSystem(state_dims=task.state_dims, action_min=task.action_min,
                                  action_max=task.action_max, seed=seed)
    if kind == "kernel":
        return fido.KernelQLearner(state_dims=task.state_dims, action_min=task.action_min,
                                   action_max=task.action_max, seed=seed)
    grid = fido.action_grid(task.action_min, task.action_max, 5)
    return fido.DiscreteQLearner(state_dims=task.state_dims, actions=grid, seed=seed)


def train(task, learner, seed, cap):
    """Reward iterations until the task is solved, or None within `cap`."""
    first = task.pretraining_task()
    if first is not None:
        train(first, learner, seed, cap)
    task.reset(seed)
    for iteration in range(1, cap + 1):
        for _ in range(task.actions_per_reward):
            action = learner.choose_action(task.observe())
            reward = task.step(action)
        learner.reward(reward, task.observe())
        if task.solved(learner):
            return iteration
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="drive", choices=fido.sim.task_names())
    parser.add_argument("--learner", default="fido", choices=["fido", "discrete", "kernel"])
    parser.add_argument("--runs", type=int, default=5, help="seeded runs (seeds 1..runs)")
    parser.add_argument("--cap", type=int, default=500, help="reward iterations per run at most")
    args = parser.parse_args(argv)

    task = fido.sim.make_task(args.task)
    results = []
    for seed in range(1, args.runs + 1):
        learner = make_learner(args.learner, task, seed)
        iterations = train(task, learner, seed, args.cap)
        results.append(iterations)
        print(f"seed {seed}: " + (f"solved after {iterations} rewards" if iterations else
                                   f"not solved within {args.cap}") + f"  {learner!r}")
    solved = [r for r in results if r is not None]
    median = statistics.median([r if r is not None else args.cap + 1 for r in results])
    print(f"{args.task}, {args.learner}: {len(solved)}/{len(results)} solved, median {median:g} rewards")
    return 0 if solved else 1


if __name__ == "__main__":
    sys.exit(main())

# fido.sim: the benchmark tasks, enough to train a learner on one from Python.
import numpy as np
import pytest

import fido
import fido.sim
from fido.sim import make_task

SPECS = {  # docs/benchmark.md: state dims and action box of each task
    "flash": (1, [0.0], [1.0]),
    "float": (2, [-30.0, -30.0], [30.0, 30.0]),
    "drive": (2, [-1.0, -1.0], [1.0, 1.0]),
    "line": (3, [-1.0, -1.0], [1.0, 1.0]),
    "noisy-line": (4, [-1.0, -1.0], [1.0, 1.0]),
    # docs/hardware-tasks.md: the paper's three robots
    "stay-still": (4, [-1.0] * 2, [1.0] * 2),
    "drive-to-point": (2, [-1.0] * 2, [1.0] * 2),
    "drive-straight": (3, [-1.0] * 3, [1.0] * 3),
    "line-following": (1, [-1.0] * 3, [1.0] * 3),
    "fetch": (3, [-1.0] * 3, [1.0] * 3),
    "limping-line-following": (1, [-1.0] * 3, [1.0] * 3),
    "limping-line-following-fresh": (1, [-1.0] * 3, [1.0] * 3),
    "draw-square": (2, [-1.0] * 2, [1.0] * 2),
    "ping-pong": (3, [-1.0] * 2, [1.0] * 2),
}


def test_task_names():
    assert fido.sim.task_names() == list(SPECS)


@pytest.mark.parametrize("name", SPECS)
def test_each_task_has_its_spec_and_runs(name):
    task = make_task(name)
    assert isinstance(task, fido.sim.Task) and repr(task) == f"<fido.sim.Task '{name}'>"
    dims, lo, hi = SPECS[name]
    assert (task.name, task.state_dims) == (name, dims)
    assert task.actions_per_reward == (4 if name == "drive-to-point" else 1)
    np.testing.assert_array_equal(task.action_min, lo)
    np.testing.assert_array_equal(task.action_max, hi)
    task.reset(3)
    state = task.observe()
    assert isinstance(state, np.ndarray) and state.shape == (dims,)
    reward = task.step(task.action_max)
    assert isinstance(reward, float) and np.isfinite(reward)


@pytest.mark.parametrize("name", SPECS)
def test_a_task_is_deterministic_from_its_seed(name):
    def run(seed):
        task = make_task(name)
        task.reset(seed)
        trace = []
        for i in range(30):
            trace.append(task.observe().tolist())
            trace.append(task.step([np.sin(i)] * len(task.action_min)))
        return trace

    assert run(5) == run(5)
    assert run(5) != run(6)


def test_drive_trials_complete_when_the_robot_reaches_the_target():
    learner = fido.ControlSystem(state_dims=2, action_min=[-1, -1], action_max=[1, 1], seed=1)
    task = make_task("drive")
    task.reset(1)
    for _ in range(300):
        action = learner.choose_action(task.observe())
        learner.reward(task.step(action), task.observe())
        if task.solved(learner):
            break
    assert task.solved(learner)
    for _ in range(200):  # the solved policy reaches the target from most placements within 80
        task.step(learner.best_action(task.observe()))
    assert task.trials_completed >= 2


def test_solved_judges_the_greedy_policy_and_changes_nothing():
    task = make_task("flash")
    task.reset(2)
    learner = fido.ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=2)
    discrete = fido.DiscreteQLearner(state_dims=1, actions=fido.action_grid([0], [1], 5), seed=2)
    assert task.solved(learner) is False and task.solved(discrete) is False
    for iteration in range(1, 151):
        learner.reward(task.step(learner.choose_action(task.observe())), task.observe())
        before = learner.to_bytes(), task.observe().tolist()
        solved = task.solved(learner)
        assert (learner.to_bytes(), task.observe().tolist()) == before
        if solved:
            break
    assert solved, "flash seed 2 not solved within 150"


def test_only_the_limping_task_has_a_pretraining_task():
    for name in SPECS:
        first = make_task(name).pretraining_task()
        if name == "limping-line-following":
            assert isinstance(first, fido.sim.Task) and first.name == "line-following"
        else:
            assert first is None


def test_bad_calls_raise():
    with pytest.raises(ValueError, match="drive"):
        make_task("fly")
    task = make_task("drive")
    with pytest.raises(ValueError):
        task.step([1.0])
    with pytest.raises(ValueError):
        task.step([np.nan, 0.0])
    with pytest.raises(TypeError):
        task.step("fast")
    with pytest.raises(TypeError):
        task.solved("not a learner")
    with pytest.raises(ValueError):
        task.reset(-1)

# Shared helpers of the Python tests. They import the fido package from the build tree (CTest sets
# PYTHONPATH to <build>/python).
import random

import pytest

import fido


def flash_learner(seed=7, **config):
    """A ControlSystem for Flash: one sensor (light, 0..1), one output (brightness, 0..1)."""
    return fido.ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=seed, **config)


def discrete_flash_learner(seed=7, **config):
    return fido.DiscreteQLearner(state_dims=1, actions=fido.action_grid([0.0], [1.0], 5), seed=seed,
                                 **config)


def kernel_flash_learner(seed=7, **config):
    return fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=seed, **config)


# The Flash learner of each kind, by the fixture's name for it and by class.
MAKERS = {"control": flash_learner, "discrete": discrete_flash_learner, "kernel": kernel_flash_learner}
MAKER_OF = {fido.ControlSystem: flash_learner, fido.DiscreteQLearner: discrete_flash_learner,
            fido.KernelQLearner: kernel_flash_learner}


def train_flash(learner, env_seed, rewards):
    """`rewards` choose_action/reward steps of Flash, with the light drawn by random.Random."""
    env = random.Random(env_seed)
    light = env.random()
    for _ in range(rewards):
        brightness = learner.choose_action([light])[0]
        reward = 1.0 - abs(brightness - light)
        light = env.random()
        learner.reward(reward, [light])
    return learner


def greedy(learner):
    """The greedy actions for light 0, 0.1, ..., 1, as floats."""
    return [float(learner.best_action([i / 10])[0]) for i in range(11)]


@pytest.fixture(params=list(MAKERS))
def learner(request):
    """A trained learner of each kind, with an action pending."""
    trained = train_flash(MAKERS[request.param](seed=11), env_seed=5, rewards=40)
    trained.choose_action([0.5])
    return trained

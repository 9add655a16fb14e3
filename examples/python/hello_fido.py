#!/usr/bin/env python3
"""Teach Fido the paper's "Flash" task: set an LED's brightness to the light level it senses.

The reward is 1 - |brightness - light|, the only thing Fido is told. The Python twin of
examples/hello_fido.cpp (the README's first program).
"""
import random

import fido


def greedy_error(learner):
    """How far the greedy policy is from perfect, over 11 test light levels."""
    return sum(abs(learner.best_action([i / 10])[0] - i / 10) for i in range(11)) / 11


def main():
    learner = fido.ControlSystem(
        state_dims=1,       # one sensor: light intensity in [0, 1]
        action_min=[0.0],   # one output: LED brightness in [0, 1]
        action_max=[1.0],
        seed=7,
    )

    world = random.Random(2024)  # the environment's own randomness
    light = world.random()
    rewards = 0
    while rewards < 200:
        brightness = learner.choose_action([light])[0]
        reward = 1.0 - abs(brightness - light)
        light = world.random()
        learner.reward(reward, [light])
        rewards += 1
        if greedy_error(learner) <= 0.1:
            break

    print(f"Fido learned Flash after {rewards} rewards.")
    print("  light  brightness")
    for i in range(0, 11, 2):
        print(f"  {i / 10:4.1f}   {learner.best_action([i / 10])[0]:5.2f}")
    s = learner.stats()
    print(f"uncertainty {s.uncertainty:.4g}, temperature {s.temperature:.3g}, "
          f"{s.hidden_neurons} hidden neurons, {s.wires} wires")


if __name__ == "__main__":
    main()

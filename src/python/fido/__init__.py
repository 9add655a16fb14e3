"""Fido: a universal robot control system that you train instead of program.

A robot program asks a learner for an action, acts, and says how good that was:

    import fido
    learner = fido.ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=7)
    action = learner.choose_action([light])      # a NumPy array inside the action box
    ...                                          # drive the motors
    learner.reward(0.8, [light_after])           # graded reward, -1 (bad) to +1 (good)

These are bindings of the C++ library (one implementation): models saved here load in C++ and the
reverse. It rebuilds the paper "A Universal Robot Control System using Reinforcement Learning with
Limited Feedback".

Learners: ControlSystem (the paper's wire-fitted Q-learner), DiscreteQLearner (the baseline, with
action_grid) and KernelQLearner (kernel Q-learning, for few rewards); load_learner and
learner_from_bytes open a model of any of them. fido.sim has the simulator's benchmark tasks. Bad
arguments raise ValueError (or TypeError for a wrong type) and leave the learner unchanged; bad
model data raises ModelError.
"""

from ._fido import (
    ControlSystem,
    DelayedCredit,
    DiscreteQLearner,
    KernelQLearner,
    Learner,
    LearnerStats,
    ModelError,
    __version__,
    action_grid,
    default_credit_rule,
    learner_from_bytes,
    live_training_config,
    load_learner,
)
from . import sim

__all__ = [
    "ControlSystem",
    "DelayedCredit",
    "DiscreteQLearner",
    "KernelQLearner",
    "Learner",
    "LearnerStats",
    "ModelError",
    "__version__",
    "action_grid",
    "default_credit_rule",
    "learner_from_bytes",
    "live_training_config",
    "load_learner",
    "sim",
]

# Every method of the learners, as a robot program calls them from Python.
import pathlib
import os
import pydoc
import re

import numpy as np
import pytest

import fido
from conftest import MAKER_OF, discrete_flash_learner, flash_learner, greedy, kernel_flash_learner, train_flash


def test_version_is_the_cpp_librarys():
    header = pathlib.Path(os.environ["FIDO_SOURCE_DIR"], "include/fido/version.h").read_text()
    parts = [re.search(rf"kVersion{p} = (\d+);", header).group(1) for p in ("Major", "Minor", "Patch")]
    assert fido.__version__ == ".".join(parts)


@pytest.mark.parametrize("state", [[0.5], (0.5,), np.array([0.5]), np.array([0.5], dtype=np.float32),
                                   np.array([[0.5]])[0], np.array([0.5, 9.0])[:1]])
def test_choose_action_accepts_lists_tuples_and_arrays_and_returns_an_array(state):
    reference = flash_learner().choose_action([0.5])
    action = flash_learner().choose_action(state)
    assert isinstance(action, np.ndarray) and action.dtype == np.float64 and action.shape == (1,)
    np.testing.assert_array_equal(action, reference)


@pytest.mark.parametrize("cls", [fido.ControlSystem, fido.KernelQLearner])
def test_choose_action_stays_in_the_box(cls):
    learner = cls(state_dims=2, action_min=[-30, 5], action_max=[30, 6], seed=3)
    for i in range(50):
        a = learner.choose_action([np.sin(i), np.cos(i)])
        assert a.shape == (2,) and -30 <= a[0] <= 30 and 5 <= a[1] <= 6
        learner.reward(float(np.tanh(a[0] / 30)), [np.sin(i + 1), np.cos(i + 1)])


def test_discrete_actions_come_from_the_grid():
    learner = train_flash(discrete_flash_learner(), env_seed=4, rewards=30)
    grid = fido.action_grid([0.0], [1.0], 5)
    for v in np.linspace(0, 1, 7):
        action = learner.choose_action([v])
        assert any(np.array_equal(action, row) for row in grid), action


def test_best_action_changes_nothing(learner):
    before = learner.to_bytes()
    first = learner.best_action([0.3])
    assert isinstance(first, np.ndarray) and first.shape == (1,)
    for _ in range(3):
        np.testing.assert_array_equal(learner.best_action([0.3]), first)
    assert learner.to_bytes() == before


def test_reward_counts_and_changes_the_model(learner):
    before = learner.stats().rewards
    bytes_before = learner.to_bytes()
    learner.reward(0.5, [0.2])
    assert learner.stats().rewards == before + 1
    assert learner.to_bytes() != bytes_before


def test_reward_takes_numpy_scalars_and_ints(learner):
    learner.reward(np.float32(0.5), [0.2])
    learner.choose_action([0.2])
    learner.reward(1, np.array([0.4]))
    assert learner.stats().rewards == 42


@pytest.mark.parametrize("make", [flash_learner, kernel_flash_learner])
def test_learn_learns_and_keeps_the_pending_action(make):
    learner = train_flash(make(), env_seed=3, rewards=10)
    learner.choose_action([0.5])
    learner.learn([0.1], [0.1], 1.0, [0.7])
    learner.learn(np.array([0.9]), (0.9,), np.float64(1.0), [0.2])
    assert learner.stats().rewards == 12
    learner.reward(0.5, [0.3])  # the action chosen before learn() is still pending
    assert learner.stats().rewards == 13


@pytest.mark.parametrize("make", [flash_learner, kernel_flash_learner])
def test_learn_clamps_the_action_into_the_box(make):
    clamped = make()
    clamped.learn([0.5], [7.0], 1.0, [0.5])
    at_edge = make()
    at_edge.learn([0.5], [1.0], 1.0, [0.5])
    assert clamped.to_bytes() == at_edge.to_bytes()


def test_reset_behaves_as_newly_constructed(learner):
    learner.reset()
    with pytest.raises(ValueError, match="no action|without a pending action"):
        learner.reward(0.5, [0.5])  # the pending action went with everything else
    fresh = MAKER_OF[type(learner)](seed=11)
    assert learner.stats().rewards == 0 and learner.stats().replay_size == 0
    assert greedy(learner) == greedy(fresh)
    assert [learner.choose_action([v])[0] for v in (0.1, 0.6)] == [fresh.choose_action([v])[0] for v in (0.1, 0.6)]


def test_stats_describe_each_learner():
    control = train_flash(flash_learner(), env_seed=1, rewards=20)
    s = control.stats()
    assert isinstance(s, fido.LearnerStats)
    assert (s.rewards, s.replay_size, s.actions) == (20, 20, 0)
    assert s.wires == 4 and s.hidden_neurons == 12 and s.architecture_changes == 0
    assert s.uncertainty == control.uncertainty and s.temperature == control.temperature
    assert 0.08 <= control.temperature <= 1.0
    assert "rewards=20" in repr(s)
    discrete = train_flash(discrete_flash_learner(), env_seed=1, rewards=20)
    d = discrete.stats()
    assert (d.rewards, d.actions, d.wires) == (20, 5, 0)
    assert d.temperature == 0.15
    assert repr(discrete) == ("<fido.DiscreteQLearner after 20 rewards: 12 hidden neurons, 5 actions, "
                              "20 experiences in memory>")
    assert repr(control) == ("<fido.ControlSystem after 20 rewards: 12 hidden neurons, 4 wires, "
                             "20 experiences in memory>")
    kernel = train_flash(kernel_flash_learner(), env_seed=1, rewards=20)
    k = kernel.stats()
    assert (k.rewards, k.replay_size, k.hidden_neurons, k.wires, k.actions) == (20, 20, 0, 0, 0)
    assert k.temperature == 1.5  # the exploration weight, KernelQLearnerConfig.exploration
    assert k.uncertainty == kernel.uncertainty and 0.0 <= kernel.uncertainty <= 1.0
    assert repr(kernel) == "<fido.KernelQLearner after 20 rewards: 20 experiences in memory>"
    full = train_flash(kernel_flash_learner(memory_capacity=8), env_seed=1, rewards=20)
    assert full.stats().replay_size == 8  # the oldest points leave


def test_uncertainty_and_temperature_follow_rewards():
    learner = flash_learner()
    initial = learner.uncertainty
    assert initial == learner.stats().uncertainty > 0.0
    learner.choose_action([0.5])
    learner.reward(-1.0, [0.5])
    assert learner.uncertainty != initial
    assert learner.temperature == pytest.approx(min(max(10.0 * learner.uncertainty, 0.08), 1.0))


def test_kernel_uncertainty_falls_where_it_has_data():
    learner = kernel_flash_learner()
    assert learner.uncertainty == learner.stats().uncertainty == 1.0  # before the first choice
    learner.choose_action([0.5])
    assert learner.uncertainty == pytest.approx(1.0)  # no data yet: the prior
    train_flash(learner, env_seed=6, rewards=15)
    learner.choose_action([0.5])
    assert learner.uncertainty < 0.9


def test_adapt_architecture_needs_experiences_first():
    learner = flash_learner(architecture_search=False)
    assert learner.adapt_architecture() is False  # fewer than spsa_sample experiences
    train_flash(learner, env_seed=2, rewards=40)
    assert isinstance(learner.adapt_architecture(), bool)
    assert learner.stats().rewards == 40


def test_keywords_set_the_config_and_config_rebuilds_it():
    learner = flash_learner(discount=0.3, hidden_layers=(8, 6), hidden_activation="relu", wires=5,
                            trainer={"kind": "sgd", "learning_rate": 0.05, "momentum": 0.5},
                            experience_replay=False, seed=2**64 - 1)
    config = learner.config
    assert config["discount"] == 0.3 and config["hidden_layers"] == [8, 6]
    assert config["hidden_activation"] == "relu" and config["wires"] == 5
    assert config["trainer"]["kind"] == "sgd" and config["trainer"]["momentum"] == 0.5
    assert config["trainer"]["rho"] == 0.95  # left out: TrainerConfig's default
    assert config["experience_replay"] is False and config["seed"] == 2**64 - 1
    assert learner.stats().wires == 5 and learner.stats().hidden_neurons == 14
    rebuilt = fido.ControlSystem(**config)
    assert rebuilt.config == config and rebuilt.to_bytes() == learner.to_bytes()
    discrete = discrete_flash_learner(exploration="epsilon_greedy", epsilon=0.2, replays_per_reward=4)
    assert fido.DiscreteQLearner(**discrete.config).to_bytes() == discrete.to_bytes()
    assert discrete.config["actions"] == [[0.0], [0.25], [0.5], [0.75], [1.0]]
    kernel = kernel_flash_learner(memory_capacity=64, discount=0.5, state_length_scales=(0.2, 0.4),
                                  state_degrees=np.array([1, 2]), noise_variances=np.array([0.02]),
                                  exploration=0.5, change_window=0, seed=2**64 - 1,
                                  shared_action_weights=(0.0, 2.0))
    config = kernel.config
    assert config["shared_action_weights"] == [0.0, 2.0]
    assert config["memory_capacity"] == 64 and config["discount"] == 0.5
    assert config["state_length_scales"] == [0.2, 0.4] and config["state_degrees"] == [1, 2]
    assert config["noise_variances"] == [0.02] and config["exploration"] == 0.5
    assert config["change_window"] == 0 and config["seed"] == 2**64 - 1
    assert config["action_length_scales"] == [0.7, 1.4]  # left out: the C++ default
    rebuilt = fido.KernelQLearner(**config)
    assert rebuilt.config == config and rebuilt.to_bytes() == kernel.to_bytes()


def test_action_grid_spans_the_box():
    grid = fido.action_grid([0, -1], (1, 1), 3)
    assert isinstance(grid, np.ndarray) and grid.shape == (9, 2)
    assert {tuple(row) for row in grid} == {(x, y) for x in (0, 0.5, 1) for y in (-1, 0, 1)}
    learner = fido.DiscreteQLearner(state_dims=2, actions=grid.tolist(), seed=1)
    assert learner.stats().actions == 9


def test_learner_is_the_common_base():
    for make in (flash_learner, discrete_flash_learner, kernel_flash_learner):
        assert isinstance(make(), fido.Learner)
    with pytest.raises(TypeError):
        fido.Learner()


def test_help_shows_every_keyword_with_its_default():
    for cls, make in MAKER_OF.items():
        learner = make()
        text = pydoc.render_doc(cls, renderer=pydoc.plaintext)
        for name, value in learner.config.items():
            if name in ("state_dims", "action_min", "action_max", "actions"):
                assert f"{name} (required)" in text
            elif name != "seed":
                assert f"{name}={value!r}" in text, name
        for method in ("choose_action", "best_action", "reward", "reset", "stats", "save", "load",
                       "to_bytes", "from_bytes"):
            assert method in text

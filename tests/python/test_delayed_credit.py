# fido.DelayedCredit: late rewards credited to the transitions of a window before them.
import math

import pytest

import fido


def record_ticks(credit, ticks):
    """Actions at 10 Hz from t = 0: state [k / 10], action [k / 20], next state [(k + 1) / 10]."""
    for k in range(ticks):
        credit.record(0.1 * k, [k / 10], [k / 20], [(k + 1) / 10])


def test_credits_a_kernel_learner_through_learn():
    learner = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3)
    credit = fido.DelayedCredit()
    record_ticks(credit, 21)
    assert credit.size() == 21
    # Window [1.05, 1.85]: the actions taken at 1.0 .. 1.8.
    assert credit.reward(2.05, 0.5, learner) == 9
    assert learner.stats().rewards == 9
    times = credit.last_credited_times()
    assert len(times) == 9 and math.isclose(times[0], 1.0) and math.isclose(times[-1], 1.8)
    assert math.isclose(sum(credit.last_credited_weights()), 1.0)


def test_credits_a_control_system_and_a_callable():
    fido_learner = fido.ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3)
    credit = fido.DelayedCredit(window_min=0.1, window_max=0.5, rule="most_likely")
    record_ticks(credit, 10)
    assert credit.reward(1.0, 1.0, fido_learner) == 1
    assert fido_learner.stats().rewards == 1
    calls = []
    record_ticks_later = [credit.record(1.0 + 0.1 * k, [0.5], [0.5], [0.5]) for k in range(10)]
    assert record_ticks_later
    assert credit.reward(2.0, -0.5, lambda s, a, r, n: calls.append((list(s), list(a), r, list(n)))) == 1
    assert calls == [([0.5], [0.5], -0.5, [0.5])]
    assert credit.config == {"window_min": 0.1, "window_max": 0.5, "capacity": 512, "rule": "most_likely"}


def test_each_learner_has_its_default_rule():
    kernel = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3)
    control = fido.ControlSystem(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3)
    assert fido.default_credit_rule(kernel) == "scaled"
    assert fido.default_credit_rule(control) == "relative"
    assert fido.DelayedCredit(rule=fido.default_credit_rule(kernel)).config["rule"] == "scaled"


def test_live_training_config_searches_the_local_scale():
    live = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], **fido.live_training_config())
    default = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0])
    fixed = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], local_variance_scales=[1.0])
    assert live.config["local_variance_scales"] == [0.1, 0.3, 1.0, 3.0]
    assert default.config["local_variance_scales"] == [0.1, 0.3, 1.0, 3.0]  # searched at either pace
    assert fixed.config["local_variance_scales"] == [1.0]
    with pytest.raises(TypeError):
        fido.default_credit_rule(lambda s, a, r, n: None)


@pytest.mark.parametrize("keywords", [
    dict(window_min=1.0, window_max=1.0),
    dict(window_min=-0.1),
    dict(window_max=float("nan")),
    dict(capacity=0),
    dict(rule="best"),
])
def test_a_bad_config_raises_value_error(keywords):
    with pytest.raises(ValueError):
        fido.DelayedCredit(**keywords)


def test_bad_input_raises_value_error_and_changes_nothing():
    learner = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3)
    credit = fido.DelayedCredit()
    record_ticks(credit, 10)
    bad = [
        lambda: credit.record(0.5, [0.0], [0.0], [0.0]),           # time going backwards
        lambda: credit.record(float("nan"), [0.0], [0.0], [0.0]),
        lambda: credit.record(2.0, [float("nan")], [0.0], [0.0]),
        lambda: credit.record(2.0, [0.0, 1.0], [0.0], [0.0, 1.0]),  # another state size
        lambda: credit.reward(0.5, 1.0, learner),                   # before the last record
        lambda: credit.reward(2.0, float("inf"), learner),
        lambda: credit.reward(float("nan"), 1.0, learner),
    ]
    for call in bad:
        with pytest.raises(ValueError):
            call()
    assert credit.size() == 10
    assert learner.stats().rewards == 0
    with pytest.raises(ValueError):  # the discrete learner has no learn()
        credit.reward(1.05, 1.0, fido.DiscreteQLearner(state_dims=1, actions=[[0.0], [1.0]]))
    with pytest.raises(TypeError):
        credit.reward(1.05, 1.0, 42)
    assert credit.reward(1.05, 1.0, learner) == 9
    assert credit.config["rule"] == "relative"


def test_mixture_rule_gives_the_kernel_learner_the_window_as_one_group():
    config = fido.live_training_config(rule="mixture")
    assert config["memory_capacity"] == 384
    assert "memory_capacity" not in fido.live_training_config(rule="scaled")
    with pytest.raises(ValueError):
        fido.live_training_config(rule="best")
    through_credit = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3, **config)
    direct = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3, **config)
    credit = fido.DelayedCredit(rule="mixture")
    record_ticks(credit, 21)
    assert credit.reward(2.05, 0.5, through_credit) == 9
    weights = credit.last_credited_weights()
    group = [([k / 10], [k / 20], [(k + 1) / 10], w) for k, w in zip(range(10, 19), weights)]
    direct.learn_credited(group, 0.5)
    assert through_credit.to_bytes() == direct.to_bytes()
    assert direct.stats().rewards == 9


def test_learn_credited_rejects_bad_groups_and_changes_nothing():
    learner = fido.KernelQLearner(state_dims=1, action_min=[0.0], action_max=[1.0], seed=3)
    learner.learn([0.1], [0.5], 0.5, [0.2])
    before = learner.to_bytes()
    good = ([0.1], [0.5], [0.2], 0.5)
    for group, reward, why in [
        ([], 1.0, "empty"),
        ([good] * 65, 1.0, "too many"),
        ([good, ([0.1], [0.5], [0.2], 0.0)], 1.0, "a weight of 0"),
        ([good, ([0.1], [0.5, 0.5], [0.2], 0.5)], 1.0, "an action of the wrong size"),
        ([good, ([float("nan")], [0.5], [0.2], 0.5)], 1.0, "a NaN state"),
        ([good, ([0.1], [0.5], [0.2])], 1.0, "three parts"),
        ([good], float("nan"), "a NaN reward"),
    ]:
        with pytest.raises(ValueError):
            learner.learn_credited(group, reward)
        assert learner.to_bytes() == before, why
    with pytest.raises(ValueError):
        learner.learn_credited([good], 1.0, reward_noise=0.0)
    assert learner.to_bytes() == before

# Bad input raises the right exception and leaves the learner unchanged: ValueError (with the C++
# message) for a value the C++ API rejects, TypeError for a value of the wrong type.
import math
import pathlib

import numpy as np
import pytest

import fido
from conftest import MAKERS, discrete_flash_learner, flash_learner, kernel_flash_learner

# The C++ learners word three rules differently: ControlSystem and DiscreteQLearner say "state has
# 2 values, expected 1", "not finite" and "no action", KernelQLearner "expected state_dims = 1",
# "is not a finite number" and "without a pending action".
EXPECTED_1 = "expected (state_dims = )?1"
NOT_FINITE = "not (a )?finite"
NO_ACTION = "no action|without a pending action"

# (bad state, exception, what the message says)
BAD_STATES = [
    ([0.1, 0.2], ValueError, "state has 2 values, " + EXPECTED_1),
    ([], ValueError, "state has 0 values, " + EXPECTED_1),
    ([math.nan], ValueError, NOT_FINITE),
    (np.array([np.inf]), ValueError, NOT_FINITE),
    ([[0.5]], TypeError, r"state\[0\] must be a number"),
    (np.array([[0.5]]), ValueError, "one-dimensional"),
    (0.5, ValueError, "one-dimensional"),
    ("0.5", TypeError, "not str"),
    (["0.5"], TypeError, r"state\[0\] must be a number, not str"),
    (None, TypeError, "not NoneType"),
    ({"light": 0.5}, TypeError, "sequence of numbers"),
    (np.array(["a"]), TypeError, "sequence of numbers"),
]


@pytest.mark.parametrize("state,error,message", BAD_STATES)
def test_choose_and_best_action_reject_a_bad_state_and_change_nothing(learner, state, error, message):
    before = learner.to_bytes()
    with pytest.raises(error, match=message):
        learner.choose_action(state)
    with pytest.raises(error, match=message):
        learner.best_action(state)
    assert learner.to_bytes() == before


@pytest.mark.parametrize("state,error,message", BAD_STATES)
def test_reward_rejects_a_bad_new_state_and_changes_nothing(learner, state, error, message):
    before = learner.to_bytes()
    with pytest.raises(error, match=message.replace("state", "new_state", 1) if error is TypeError else message):
        learner.reward(0.5, state)
    assert learner.to_bytes() == before
    learner.reward(0.5, [0.5])  # the pending action survived


@pytest.mark.parametrize("reward,error,message", [
    (math.nan, ValueError, "reward"), (math.inf, ValueError, "reward"), (1e7, ValueError, "reward"),
    ("good", TypeError, "reward must be a real number, not str"), (None, TypeError, "not NoneType"),
    ([1.0], TypeError, "not list"), (1 + 2j, TypeError, "not complex"),
])
def test_reward_rejects_a_bad_reward_and_changes_nothing(learner, reward, error, message):
    before = learner.to_bytes()
    with pytest.raises(error, match=message):
        learner.reward(reward, [0.5])
    assert learner.to_bytes() == before


@pytest.mark.parametrize("kind", MAKERS)
def test_reward_without_a_pending_action_changes_nothing(kind):
    learner = MAKERS[kind]()
    before = learner.to_bytes()
    with pytest.raises(ValueError, match=NO_ACTION):
        learner.reward(1.0, [0.5])
    assert learner.to_bytes() == before


@pytest.mark.parametrize("args,error,message", [
    (([0.5, 0.5], [0.5], 1.0, [0.5]), ValueError, "state has 2 values"),
    (([0.5], [0.5, 0.1], 1.0, [0.5]), ValueError, "action"),
    (([0.5], [math.nan], 1.0, [0.5]), ValueError, "action"),
    (([0.5], [0.5], math.nan, [0.5]), ValueError, "reward"),
    (([0.5], [0.5], 1.0, [math.inf]), ValueError, NOT_FINITE),
    (([0.5], "a", 1.0, [0.5]), TypeError, r"action must be a sequence of numbers \(.*\), not str"),
    (([0.5], [0.5], "1", [0.5]), TypeError, "reward must be a real number"),
    (([0.5], [0.5], 1.0, None), TypeError, "new_state"),
])
@pytest.mark.parametrize("make", [flash_learner, kernel_flash_learner])
def test_learn_rejects_bad_input_and_changes_nothing(make, args, error, message):
    learner = make()
    learner.choose_action([0.5])
    before = learner.to_bytes()
    with pytest.raises(error, match=message):
        learner.learn(*args)
    assert learner.to_bytes() == before


REQUIRED = dict(state_dims=1, action_min=[0.0], action_max=[1.0])


@pytest.mark.parametrize("keywords,error,message", [
    (dict(discout=0.3), TypeError, "unexpected keyword argument 'discout'; did you mean 'discount'"),
    (dict(discount=1.5), ValueError, r"ControlSystemConfig.discount = 1.5.*must be in \[0, 1\)"),
    (dict(discount="0.3"), TypeError, "discount must be a real number, not str"),
    (dict(discount=math.nan), ValueError, "discount"),
    (dict(wires=-1), ValueError, "wires = -1: must be >= 0"),
    (dict(wires=2.0), TypeError, "wires must be an int, not float"),
    (dict(seed=2**64), ValueError, "seed = 18446744073709551616: must be < 2\\*\\*64"),
    (dict(experience_replay=1), TypeError, "experience_replay must be a bool, not int"),
    (dict(hidden_layers=[0]), ValueError, "hidden_layers"),
    (dict(hidden_layers="12"), TypeError, "hidden_layers must be a sequence of ints"),
    (dict(hidden_activation="softmax"), ValueError, "hidden_activation = 'softmax': must be one of"),
    (dict(hidden_activation=1), TypeError, "hidden_activation must be a str"),
    (dict(trainer="adam"), TypeError, "trainer must be a dict"),
    (dict(trainer={"kind": "rmsprop"}), ValueError, "trainer.*kind = 'rmsprop'"),
    (dict(trainer={"kind": "adam", "lr": 0.1}), TypeError, "unexpected keyword argument 'lr'"),
    (dict(trainer={"kind": "adam", "beta1": 1.0}), ValueError, "beta1"),
    (dict(action_min=[0.0, 0.0]), ValueError, "action_max"),
    (dict(action_max=[0.0]), ValueError, "action_max.*must be greater than action_min"),
    (dict(action_min="0"), TypeError, "action_min must be a sequence of numbers"),
    (dict(replay_max=10**9), ValueError, "replay_max"),
])
def test_control_system_rejects_a_bad_config(keywords, error, message):
    with pytest.raises(error, match=message):
        fido.ControlSystem(**{**REQUIRED, **keywords})


@pytest.mark.parametrize("missing", ["state_dims", "action_min", "action_max"])
def test_control_system_needs_its_required_keywords(missing):
    keywords = {k: v for k, v in REQUIRED.items() if k != missing}
    with pytest.raises(TypeError, match=f"missing required keyword argument: '{missing}'"):
        fido.ControlSystem(**keywords)


def test_control_system_takes_keywords_only():
    with pytest.raises(TypeError):
        fido.ControlSystem(1, [0.0], [1.0])


@pytest.mark.parametrize("keywords,error,message", [
    (dict(actions=[[0.0], [1.0, 2.0]]), ValueError, r"actions\[1\]"),
    (dict(actions=[]), ValueError, "actions"),
    (dict(actions="ab"), TypeError, "actions must be a sequence of sequences"),
    (dict(actions=[["a"]]), TypeError, "must be a number"),
    (dict(exploration="greedy"), ValueError, "exploration = 'greedy'"),
    (dict(epsilon=2.0), ValueError, "epsilon"),
    (dict(temperature=-1.0), ValueError, "temperature"),
    (dict(wires=4), TypeError, "unexpected keyword argument 'wires'"),
])
def test_discrete_q_learner_rejects_a_bad_config(keywords, error, message):
    with pytest.raises(error, match=message):
        fido.DiscreteQLearner(**{"state_dims": 1, "actions": [[0.0], [1.0]], **keywords})


@pytest.mark.parametrize("keywords,error,message", [
    (dict(discout=0.3), TypeError, "unexpected keyword argument 'discout'; did you mean 'discount'"),
    (dict(discount=1.0), ValueError, r"KernelQLearnerConfig.discount = 1.*must be in \[0, 1\)"),
    (dict(discount="0.7"), TypeError, "discount must be a real number, not str"),
    (dict(memory_capacity=1), ValueError, r"memory_capacity = 1.*must be in \[2, 1024\]"),
    (dict(memory_capacity=-1), ValueError, "memory_capacity = -1: must be >= 0"),
    (dict(memory_capacity=64.0), TypeError, "memory_capacity must be an int, not float"),
    (dict(targets_per_reward=200), ValueError, "targets_per_reward"),
    (dict(state_length_scales=[]), ValueError, "state_length_scales"),
    (dict(state_length_scales=[0.1, -0.2]), ValueError, r"state_length_scales\[1\]"),
    (dict(state_length_scales="0.1"), TypeError, "state_length_scales must be a sequence of numbers"),
    (dict(noise_variances=[1e-9]), ValueError, "noise_variances"),
    (dict(state_degrees=[5]), ValueError, r"state_degrees\[0\]"),
    (dict(state_degrees=[2.0]), TypeError, r"state_degrees\[0\] must be an int"),
    (dict(shared_action_weights=[0.0, -1.0]), ValueError, r"shared_action_weights\[1\]"),
    (dict(shared_action_weights=[]), ValueError, "shared_action_weights"),
    (dict(local_variance_scales=[1.0, -3.0]), ValueError, r"local_variance_scales\[1\]"),
    (dict(local_variance_scales=[]), ValueError, "local_variance_scales"),
    (dict(local_variance_prior_width=-1.0), ValueError, "local_variance_prior_width"),
    (dict(exploration="optimistic"), TypeError, "exploration must be a real number, not str"),
    (dict(exploration=-1.0), ValueError, "exploration"),
    (dict(seed=2**64), ValueError, "seed = 18446744073709551616: must be < 2\\*\\*64"),
    (dict(action_min=[0.0] * 13, action_max=[1.0] * 13), ValueError, "at most 12"),
    (dict(action_max=[0.0]), ValueError, "action_max.*must be greater than action_min"),
    (dict(hidden_layers=[12]), TypeError, "unexpected keyword argument 'hidden_layers'"),
])
def test_kernel_q_learner_rejects_a_bad_config(keywords, error, message):
    with pytest.raises(error, match=message):
        fido.KernelQLearner(**{**REQUIRED, **keywords})


@pytest.mark.parametrize("missing", ["state_dims", "action_min", "action_max"])
def test_kernel_q_learner_needs_its_required_keywords(missing):
    keywords = {k: v for k, v in REQUIRED.items() if k != missing}
    with pytest.raises(TypeError, match=f"missing required keyword argument: '{missing}'"):
        fido.KernelQLearner(**keywords)
    with pytest.raises(TypeError):
        fido.KernelQLearner(1, [0.0], [1.0])


def test_action_grid_rejects_bad_arguments():
    with pytest.raises(ValueError, match="empty box"):
        fido.action_grid([1.0], [1.0], 3)
    with pytest.raises(TypeError, match="levels must be an int"):
        fido.action_grid([0.0], [1.0], 2.5)
    with pytest.raises(TypeError, match="action_min"):
        fido.action_grid("0", [1.0], 2)


def test_bad_model_data_raises_model_error(tmp_path):
    good = flash_learner().to_bytes()
    with pytest.raises(fido.ModelError, match="<memory>"):
        fido.ControlSystem.from_bytes(good[:-3])
    corrupted = bytearray(good)
    corrupted[len(corrupted) // 2] ^= 0x40
    with pytest.raises(fido.ModelError, match="<memory>"):
        fido.ControlSystem.from_bytes(corrupted)
    with pytest.raises(fido.ModelError):
        fido.DiscreteQLearner.from_bytes(good)  # another kind of model
    missing = tmp_path / "missing.fido"
    with pytest.raises(fido.ModelError, match="missing.fido"):
        fido.ControlSystem.load(missing)
    with pytest.raises(fido.ModelError):
        flash_learner().save(tmp_path / "no-such-folder" / "model.fido")
    with pytest.raises(TypeError):
        fido.ControlSystem.from_bytes("not bytes")
    kernel = kernel_flash_learner().to_bytes()
    with pytest.raises(fido.ModelError, match="<memory>"):
        fido.KernelQLearner.from_bytes(kernel[:-3])
    with pytest.raises(fido.ModelError):
        fido.KernelQLearner.from_bytes(good)  # a ControlSystem's model
    with pytest.raises(fido.ModelError):
        fido.ControlSystem.from_bytes(kernel)
    with pytest.raises(fido.ModelError, match="missing.fido"):
        fido.KernelQLearner.load(missing)
    with pytest.raises(fido.ModelError):
        kernel_flash_learner().save(tmp_path / "no-such-folder" / "model.fido")
    assert issubclass(fido.ModelError, Exception) and not issubclass(fido.ModelError, ValueError)
    assert fido.ModelError.__module__ == "fido"


def test_model_files_of_any_kind_reject_bad_data(tmp_path):
    for make in MAKERS.values():
        data = make().to_bytes()
        with pytest.raises(fido.ModelError, match="<memory>"):
            fido.learner_from_bytes(data[:-3])
        corrupted = bytearray(data)
        corrupted[len(corrupted) // 2] ^= 0x40
        with pytest.raises(fido.ModelError, match="<memory>"):
            fido.learner_from_bytes(corrupted)
    with pytest.raises(fido.ModelError, match="<memory>"):
        fido.learner_from_bytes(b"not a model")
    with pytest.raises(fido.ModelError, match="missing.fido"):
        fido.load_learner(tmp_path / "missing.fido")
    (tmp_path / "junk.fido").write_bytes(b"\0" * 64)
    with pytest.raises(fido.ModelError, match="junk.fido"):
        fido.load_learner(str(tmp_path / "junk.fido"))
    with pytest.raises(TypeError):
        fido.learner_from_bytes("not bytes")
    with pytest.raises(TypeError):
        fido.load_learner(None)

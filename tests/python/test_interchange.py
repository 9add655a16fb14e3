# A model saved from Python loads in C++ and the reverse, with identical greedy actions. The C++ side
# is model_tool (model_tool.cpp), whose path CTest passes in FIDO_MODEL_TOOL.
import os
import subprocess

import pytest

import fido
from conftest import discrete_flash_learner, flash_learner, greedy, kernel_flash_learner, train_flash

KINDS = {"control": (fido.ControlSystem, flash_learner), "discrete": (fido.DiscreteQLearner, discrete_flash_learner),
         "kernel": (fido.KernelQLearner, kernel_flash_learner)}


def model_tool(*args):
    tool = os.environ.get("FIDO_MODEL_TOOL")
    if not tool:
        pytest.fail("FIDO_MODEL_TOOL is not set: run this test through CTest")
    result = subprocess.run([tool, *map(str, args)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    return [float(line) for line in result.stdout.split()]


@pytest.mark.parametrize("kind", KINDS)
def test_a_model_saved_from_python_loads_in_cpp(kind, tmp_path):
    _, make = KINDS[kind]
    learner = train_flash(make(seed=21), env_seed=8, rewards=60)
    learner.save(tmp_path / "python.fido")
    cpp_greedy = model_tool("greedy", kind, tmp_path / "python.fido")
    assert len(cpp_greedy) == 11
    assert cpp_greedy == greedy(learner)


@pytest.mark.parametrize("kind", KINDS)
def test_a_model_saved_from_cpp_loads_in_python(kind, tmp_path):
    cls, _ = KINDS[kind]
    cpp_greedy = model_tool("train", kind, 21, 60, tmp_path / "cpp.fido")
    learner = cls.load(tmp_path / "cpp.fido")
    assert learner.stats().rewards == 60
    assert greedy(learner) == cpp_greedy
    # and through bytes, as a board that keeps the model in flash would hand it over
    assert greedy(cls.from_bytes((tmp_path / "cpp.fido").read_bytes())) == cpp_greedy
    # and as whatever kind the file holds
    opened = fido.load_learner(tmp_path / "cpp.fido")
    assert type(opened) is cls and greedy(opened) == cpp_greedy
    assert type(fido.learner_from_bytes((tmp_path / "cpp.fido").read_bytes())) is cls


@pytest.mark.parametrize("kind", ["control", "kernel"])
def test_the_same_seed_learns_the_same_in_python_and_cpp(kind, tmp_path):
    """Not a persistence check: a fresh learner and its config are the same object on both sides,
    so the untrained greedy policy agrees to the last bit."""
    _, make = KINDS[kind]
    cpp_greedy = model_tool("train", kind, 4, 0, tmp_path / "fresh.fido")
    assert greedy(make(seed=4)) == cpp_greedy
    assert (tmp_path / "fresh.fido").read_bytes() == make(seed=4).to_bytes()

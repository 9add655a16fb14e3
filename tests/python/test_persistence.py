# save/load, to_bytes/from_bytes, pickling and copying: each gives a learner that continues exactly
# as the original would have.
import copy
import pathlib
import pickle

import numpy as np
import pytest

import fido
from conftest import greedy, train_flash


def continue_both(a, b, steps=15):
    """Runs the same steps on two learners; returns the actions each chose."""
    actions = ([], [])
    for i in range(steps):
        light = (i * 0.37) % 1.0
        for learner, out in zip((a, b), actions):
            action = learner.choose_action([light])
            out.append(float(action[0]))
            learner.reward(1.0 - abs(action[0] - light), [light])
    return actions


def assert_same_learner(original, restored):
    assert type(restored) is type(original)
    assert restored.to_bytes() == original.to_bytes()
    assert greedy(restored) == greedy(original)
    first, second = continue_both(original, restored)
    assert first == second
    assert restored.to_bytes() == original.to_bytes()


@pytest.mark.parametrize("as_path", [str, pathlib.Path])
def test_save_and_load_continue_exactly(learner, tmp_path, as_path):
    path = as_path(tmp_path / "model.fido")
    learner.save(path)
    assert_same_learner(learner, type(learner).load(path))


@pytest.mark.parametrize("wrap", [bytes, bytearray, memoryview])
def test_bytes_round_trip(learner, wrap):
    data = learner.to_bytes()
    assert isinstance(data, bytes) and len(data) > 100
    assert_same_learner(learner, type(learner).from_bytes(wrap(data)))


def test_bytes_equal_the_saved_file(learner, tmp_path):
    learner.save(tmp_path / "model.fido")
    assert (tmp_path / "model.fido").read_bytes() == learner.to_bytes()


@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_pickling_round_trips(learner, protocol):
    restored = pickle.loads(pickle.dumps(learner, protocol=protocol))
    assert_same_learner(learner, restored)


def test_pickling_inside_other_objects(learner):
    box = {"robot": "dimmer", "learners": [learner, learner]}
    restored = pickle.loads(pickle.dumps(box))
    assert restored["learners"][0] is restored["learners"][1]  # pickle keeps identity
    assert restored["learners"][0].to_bytes() == learner.to_bytes()


@pytest.mark.parametrize("clone", [copy.copy, copy.deepcopy])
def test_copies_are_independent_clones(learner, clone):
    twin = clone(learner)
    assert twin is not learner
    assert_same_learner(learner, twin)
    before = learner.to_bytes()
    train_flash(twin, env_seed=99, rewards=5)
    assert learner.to_bytes() == before
    assert twin.to_bytes() != before


def test_deepcopy_of_a_container_clones_the_learners(learner):
    copies = copy.deepcopy([learner, {"again": learner}])
    assert copies[0] is copies[1]["again"] and copies[0] is not learner
    assert copies[0].to_bytes() == learner.to_bytes()


@pytest.mark.parametrize("open_any", [
    lambda path: fido.load_learner(path),
    lambda path: fido.load_learner(str(path)),
    lambda path: fido.learner_from_bytes(path.read_bytes()),
    lambda path: fido.learner_from_bytes(bytearray(path.read_bytes())),
], ids=["load_learner(Path)", "load_learner(str)", "learner_from_bytes(bytes)",
        "learner_from_bytes(bytearray)"])
def test_a_model_of_any_kind_opens_as_its_own_class(learner, tmp_path, open_any):
    path = tmp_path / "model.fido"
    learner.save(path)
    assert_same_learner(learner, open_any(path))  # the same class, and it continues exactly

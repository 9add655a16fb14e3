# reward() runs without the GIL, so a robot program's other threads keep running; calls on one
# learner from several threads are serialised, so they cannot corrupt it.
import sys
import threading

import pytest

import fido
from conftest import flash_learner, train_flash


@pytest.fixture
def long_switch_interval():
    """With a 100 s switch interval a thread keeps the GIL until it releases it itself."""
    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    yield
    sys.setswitchinterval(old)


def test_reward_releases_the_gil(long_switch_interval):
    # Heavy rewards (many replays, many wire steps), so that each call lasts milliseconds.
    learner = train_flash(flash_learner(replay_min=400, replay_max=400, wire_steps=50, architecture_search=False),
                          env_seed=1, rewards=5)
    entering = threading.Event()
    state = {"left": False}

    def robot_loop():
        entering.set()
        for _ in range(10):
            learner.choose_action([0.5])
            learner.reward(0.5, [0.5])
        state["left"] = True

    worker = threading.Thread(target=robot_loop)
    worker.start()
    assert entering.wait(timeout=30)
    # The worker held the GIL from entering.set() on; this thread runs now only because a
    # reward() call released it.
    ran_while_rewarding = not state["left"]
    worker.join(timeout=60)
    assert ran_while_rewarding
    assert learner.stats().rewards == 15


def test_learn_and_adapt_architecture_release_the_gil(long_switch_interval):
    learner = train_flash(flash_learner(replay_min=400, replay_max=400, wire_steps=50, architecture_search=False),
                          env_seed=1, rewards=40)
    for call in (lambda: learner.learn([0.2], [0.2], 1.0, [0.3]), learner.adapt_architecture):
        entering = threading.Event()
        state = {"left": False}

        def work():
            entering.set()
            for _ in range(10):
                call()
            state["left"] = True

        worker = threading.Thread(target=work)
        worker.start()
        assert entering.wait(timeout=30)
        ran_meanwhile = not state["left"]
        worker.join(timeout=120)
        assert ran_meanwhile


def test_calls_from_many_threads_are_serialised():
    learner = flash_learner()
    twin = flash_learner()
    errors = []
    steps = 150

    def trainer():
        try:
            for i in range(steps):
                light = (i * 0.61) % 1.0
                a = learner.choose_action([light])
                learner.learn([light], a, 1.0 - abs(a[0] - light), [light])
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    def watcher():
        try:
            for _ in range(600):
                learner.best_action([0.5])
                learner.stats()
                _ = learner.uncertainty, learner.temperature
                learner.to_bytes()
        except Exception as e:  # noqa: BLE001
            errors.append(e)

    threads = [threading.Thread(target=trainer)] + [threading.Thread(target=watcher) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not errors
    assert learner.stats().rewards == steps
    # The watchers changed nothing: the same steps on a learner alone give the same model.
    for i in range(steps):
        light = (i * 0.61) % 1.0
        a = twin.choose_action([light])
        twin.learn([light], a, 1.0 - abs(a[0] - light), [light])
    assert learner.to_bytes() == twin.to_bytes()

# reward() runs without the GIL, so a robot program's other threads keep running; calls on one
# learner from several threads are serialised, so they cannot corrupt it.
import sys
import threading

import pytest

import fido
from conftest import flash_learner, kernel_flash_learner, train_flash


@pytest.fixture
def long_switch_interval():
    """With a 100 s switch interval a thread keeps the GIL until it releases it itself."""
    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    yield
    sys.setswitchinterval(old)


def heavy_learner(rewards):
    """Heavy rewards (many replays, many wire steps), so that each call lasts milliseconds."""
    return train_flash(flash_learner(replay_min=400, replay_max=400, wire_steps=50,
                                     architecture_search=False), env_seed=1, rewards=rewards)


def heavy_kernel_learner(rewards):
    """A kernel learner whose every reward refreshes many targets over a large memory."""
    return train_flash(kernel_flash_learner(memory_capacity=512, targets_per_reward=64, search_points=256),
                       env_seed=1, rewards=rewards)


def runs_meanwhile(work, repeat=1):
    """Whether this thread ran while another ran work(), up to `repeat` times (it stops once this
    thread has run). With the long switch interval the worker holds the GIL from entering.set() on,
    so this thread runs before the worker is done only if a call in work() released the GIL. A
    released GIL is not always taken at once (on a loaded machine this thread may not be scheduled
    before the worker takes it back), so the positive checks repeat the work."""
    entering = threading.Event()
    state = {"left": False, "seen": False}

    def worker_body():
        entering.set()
        for _ in range(repeat):
            work()
            if state["seen"]:
                break
        state["left"] = True

    worker = threading.Thread(target=worker_body)
    worker.start()
    assert entering.wait(timeout=30)
    ran = not state["left"]
    state["seen"] = True
    worker.join(timeout=120)
    return ran


def test_reward_releases_the_gil(long_switch_interval):
    learner = heavy_learner(5)

    def robot_loop():
        for _ in range(10):
            learner.choose_action([0.5])
            learner.reward(0.5, [0.5])

    assert runs_meanwhile(robot_loop, repeat=20)
    rewards = learner.stats().rewards
    assert rewards >= 15 and (rewards - 5) % 10 == 0


def test_kernel_reward_and_learn_release_the_gil(long_switch_interval):
    learner = heavy_kernel_learner(60)

    def robot_loop():
        for _ in range(10):
            learner.choose_action([0.5])
            learner.reward(0.5, [0.5])

    assert runs_meanwhile(robot_loop, repeat=20)
    after_loop = learner.stats().rewards
    assert after_loop >= 70 and (after_loop - 60) % 10 == 0
    assert runs_meanwhile(lambda: [learner.learn([0.2], [0.2], 1.0, [0.3]) for _ in range(10)], repeat=20)
    rewards = learner.stats().rewards
    assert rewards >= after_loop + 10 and (rewards - after_loop) % 10 == 0


def test_learn_and_adapt_architecture_release_the_gil(long_switch_interval):
    learner = heavy_learner(40)
    assert runs_meanwhile(lambda: [learner.learn([0.2], [0.2], 1.0, [0.3]) for _ in range(10)], repeat=20)
    assert runs_meanwhile(lambda: [learner.adapt_architecture() for _ in range(10)], repeat=20)


def test_a_call_that_holds_the_gil_is_detected(long_switch_interval):
    """The check itself can fail: best_action() keeps the GIL, and so does pure Python."""
    learner = heavy_learner(5)
    assert not runs_meanwhile(lambda: [learner.best_action([0.5]) for _ in range(2000)])
    kernel = heavy_kernel_learner(20)
    assert not runs_meanwhile(lambda: [kernel.best_action([0.5]) for _ in range(50)])
    assert not runs_meanwhile(lambda: sum(range(2_000_000)))


@pytest.mark.parametrize("make", [flash_learner, kernel_flash_learner])
def test_calls_from_many_threads_are_serialised(make):
    learner = make()
    twin = make()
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
                _ = learner.uncertainty, learner.config
                if isinstance(learner, fido.ControlSystem):
                    _ = learner.temperature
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

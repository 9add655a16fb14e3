# A Python training loop on Flash learns within the C++ learning test's bound
# (tests/rl/learning_test.cpp, FidoLearnsFlashWithin150RewardsFor95Of100Seeds): at least 95 of 100
# seeds reach docs/benchmark.md's Flash predicate (greedy error <= 0.1) within 150 rewards. The
# light comes from Python's random.Random, so the runs are not the C++ test's, only the bar is.
# The kernel learner is the learner for few rewards: over 10 seeds its median is loosely bounded
# (tests/bench/kernel_learning_test.cpp asks a median <= 12 of 40 seeds by the benchmark's protocol).
import random
import statistics

from conftest import flash_learner, kernel_flash_learner


def flash_iterations(learner, env_seed, cap):
    env = random.Random(env_seed)
    light = env.random()
    for iteration in range(1, cap + 1):
        brightness = learner.choose_action([light])[0]
        reward = 1.0 - abs(brightness - light)
        light = env.random()
        learner.reward(reward, [light])
        error = sum(abs(learner.best_action([k / 10])[0] - k / 10) for k in range(11)) / 11
        if error <= 0.1:
            return iteration
    return None


def test_python_loop_learns_flash_within_150_rewards_for_95_of_100_seeds():
    iterations = [flash_iterations(flash_learner(seed=seed), 2000 + seed, 150) for seed in range(1, 101)]
    solved = sum(i is not None for i in iterations)
    median = statistics.median(i if i is not None else 151 for i in iterations)
    print(f"flash from Python: {solved}/100 solved within 150, median {median}")
    assert solved >= 95


def test_kernel_learner_learns_flash_in_few_rewards():
    iterations = [flash_iterations(kernel_flash_learner(seed=seed), 2000 + seed, 150) for seed in range(1, 11)]
    solved = sum(i is not None for i in iterations)
    median = statistics.median(i if i is not None else 151 for i in iterations)
    print(f"flash from Python, kernel learner: {solved}/10 solved within 150, median {median}: {iterations}")
    assert solved >= 9
    assert median <= 15

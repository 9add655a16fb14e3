// Small learning tasks for the learning tests: each runs one seeded learner and reports whether
// (or when) its greedy policy solved the task. The environment has its own Rng, so a learner's
// seed changes only the learner.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <fido/fido.h>

namespace fido::testing {

// The original Fido's test: state s ∈ {0, 1}, action in [0, 1], reward (1 - 2|a - s|) / 3.
// After `rewards` rewards, the greedy action must be within 0.2 of s for both states.
inline bool learns_binary_task(Learner& learner, std::uint64_t env_seed, int rewards) {
  Rng env(env_seed);
  double s = env.coin() ? 1.0 : 0.0;
  for (int i = 0; i < rewards; ++i) {
    const double a = learner.choose_action({s})[0];
    const double r = (1.0 - 2.0 * std::abs(a - s)) / 3.0;
    s = env.coin() ? 1.0 : 0.0;
    learner.reward(r, {s});
  }
  return std::abs(learner.best_action({0.0})[0]) <= 0.2 &&
         std::abs(learner.best_action({1.0})[0] - 1.0) <= 0.2;
}

// Mean greedy error |b(v) - v| over v = 0, 0.1, ..., 1 (docs/benchmark.md's Flash predicate).
inline double flash_error(const Learner& learner) {
  double error = 0;
  for (int i = 0; i <= 10; ++i) {
    const double v = i / 10.0;
    error += std::abs(learner.best_action({v})[0] - v) / 11.0;
  }
  return error;
}

// Flash: light v ~ U[0,1], brightness b in [0,1], reward 1 - |b - target(v)| where target is v,
// or 1 - v when `inverted`. Returns the reward iteration at which the greedy policy first meets
// the predicate (error <= 0.1), or nothing within `cap`.
inline std::optional<int> flash_iterations(Learner& learner, std::uint64_t env_seed, int cap,
                                           bool inverted = false) {
  Rng env(env_seed);
  double v = env.uniform();
  for (int i = 1; i <= cap; ++i) {
    const double b = learner.choose_action({v})[0];
    const double target = inverted ? 1.0 - v : v;
    const double r = 1.0 - std::abs(b - target);
    v = env.uniform();
    learner.reward(r, {v});
    double error = 0;
    for (int k = 0; k <= 10; ++k) {
      const double x = k / 10.0;
      error += std::abs(learner.best_action({x})[0] - (inverted ? 1.0 - x : x)) / 11.0;
    }
    if (error <= 0.1) return i;
  }
  return std::nullopt;
}

// Float (docs/benchmark.md): a holonomic robot sees the unit vector to a target placed up to 768 px
// away and commands a velocity in [-30, 30]^2 px/step; reward (d_before - d_after) / 42.43; a
// trial ends within 60 px. Solved when the greedy policy reaches 9 of 10 fixed evaluation targets
// within 60 steps. Returns the reward iteration at which it first is, or nothing within `cap`.
inline std::optional<int> float_iterations(Learner& learner, std::uint64_t env_seed, int cap) {
  struct Point {
    double x, y;
  };
  auto place = [](Rng& rng) {
    Point t{};
    do {
      const double angle = rng.uniform(0.0, 6.283185307179586);
      const double radius = 768.0 * std::sqrt(rng.uniform());
      t = {radius * std::cos(angle), radius * std::sin(angle)};
    } while (std::hypot(t.x, t.y) < 60.0);
    return t;
  };
  auto sense = [](Point robot, Point target) {
    const double dx = target.x - robot.x, dy = target.y - robot.y, d = std::hypot(dx, dy);
    return std::vector<double>{dx / d, dy / d};
  };
  Rng env(env_seed), evaluation(12345);
  std::vector<Point> tests;
  for (int i = 0; i < 10; ++i) tests.push_back(place(evaluation));
  Point robot{0, 0}, target = place(env);
  for (int i = 1; i <= cap; ++i) {
    const std::vector<double> a = learner.choose_action(sense(robot, target));
    const double before = std::hypot(target.x - robot.x, target.y - robot.y);
    robot = {robot.x + a[0], robot.y + a[1]};
    const double after = std::hypot(target.x - robot.x, target.y - robot.y);
    if (after <= 60.0) robot = {0, 0}, target = place(env);
    learner.reward((before - after) / 42.43, sense(robot, target));
    int reached = 0;
    for (const Point& t : tests) {
      Point r{0, 0};
      for (int step = 0; step < 60; ++step) {
        const std::vector<double> b = learner.best_action(sense(r, t));
        r = {r.x + b[0], r.y + b[1]};
        if (std::hypot(t.x - r.x, t.y - r.y) <= 60.0) {
          ++reached;
          break;
        }
      }
    }
    if (reached >= 9) return i;
  }
  return std::nullopt;
}

}  // namespace fido::testing

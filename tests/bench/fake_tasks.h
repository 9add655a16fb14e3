// Small fake tasks and a fake learner for the bench tests, so that they depend only on the Task
// interface (include/fido/sim/task.h), not on the real simulated tasks.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fido/bench/bench.h"
#include "fido/learner.h"
#include "fido/rng.h"
#include "fido/sim/task.h"

namespace fido::bench::testing {

// "Copy the state": state [v], v ~ U[0, 1] drawn fresh each step; action [b] in [0, 1]; reward
// 1 - |b - v|. Solved when the greedy action is within 0.15 of v at v = 0.1, 0.5, 0.9.
class CopyTask final : public sim::Task {
 public:
  CopyTask() : spec_{"copy", 1, {0.0}, {1.0}, 1, {}} {}
  const sim::TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override {
    rng_.reseed(seed);
    v_ = rng_.uniform();
    trials_ = 0;
  }
  std::vector<double> observe() const override { return {v_}; }
  double step(std::span<const double> action) override {
    if (action.size() != 1 || !std::isfinite(action[0])) {
      throw std::invalid_argument("CopyTask::step: bad action");
    }
    const double reward = 1.0 - std::abs(action[0] - v_);
    v_ = rng_.uniform();
    ++trials_;
    return reward;
  }
  bool solved(const Learner& learner) const override {
    for (double v : {0.1, 0.5, 0.9}) {
      if (std::abs(learner.best_action({v})[0] - v) > 0.15) return false;
    }
    return true;
  }
  std::uint64_t trials_completed() const override { return trials_; }

 private:
  sim::TaskSpec spec_;
  Rng rng_{0};
  double v_ = 0.0;
  std::uint64_t trials_ = 0;
};

// Solved exactly from step solve_at(seed) on (never when it returns 0). The state is [steps / 1000],
// so a test can see which state each call got. Counts every call.
class ScriptedTask final : public sim::Task {
 public:
  using SolveAt = std::function<std::size_t(std::uint64_t seed)>;
  explicit ScriptedTask(SolveAt solve_at)
      : spec_{"scripted", 1, {0.0}, {1.0}, 1, {}}, solve_at_(solve_at) {}

  const sim::TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override {
    seed_ = seed;
    steps_ = 0;
    ++resets;
  }
  std::vector<double> observe() const override { return {static_cast<double>(steps_) / 1000.0}; }
  double step(std::span<const double> action) override {
    if (action.size() != 1) throw std::invalid_argument("ScriptedTask::step: bad action");
    ++steps_;
    return 0.5;
  }
  bool solved(const Learner&) const override {
    ++solved_calls;
    if (solved_delay_us > 0) busy_wait_us(solved_delay_us);
    const std::size_t at = solve_at_(seed_);
    return at != 0 && steps_ >= at;
  }
  std::uint64_t trials_completed() const override { return 0; }

  std::uint64_t seed() const { return seed_; }
  std::size_t steps() const { return steps_; }
  // The protocol takes this many actions per reward iteration.
  void set_actions_per_reward(std::size_t k) { spec_.actions_per_reward = k; }
  int resets = 0;
  mutable int solved_calls = 0;
  double solved_delay_us = 0.0;  // solved() takes this long (its cost must not be counted)

 private:
  static void busy_wait_us(double us) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double, std::micro>(us);
    while (std::chrono::steady_clock::now() < end) {
    }
  }

  sim::TaskSpec spec_;
  SolveAt solve_at_;
  std::uint64_t seed_ = 0;
  std::size_t steps_ = 0;
};

// Records what the protocol passes it; always acts 0.5.
class RecordingLearner final : public Learner {
 public:
  using Learner::best_action;
  using Learner::choose_action;
  using Learner::reward;
  std::vector<double> choose_action(std::span<const double> state) override {
    chosen_states.emplace_back(state.begin(), state.end());
    calls.push_back("choose");
    return {0.5};
  }
  std::vector<double> best_action(std::span<const double>) const override { return {0.5}; }
  void reward(double r, std::span<const double> new_state) override {
    rewards.push_back(r);
    rewarded_states.emplace_back(new_state.begin(), new_state.end());
    calls.push_back("reward");
  }
  void reset() override {}
  LearnerStats stats() const override { return {}; }

  std::vector<std::vector<double>> chosen_states, rewarded_states;
  std::vector<double> rewards;
  std::vector<std::string> calls;
};

// The scripted task's schedule in the registry: seed s is solved at step (s % 7) + 1, except
// every seed divisible by 5, which is never solved.
inline std::size_t default_solve_at(std::uint64_t seed) {
  return seed % 5 == 0 ? 0 : static_cast<std::size_t>(seed % 7) + 1;
}

// A task that starts from a trained learner: its pretraining_task() is a ScriptedTask solved at
// step pretrain_solve_at (never when 0); the task itself is a ScriptedTask solved at solve_at.
class PretrainedTask final : public sim::Task {
 public:
  PretrainedTask(std::size_t pretrain_solve_at, std::size_t solve_at)
      : pretrain_solve_at_(pretrain_solve_at),
        counted_([solve_at](std::uint64_t) { return solve_at; }) {
    spec_ = counted_.spec();
    spec_.name = "pretrained";
  }
  const sim::TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override { counted_.reset(seed); }
  std::vector<double> observe() const override { return counted_.observe(); }
  double step(std::span<const double> action) override { return counted_.step(action); }
  bool solved(const Learner& learner) const override { return counted_.solved(learner); }
  std::uint64_t trials_completed() const override { return 0; }
  std::unique_ptr<sim::Task> pretraining_task() const override {
    const std::size_t at = pretrain_solve_at_;
    return std::make_unique<ScriptedTask>([at](std::uint64_t) { return at; });
  }
  const ScriptedTask& counted() const { return counted_; }

 private:
  std::size_t pretrain_solve_at_;
  ScriptedTask counted_;
  sim::TaskSpec spec_;
};

inline std::vector<std::string> fake_task_names() { return {"copy", "scripted"}; }

inline std::unique_ptr<sim::Task> make_fake_task(std::string_view name) {
  if (name == "copy") return std::make_unique<CopyTask>();
  if (name == "scripted") return std::make_unique<ScriptedTask>(default_solve_at);
  if (name == "pretrained") return std::make_unique<PretrainedTask>(4, 3);
  throw std::invalid_argument("make_fake_task: unknown task " + std::string(name));
}

}  // namespace fido::bench::testing

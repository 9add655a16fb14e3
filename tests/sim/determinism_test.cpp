// The whole simulation hashed (Box2D's determinism test): a seeded random policy drives each body
// for 1000 steps; the same seeds must give bit-identical trajectories and readings.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <vector>

#include "fido/rng.h"
#include "fido/sim/benchmark_tasks.h"
#include "fido/sim/simulator.h"
#include "fido/sim/task.h"

namespace fido::sim {
namespace {

// FNV-1a over the bytes of doubles' bit patterns.
class Fnv {
 public:
  void add(double value) {
    const auto bits = std::bit_cast<std::uint64_t>(value);
    for (int i = 0; i < 8; ++i) {
      hash_ ^= (bits >> (8 * i)) & 0xFF;
      hash_ *= 0x100000001B3ULL;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xCBF29CE484222325ULL;
};

std::uint64_t trajectory_hash(BodyKind kind, std::uint64_t seed, bool limits) {
  SimulatorConfig config;
  config.body.kind = kind;
  if (limits) config.body.limits = {4.0, 0.05};
  config.sensor_noise = 0.01;
  Simulator sim(config, seed);
  sim.world().beacon = {{300.0, 200.0}, 1.0, 50.0, true};
  sim.world().line = {{0.0, -100.0}, 0.3, true};
  Rng policy(seed ^ 0xABCDEF);
  std::vector<double> motors(sim.body().motor_count());
  Fnv fnv;
  for (int t = 0; t < 1000; ++t) {
    for (double& m : motors) m = policy.uniform(-1.0, 1.0);
    sim.step(motors);
    const Pose& p = sim.world().robot;
    fnv.add(p.position.x);
    fnv.add(p.position.y);
    fnv.add(p.heading);
    const SensorReadings r = sim.sense();
    fnv.add(r.beacon.x);
    fnv.add(r.line.signed_distance);
    fnv.add(r.imu.gyro);
  }
  return fnv.value();
}

TEST(Determinism, SeededTrajectoriesHashTheSame) {
  for (BodyKind kind : {BodyKind::holonomic, BodyKind::differential, BodyKind::kiwi}) {
    for (bool limits : {false, true}) {
      const std::uint64_t a = trajectory_hash(kind, 42, limits);
      EXPECT_EQ(a, trajectory_hash(kind, 42, limits));
      EXPECT_NE(a, trajectory_hash(kind, 43, limits));
    }
  }
}

std::uint64_t task_hash(const std::string& name, std::uint64_t seed, const Learner* evaluate) {
  const auto task = make_task(name);
  task->reset(seed);
  Rng policy(seed + 99);
  Fnv fnv;
  std::vector<double> action(task->spec().action_min.size());
  for (int t = 0; t < 500; ++t) {
    for (std::size_t i = 0; i < action.size(); ++i) {
      action[i] = policy.uniform(task->spec().action_min[i], task->spec().action_max[i]);
    }
    fnv.add(task->step(action));
    for (double s : task->observe()) fnv.add(s);
    if (evaluate != nullptr) (void)task->solved(*evaluate);
  }
  fnv.add(static_cast<double>(task->trials_completed()));
  return fnv.value();
}

// A learner that answers the middle of the box, for the solved() calls.
class Middle final : public Learner {
 public:
  explicit Middle(std::size_t dims) : dims_(dims) {}
  std::vector<double> choose_action(std::span<const double> s) override { return best_action(s); }
  std::vector<double> best_action(std::span<const double>) const override {
    return std::vector<double>(dims_, 0.5);
  }
  void reward(double, std::span<const double>) override {}
  void reset() override {}
  LearnerStats stats() const override { return {}; }

 private:
  std::size_t dims_;
};

TEST(Determinism, TasksAreSeededAndEvaluationLeavesTheRunAlone) {
  for (const std::string& name : task_names()) {
    const Middle middle(make_task(name)->spec().action_min.size());
    const std::uint64_t a = task_hash(name, 5, nullptr);
    EXPECT_EQ(a, task_hash(name, 5, nullptr)) << name;
    EXPECT_EQ(a, task_hash(name, 5, &middle)) << name;  // solved() changes nothing
    EXPECT_NE(a, task_hash(name, 6, nullptr)) << name;
  }
}

}  // namespace
}  // namespace fido::sim

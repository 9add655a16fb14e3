// The five benchmark tasks of docs/benchmark.md as concrete Tasks (task.h), with the extra access a
// test, a display or a taskmaster needs: the world to render, and placements set by hand.
// make_task() returns these; code that only runs the benchmark needs only task.h.
//
// Every task keeps its world in a World (world.h) so that render_svg() can draw a run, and draws
// its placements from an Rng seeded by reset(). Its solved predicate replays fixed evaluation
// placements drawn once, at construction, from kEvaluationSeed, so they are the same for every
// run and every call, and evaluation touches neither the run's Rng nor the world.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "fido/learner.h"
#include "fido/rng.h"
#include "fido/sim/geometry.h"
#include "fido/sim/task.h"
#include "fido/sim/trial_window.h"
#include "fido/sim/world.h"

namespace fido::sim {

// The evaluation seed of every task's solved predicate: a constant, independent of run seeds.
inline constexpr std::uint64_t kEvaluationSeed = 0x5EED;
// Solved predicates of float, drive, line and noisy-line: from kEvaluationPlacements placements
// the greedy policy must succeed in at least kEvaluationSuccesses.
inline constexpr std::size_t kEvaluationPlacements = 10;
inline constexpr std::size_t kEvaluationSuccesses = 9;

// Differential drive as docs/benchmark.md fixes it: wheel speed 30·command px/step, wheelbase
// 80 px.
inline constexpr double kWheelSpeed = 30.0;  // px/step at command 1
inline constexpr double kWheelbase = 80.0;   // px

// flash: state [v], light intensity v ~ U[0,1] drawn fresh each iteration; action [b], LED
// brightness in [0,1]; reward 1 - |b - v|; no trial end. Solved when the mean of |b(v) - v| over
// v = 0, 0.1, ..., 1 is <= 0.1 (b clamped into [0,1], as step() applies it).
class FlashTask final : public Task {
 public:
  FlashTask();
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return 0; }

  // The light intensity the learner sees now, and a way to set it by hand.
  double light() const { return world_.ambient_light; }
  void set_light(double intensity);
  const World& world() const { return world_; }
  const World* scene() const override { return &world_; }
  SceneView scene_view() const override { return {{0.0, 0.0}, 200.0, true, {}, {}, {}}; }

 private:
  TaskSpec spec_;
  World world_;
  Rng rng_;
};

// float: holonomic robot, state [dx/d, dy/d] (unit vector to the target, world frame), action
// [vx, vy] in [-30,30]² px/step, reward (d_before - d_after)/42.43, trial ends at d <= 60, then
// the robot returns to the origin and a new target is drawn. Solved when from 10 evaluation
// placements it reaches d <= 60 within 60 steps in >= 9.
class FloatTask final : public Task {
 public:
  FloatTask();
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  // Starts a trial with the robot and the target placed by hand.
  void place(Vec2 robot, Vec2 target);
  // Moves the target mid-trial (a person dragging it); the robot and the trial go on. Throws
  // std::invalid_argument for a non-finite position.
  void move_target(Vec2 target);
  double distance() const;
  const World& world() const { return world_; }
  const World* scene() const override { return &world_; }
  SceneView scene_view() const override { return {{}, 800.0, false, {}, {}, {"target"}}; }
  bool move_object(std::string_view object, Vec2 position) override;

 private:
  void start_trial();

  TaskSpec spec_;
  World world_;
  Rng rng_;
  std::uint64_t trials_ = 0;
  std::array<Vec2, kEvaluationPlacements> evaluation_targets_{};  // robot at the origin
};

// drive: differential drive, state [cos φ, sin φ] (bearing φ of the target in the robot's frame),
// action [ml, mr] in [-1,1]², reward (d_before - d_after)/30, trial ends at d <= 60, then the
// robot returns to the origin with a new heading and a new target is drawn. Solved when from 10
// evaluation placements it reaches d <= 60 within 80 steps in >= 9.
class DriveTask final : public Task {
 public:
  DriveTask();
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  void place(const Pose& robot, Vec2 target);
  // Moves the target mid-trial (a person dragging it); the robot and the trial go on. Throws
  // std::invalid_argument for a non-finite position.
  void move_target(Vec2 target);
  double distance() const;
  const World& world() const { return world_; }
  const World* scene() const override { return &world_; }
  SceneView scene_view() const override { return {{}, 800.0, false, {}, {}, {"target"}}; }
  bool move_object(std::string_view object, Vec2 position) override;

  struct Placement {
    Pose robot;
    Vec2 target;
  };

 private:
  void start_trial();

  TaskSpec spec_;
  World world_;
  Rng rng_;
  std::uint64_t trials_ = 0;
  std::array<Placement, kEvaluationPlacements> evaluation_placements_{};
};

// line and noisy-line: differential drive, the line is the x-axis with direction +x. State
// [clamp(s/150,-1,1), cos ψ, sin ψ] (s: signed distance, > 0 above the line; ψ: heading relative
// to +x), noisy-line appends one U[-1,1] value drawn every step. Action [ml, mr] in [-1,1]².
// Reward 0.5·(|s_before| - |s_after|)/30 + 0.5·progress/30, progress = displacement along +x.
// A trial ends when |s| <= 60 after each of the last 10 steps and the mean progress over those
// 10 steps is >= 10 px/step (moving forward). A placement puts the robot at x = 0, a signed offset
// drawn uniformly from ±[100, 300] px, heading uniform in (-pi, pi]. Solved when from 10
// evaluation placements the trial ends within 80 steps in >= 9; noisy-line's evaluation inputs
// come from evaluation Rngs of its own.
class LineTask final : public Task {
 public:
  static constexpr std::size_t kWindow = TrialWindow::kSteps;  // steps in the trial-end window

  explicit LineTask(bool noisy);
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  bool noisy() const { return noisy_; }
  // Starts a trial with the robot placed by hand (the window starts empty).
  void place(const Pose& robot);
  const World& world() const { return world_; }
  const World* scene() const override { return &world_; }
  // The line is the x-axis and the robot drives along it: follow the robot in x.
  SceneView scene_view() const override {
    return {{world_.robot.position.x, 0.0}, 400.0, false, {}, {}, {}};
  }

  // The trial-end test's memory: the last kWindow steps, band 60 px, mean progress 10 px/step.
  using Window = TrialWindow;

 private:
  void start_trial();

  bool noisy_;
  TaskSpec spec_;
  World world_;
  Rng rng_;
  Window window_;
  double noise_ = 0.0;  // noisy-line's extra input now
  std::uint64_t trials_ = 0;
  std::array<Pose, kEvaluationPlacements> evaluation_placements_{};
};

}  // namespace fido::sim

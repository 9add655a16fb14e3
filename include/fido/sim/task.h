// A benchmark task and its taskmaster (docs/benchmark.md): the simulated world a learner acts in,
// the reward it is given, and the solved predicate that tests the learner's greedy policy.
//
// A Task is deterministic from its seed. The benchmark protocol drives it as:
//   if (auto first = task.pretraining_task())   // only tasks that start from a trained learner
//     train `learner` on *first by the loop below (same seed, same cap), not counted
//   task.reset(seed_of_run);
//   for iteration = 1..cap:
//     repeat spec().actions_per_reward times:
//       a = learner.choose_action(task.observe());
//       r = task.step(a);                  // applies a; restarts the trial itself when it ends
//     learner.reward(r, task.observe());   // the last action's reward, the state after it
//     if (task.solved(learner)) -> iterations = iteration
// solved() evaluates only learner.best_action() (const) on scenarios drawn from a fixed evaluation
// seed of the task's own, so it changes neither the learner nor the task.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/learner.h"
#include "fido/sim/geometry.h"

namespace fido::sim {

struct World;
struct ArmScene;

// The part of a task's world worth showing a person (the training page), in world px, and the
// body to draw there.
struct SceneView {
  Vec2 centre{};
  double radius = 800.0;
  bool shows_light = false;  // the ambient light is part of the task (flash)
  // A body other than the differential drive: the wheels' mounting angles around the centre (rad,
  // robot frame; Thing Two's three at kKiwiWheelAngles), and which of them are plugged in.
  std::vector<double> wheel_angles;
  std::vector<bool> wheels_plugged;
  // The objects a person may drag (move_object's names).
  std::vector<std::string> draggable;
};

// Where the paper reports a task (its Tables 3-5 for the hardware tasks), for the benchmark's
// tables. Empty table: the paper has no row for it (the simulated tasks, whose Table 1 and 2 the
// benchmark prints in their own layout, and control rows such as a fresh learner on the limping
// robot).
struct PaperRow {
  std::string table;               // "Table 4: Thing Two"
  std::string task;                // the paper's name for the task, "Limping Line Following"
  std::optional<double> iterations;    // median learning iterations
  std::optional<double> action_ms;     // mean action selection time, ms
  std::optional<double> training_ms;   // mean training time per iteration, ms
};

struct TaskSpec {
  std::string name;
  std::size_t state_dims = 0;
  std::vector<double> action_min, action_max;
  // Actions the learner takes per reward iteration: the taskmaster rewards only the last of them
  // (drive-to-point: 4, as the paper's §5.2.1 "every fourth action"). >= 1.
  std::size_t actions_per_reward = 1;
  PaperRow paper;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskSpec& spec() const = 0;
  // Starts a new run: the world's random placements are drawn from `seed`.
  virtual void reset(std::uint64_t seed) = 0;
  // The learner's input now (spec().state_dims values).
  virtual std::vector<double> observe() const = 0;
  // Applies `action` (spec's box; out-of-box values are clamped) for one step and returns the
  // reward for it. When the trial ends, a new placement starts (the learner keeps learning).
  // Throws std::invalid_argument for a wrong action size or a non-finite value.
  virtual double step(std::span<const double> action) = 0;
  // docs/benchmark.md's solved predicate for this task, on the greedy policy.
  virtual bool solved(const Learner& learner) const = 0;
  // Trials completed since reset() (for reports).
  virtual std::uint64_t trials_completed() const = 0;
  // A task that starts from a learner already trained on another task returns a fresh instance of
  // that task here (limping-line-following: line-following on the same robot, before a wheel is
  // unplugged). The benchmark first trains the learner on it by the same protocol, with the same
  // seed and cap, until it is solved or the cap is reached; those rewards are not counted. nullptr
  // (the default): the learner starts fresh.
  virtual std::unique_ptr<Task> pretraining_task() const { return nullptr; }

  // For a viewer: the world now, or nullptr for a task without one to draw (the default).
  virtual const World* scene() const { return nullptr; }
  // For a viewer of a robot without a World (Thing Three, the arm): fills `scene` (arm_scene.h)
  // with the arm now, reusing its storage, and returns true; false for a task without an arm to
  // draw (the default).
  virtual bool arm_scene(ArmScene& scene) const {
    (void)scene;
    return false;
  }
  // The region of scene() (or of arm_scene(), from above) worth showing now.
  virtual SceneView scene_view() const { return {}; }
  // Moves the object a person may drag ("target"; "beacon" names it too where the beacon marks
  // the target; "ball"; "line": a point the line passes through, its direction kept), mid-trial.
  // For the arm, `position` is seen from above. Returns false when the task has no such object
  // (the default). Throws std::invalid_argument for a non-finite position.
  virtual bool move_object(std::string_view object, Vec2 position) {
    (void)object;
    (void)position;
    return false;
  }
  // Unplugs motor `motor` (0-based) of the task's robot: its command is ignored from now on until
  // the next reset() (the limping robot of docs/hardware-tasks.md, by hand). Returns false when the
  // robot has no motors to unplug (the default). Throws std::out_of_range for a motor it lacks.
  virtual bool unplug_motor(std::size_t motor) {
    (void)motor;
    return false;
  }
};

// The benchmark's suites, in order: "simulated" (docs/benchmark.md's five tasks) and "hardware"
// (the paper's three robots, docs/hardware-tasks.md).
struct TaskSuite {
  std::string name;
  std::vector<std::string> tasks;
};
std::vector<TaskSuite> task_suites();

// Every task of every suite, in suite order: "flash", "float", "drive", "line", "noisy-line",
// then the hardware tasks. Throws std::invalid_argument for another name, listing the valid ones.
std::unique_ptr<Task> make_task(std::string_view name);
std::vector<std::string> task_names();

}  // namespace fido::sim

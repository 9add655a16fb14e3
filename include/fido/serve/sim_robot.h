// The built-in simulated robot: one of the benchmark tasks (sim/task.h) behind the Robot interface,
// with its taskmaster's reward and, for a task that has one, its world for the training page. The
// target (and the beacon, which marks it) can be moved while the robot runs.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/serve/robot.h"
#include "fido/sim/arm_scene.h"
#include "fido/sim/geometry.h"
#include "fido/sim/task.h"
#include "fido/sim/world.h"

namespace fido::serve {

class SimRobot final : public Robot {
 public:
  // `task`: a name of sim::task_names(); throws std::invalid_argument for another. The task's
  // placements are drawn from `seed`.
  SimRobot(std::string_view task, std::uint64_t seed);
  ~SimRobot() override;

  const RobotSpec& spec() const override { return spec_; }
  std::vector<double> sense() override;
  void act(std::span<const double> action) override;
  void stop() noexcept override;
  std::optional<double> taskmaster_reward() const override { return last_reward_; }
  void restart() override;

  const std::string& task_name() const { return spec_task_; }
  // The task's world now, with the beacon placed on the target in the tasks that have one (the
  // robot's bearing sensor reads it); nullptr for a task without a world to draw.
  const sim::World* scene() const override;
  // Thing Three's tasks: the arm now; nullptr for the others.
  const sim::ArmScene* arm_scene() const override;
  std::string scene_name() const override { return spec_task_; }
  sim::SceneView scene_view() const override { return task_->scene_view(); }
  // Moves one of scene_view().draggable ("target" and "beacon" are the same point here) to
  // `position`. Returns false when this task has no such object. Throws std::invalid_argument for
  // a non-finite position.
  bool move_object(std::string_view object, sim::Vec2 position) override;
  bool unplug_motor(std::size_t motor) override;

 private:
  void refresh_world();

  std::unique_ptr<sim::Task> task_;
  RobotSpec spec_;
  std::string spec_task_;
  std::uint64_t seed_;
  sim::World world_;
  bool has_scene_ = false;
  sim::ArmScene arm_;
  bool has_arm_ = false;
  std::optional<double> last_reward_;
};

}  // namespace fido::serve

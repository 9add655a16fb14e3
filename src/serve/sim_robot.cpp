#include "fido/serve/sim_robot.h"

#include <stdexcept>

namespace fido::serve {

SimRobot::SimRobot(std::string_view task, std::uint64_t seed)
    : task_(sim::make_task(task)), spec_task_(task), seed_(seed) {
  const sim::TaskSpec& t = task_->spec();
  spec_.name = "sim";
  spec_.transport = "sim";
  spec_.sensor_dims = t.state_dims;
  spec_.action_min = t.action_min;
  spec_.action_max = t.action_max;
  // Motors at rest; for flash, the LED off.
  spec_.stop_action.assign(t.action_min.size(), 0.0);
  spec_.has_taskmaster = true;
  spec_.actions_per_reward = t.actions_per_reward;
  // The tasks' inputs are the learner's own: named by position, in the range they are clamped to.
  for (std::size_t i = 0; i < t.state_dims; ++i) {
    spec_.sensors.push_back({"s" + std::to_string(i + 1), -1.0, 1.0, 0.0});
  }
  for (std::size_t i = 0; i < t.action_min.size(); ++i) {
    spec_.actuators.push_back({"a" + std::to_string(i + 1), t.action_min[i], t.action_max[i],
                               spec_.stop_action[i]});
  }
  restart();
}

SimRobot::~SimRobot() = default;

void SimRobot::restart() {
  task_->reset(seed_);
  last_reward_.reset();
  refresh_world();
}

std::vector<double> SimRobot::sense() { return task_->observe(); }

void SimRobot::act(std::span<const double> action) {
  last_reward_ = task_->step(action);
  refresh_world();
}

void SimRobot::stop() noexcept {
  // The simulated robot moves only when stepped, so stopping is showing the stop outputs: motors
  // at rest and the LED off.
  world_.outputs.motors.assign(world_.outputs.motors.size(), 0.0);
  world_.outputs.led = {};
}

const sim::World* SimRobot::scene() const { return has_scene_ ? &world_ : nullptr; }

const sim::ArmScene* SimRobot::arm_scene() const { return has_arm_ ? &arm_ : nullptr; }

bool SimRobot::move_object(std::string_view object, sim::Vec2 position) {
  if (!task_->move_object(object, position)) return false;
  refresh_world();
  return true;
}

bool SimRobot::unplug_motor(std::size_t motor) {
  if (!task_->unplug_motor(motor)) return false;
  refresh_world();
  return true;
}

void SimRobot::refresh_world() {
  has_arm_ = task_->arm_scene(arm_);
  const sim::World* scene = task_->scene();
  has_scene_ = scene != nullptr;
  if (!has_scene_) return;
  world_ = *scene;  // assignment reuses the trail's storage
  // The robot's bearing sensor reads the beacon, which marks the target wherever there is one.
  if (world_.target.present) {
    world_.beacon.present = true;
    world_.beacon.position = world_.target.position;
  }
}

}  // namespace fido::serve

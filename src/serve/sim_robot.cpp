#include "fido/serve/sim_robot.h"

#include <stdexcept>

#include "fido/sim/benchmark_tasks.h"

namespace fido::serve {
namespace {

const sim::World* world_of(const sim::Task& task) {
  if (const auto* t = dynamic_cast<const sim::FlashTask*>(&task)) return &t->world();
  if (const auto* t = dynamic_cast<const sim::FloatTask*>(&task)) return &t->world();
  if (const auto* t = dynamic_cast<const sim::DriveTask*>(&task)) return &t->world();
  if (const auto* t = dynamic_cast<const sim::LineTask*>(&task)) return &t->world();
  return nullptr;
}

}  // namespace

SimRobot::SimRobot(std::string_view task, std::uint64_t seed)
    : task_(sim::make_task(task)), spec_task_(task), seed_(seed) {
  if (world_of(*task_) == nullptr) {
    throw std::invalid_argument("SimRobot: task '" + spec_task_ + "' has no world to show");
  }
  const sim::TaskSpec& t = task_->spec();
  spec_.name = "sim";
  spec_.sensor_dims = t.state_dims;
  spec_.action_min = t.action_min;
  spec_.action_max = t.action_max;
  // Motors at rest; for flash, the LED off.
  spec_.stop_action.assign(t.action_min.size(), 0.0);
  spec_.has_taskmaster = true;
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
  // The simulated robot moves only when stepped, so stopping is showing the stop outputs.
  world_.outputs.motors.assign(world_.outputs.motors.size(), 0.0);
  if (spec_task_ == "flash") world_.outputs.led = {};
}

bool SimRobot::move_object(std::string_view object, sim::Vec2 position) {
  if (object != "target" && object != "beacon") return false;
  if (auto* t = dynamic_cast<sim::DriveTask*>(task_.get())) {
    t->move_target(position);
  } else if (auto* f = dynamic_cast<sim::FloatTask*>(task_.get())) {
    f->move_target(position);
  } else {
    return false;
  }
  refresh_world();
  return true;
}

void SimRobot::refresh_world() {
  world_ = *world_of(*task_);  // assignment reuses the trail's storage
  if (world_.target.present) {
    world_.beacon.present = true;
    world_.beacon.position = world_.target.position;
  }
}

}  // namespace fido::serve

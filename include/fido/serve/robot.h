// The robot a training session drives: a sensor vector in, an actuator vector out, and a safe stop.
// Real drivers implement this interface; SimRobot (sim_robot.h) is the built-in simulator.
//
// A session calls a Robot from one thread only. Any method but stop() may throw; the session then
// stops the robot, pauses and reports the exception's message.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fido::serve {

struct RobotSpec {
  std::string name;                            // shown to the user, e.g. "sim"
  std::size_t sensor_dims = 0;                 // sense() returns this many values
  std::vector<double> action_min, action_max;  // act() takes actions in this box
  std::vector<double> stop_action;             // what stop() outputs (inside the box or not)
  bool has_taskmaster = false;                 // taskmaster_reward() gives rewards
};

class Robot {
 public:
  virtual ~Robot() = default;

  virtual const RobotSpec& spec() const = 0;
  // The sensors now: spec().sensor_dims finite values.
  virtual std::vector<double> sense() = 0;
  // Drives the actuators with `action` (spec()'s box) for one control step.
  virtual void act(std::span<const double> action) = 0;
  // Outputs the stop action at once. Must not throw: it is what failures fall back to.
  virtual void stop() noexcept = 0;

  // The taskmaster's reward for the last act(), for robots that have one (the simulator's tasks);
  // nullopt otherwise.
  virtual std::optional<double> taskmaster_reward() const { return std::nullopt; }
  // Restarts the robot's task or world, for a session reset. Does nothing by default.
  virtual void restart() {}
};

}  // namespace fido::serve

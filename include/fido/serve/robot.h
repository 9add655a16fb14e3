// The robot a training session drives: a sensor vector in, an actuator vector out, and a safe stop.
// Real drivers implement this interface; SimRobot (sim_robot.h) is the built-in simulator.
//
// A session calls a Robot from one thread only, but for interrupt(), which a STOP calls from its
// own thread. Any method but stop() may throw; for anything but RobotInterrupted the session then
// stops the robot, pauses, saves the model and reports the exception's message as the fault. A
// robot that can recover (a link to reopen) does so in reconnect(), which the session calls when
// the person resumes training.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fido/sim/geometry.h"
#include "fido/sim/task.h"

namespace fido::serve {

// A robot failed: it broke the protocol, did not answer in time, or its link closed. The message
// says why, quoting what the robot sent.
class RobotFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A blocking call gave up because Robot::interrupt() was called (a STOP): not a fault; the robot
// stays usable.
class RobotInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One sensor or actuator as the page shows it.
struct RobotChannel {
  std::string name;
  double min = -1.0, max = 1.0;  // a sensor's raw range; an actuator's box
  double stop = 0.0;             // actuators: what it outputs when stopped
};

struct RobotSpec {
  std::string name;                            // shown to the user, e.g. "sim"
  std::string transport = "sim";               // "sim", "exec", "serial" or "tcp"
  std::size_t sensor_dims = 0;                 // sense() returns this many values
  std::vector<double> action_min, action_max;  // act() takes actions in this box
  std::vector<double> stop_action;             // what stop() outputs (inside the box or not)
  bool has_taskmaster = false;                 // taskmaster_reward() gives rewards
  // Names and ranges, one per sensor (sensor_dims) and per actuator (action_min.size()).
  std::vector<RobotChannel> sensors, actuators;
  std::optional<long> watchdog_ms;  // the robot's own dead-man timeout, when it declares one
  // Actions per reward the robot's task asks for (drive-to-point: 4, as its TaskSpec says); a
  // session uses it unless told otherwise (fido serve --actions-per-reward). >= 1.
  std::size_t actions_per_reward = 1;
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
  // A reward the robot itself gave for the last act() (a button or bumper on it), taken once:
  // a second call returns nullopt. nullopt by default.
  virtual std::optional<double> take_reward() { return std::nullopt; }
  // The raw sensor readings behind the last sense(), in spec().sensors' ranges, when sense()
  // transforms them (normalises); empty when sense() returns them as they are (the default).
  virtual std::vector<double> readings() const { return {}; }
  // Sensor readings so far that lay a hair outside their declared range and were clamped into it
  // (ProtocolRobotOptions::sensor_tolerance); 0 by default.
  virtual std::uint64_t clamped_readings() const { return 0; }
  // Any thread (the one exception to the rule above): makes a blocking call in progress (waiting
  // for an answer, a hello, a connect) or the next one give up at once with RobotInterrupted,
  // until clear_interrupt(). For a STOP that must not wait behind the robot. Does nothing by
  // default (a robot that never blocks).
  virtual void interrupt() noexcept {}
  // The session's thread, when the STOP has taken effect.
  virtual void clear_interrupt() noexcept {}
  // Restarts the robot's task or world, for a session reset. Does nothing by default.
  virtual void restart() {}
  // After a fault, makes the robot usable again (reopens its link). Throws when it cannot; does
  // nothing by default.
  virtual void reconnect() {}

  // The simulated world to draw, or nullptr for a robot without one (the default).
  virtual const sim::World* scene() const { return nullptr; }
  // The simulated arm to draw instead of a world (Thing Three's tasks), or nullptr (the default).
  virtual const sim::ArmScene* arm_scene() const { return nullptr; }
  // The simulator's task ("drive"); empty for a robot that is not simulated.
  virtual std::string scene_name() const { return {}; }
  // The region of scene() (or of arm_scene(), from above) worth showing.
  virtual sim::SceneView scene_view() const { return {}; }
  // Moves a world object ("target", "ball", "line") to `position`; false when there is no such
  // object (the default). Throws std::invalid_argument for a non-finite position.
  virtual bool move_object(std::string_view object, sim::Vec2 position) {
    (void)object;
    (void)position;
    return false;
  }
  // Unplugs motor `motor` (0-based): its command is ignored until restart(). False when the robot
  // cannot (the default); throws std::out_of_range for a motor it lacks.
  virtual bool unplug_motor(std::size_t motor) {
    (void)motor;
    return false;
  }
};

}  // namespace fido::serve

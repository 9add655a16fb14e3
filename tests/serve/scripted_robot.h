// A robot for session tests: fixed sensors, a record of what it was told, and failures on cue.
#pragma once

#include <atomic>
#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <stdexcept>
#include <vector>

#include "fido/serve/robot.h"

namespace fido::serve::testing {

// Counters the test keeps after the session took the robot.
struct RobotLog {
  std::atomic<std::size_t> acts{0};
  std::atomic<std::size_t> stops{0};
  std::atomic<std::size_t> restarts{0};
  std::atomic<std::size_t> reconnects{0};
  std::atomic<bool> fail_reconnect{false};
  // Each act is answered with this reward from the robot itself (a button on it); 0 = none.
  std::atomic<double> robot_reward{0.0};
  // act() throws from this act on (1-based); 0 = never.
  std::atomic<std::size_t> fail_at_act{0};
  std::atomic<bool> fail_sense{false};
};

class ScriptedRobot final : public Robot {
 public:
  explicit ScriptedRobot(RobotLog& log, bool has_taskmaster = false) : log_(log) {
    spec_.name = "scripted";
    spec_.sensor_dims = 2;
    spec_.action_min = {-1.0};
    spec_.action_max = {1.0};
    spec_.stop_action = {0.0};
    spec_.has_taskmaster = has_taskmaster;
  }
  const RobotSpec& spec() const override { return spec_; }
  std::vector<double> sense() override {
    if (log_.fail_sense) throw std::runtime_error("sensor bus timeout");
    return {0.25, -0.5};
  }
  void act(std::span<const double> action) override {
    const std::size_t n = ++log_.acts;
    if (log_.fail_at_act != 0 && n >= log_.fail_at_act) throw std::runtime_error("motor driver fault");
    last_ = action[0];
    pending_reward_ = log_.robot_reward.load();
  }
  std::optional<double> take_reward() override {
    const double r = std::exchange(pending_reward_, 0.0);
    if (r == 0.0) return std::nullopt;
    return r;
  }
  void reconnect() override {
    ++log_.reconnects;
    if (log_.fail_reconnect) throw RobotFault("the robot's port is gone");
  }
  void stop() noexcept override { ++log_.stops; }
  std::optional<double> taskmaster_reward() const override {
    if (!spec_.has_taskmaster) return std::nullopt;
    return last_ > 0 ? 0.5 : -0.5;
  }
  void restart() override { ++log_.restarts; }

 private:
  RobotLog& log_;
  RobotSpec spec_;
  double last_ = 0.0;
  double pending_reward_ = 0.0;
};

}  // namespace fido::serve::testing

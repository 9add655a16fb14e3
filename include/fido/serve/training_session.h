// A training session: one robot, one learner, and the control loop between them (paper §4.3).
//
// The session owns one learner thread. Only that thread touches the learner and the robot; every
// command (a reward, a mode change, save, ...) is queued to it and answered when it has taken
// effect, so any number of callers on any threads are serialised. Each control step is
//   state = robot.sense() → choose_action (train) or best_action (run) → robot.act(action)
// and in train mode at the lockstep pace the robot waits for a reward after `actions_per_reward`
// actions. At the live pace it keeps acting; each step is recorded in a fido::DelayedCredit and a
// reward is credited to the steps whose action was in force a moment before it
// (docs/live-training.md).
//
// A STOP (set_mode(paused)) never waits behind the robot: before queueing it calls
// Robot::interrupt() from the caller's thread, the one exception to the rule above, so that a
// blocking exchange, hello or connect on the learner thread gives up at once.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fido/delayed_credit.h"
#include "fido/live_explorer.h"
#include "fido/serve/robot.h"
#include "fido/sim/geometry.h"

namespace fido::serve {

enum class Mode { train, run, paused };
std::string_view to_string(Mode mode);
// "train", "run", "paused"; nullopt for anything else.
std::optional<Mode> parse_mode(std::string_view text);

// The learners a session trains. kernel: fido::KernelQLearner, the default, since it needs far
// fewer rewards than the paper's design on the benchmark; fido: fido::ControlSystem, the paper's.
enum class LearnerKind { kernel, fido };
std::string_view to_string(LearnerKind kind);
// "kernel", "fido"; nullopt for anything else.
std::optional<LearnerKind> parse_learner_kind(std::string_view text);

// lockstep: train mode waits for a reward after actions_per_reward actions (the paper's protocol);
// live: the robot keeps acting at rate_hz and rewards are credited late (DelayedCredit).
enum class Pace { lockstep, live };
std::string_view to_string(Pace pace);
// "lockstep", "live"; nullopt for anything else.
std::optional<Pace> parse_pace(std::string_view text);

// The smallest SessionConfig::kernel_memory: the kernel learner's default refreshes 8 stored
// targets per reward, so a memory must hold at least that many.
inline constexpr std::size_t kMinSessionKernelMemory = 8;

struct SessionConfig {
  double rate_hz = 10.0;               // control steps per second, in (0, 1000]
  std::size_t actions_per_reward = 1;  // train mode waits for a reward after this many, [1, 1000]
  bool autoreward = false;             // the robot's taskmaster gives the rewards
  std::optional<std::filesystem::path> model;  // loaded at start if it exists; saved to
  std::size_t autosave_every = 25;     // rewards between automatic saves; 0 = only on events
  Mode initial_mode = Mode::train;
  std::uint64_t seed = 0;              // a new learner's seed
  // A new learner's kind. A model file that exists is loaded as the kind that wrote it, whatever
  // this says; status().learner tells which kind runs.
  LearnerKind learner = LearnerKind::kernel;
  Pace pace = Pace::lockstep;
  // Live pace: the window of delays a reward is credited over (seconds) and how many steps are
  // kept for it. Not with autoreward (the taskmaster rewards at once: lockstep's protocol).
  DelayedCreditConfig credit;
  // Live pace: the credit rule; nullopt: default_credit_rule's choice for the learner (and for a
  // model of the other kind that /api/load brings). Either replaces credit.rule.
  std::optional<CreditRule> credit_rule;
  // Live pace: how the learner explores (fido::LiveExplorer; docs/live-training.md).
  // nullopt: default_live_explorer's choice for the learner.
  std::optional<LiveExplorerConfig> explore;
  // A new kernel learner's memory (KernelQLearnerConfig::memory_capacity), in
  // [kMinSessionKernelMemory, kKernelMaxMemory] = [8, 1024]: a reward
  // costs O(n^2) and the memory grows as n^2, so a small board may want fewer points. nullopt:
  // the default's 128, or at the live pace what live_training_config() gives the credit rule (384
  // for mixture). A model file keeps the memory it was saved with. Not with learner fido.
  std::optional<std::size_t> kernel_memory;

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// What a user sees of the session. Produced by the learner thread after every change.
struct SessionStatus {
  Mode mode = Mode::paused;
  std::uint64_t rewards = 0;  // applied to the model so far (kept in the model file)
  // The rewards the person (or the robot, or the taskmaster) gave in this session that reached the
  // model: lockstep, each reward (so it grows as `rewards` does); live, each that was credited to
  // at least one action, however many it reached (`rewards` grows by that many). 0 after a reset.
  std::uint64_t given_rewards = 0;
  LearnerKind learner = LearnerKind::kernel;  // the kind running now
  // kernel: the posterior sd of Q at the last action as a share of the prior sd, in [0, 1];
  // fido: paper §3.2, the mean squared change of the wires at the last reward.
  double uncertainty = 0.0;
  double temperature = 0.0;  // kernel: the exploration weight of sigma; fido: Eq. 7's temperature
  std::uint64_t actions = 0;  // since the session started
  std::size_t actions_per_reward = 1;
  bool waiting_for_reward = false;
  bool autoreward = false;
  std::optional<double> last_reward;
  std::string robot;
  std::string transport;            // "sim", "exec", "serial" or "tcp"
  std::optional<std::string> task;  // the simulator's task
  std::vector<double> state, action;
  // The robot's sensors and actuators by name, with the raw readings it sent last (after the last
  // action; `state` is what the learner saw before it) and what the actuators output now (the stop
  // values while stopped); empty before the first.
  std::vector<RobotChannel> sensors, actuators;
  std::vector<double> readings, outputs;
  std::optional<long> watchdog_ms;
  std::uint64_t clamped_readings = 0;  // readings clamped into their range (Robot::clamped_readings)
  // The robot failure that paused it; while the session reconnects after one, what went wrong
  // with the last try.
  std::optional<std::string> fault;
  std::optional<std::string> save_error;  // the last failed save
  std::optional<std::string> model;
  std::optional<std::uint64_t> saved_rewards;  // `rewards` at the last successful save
  double rate_hz = 0.0;
  Pace pace = Pace::lockstep;
  double credit_window_min = 0.0, credit_window_max = 0.0;  // seconds; the live pace's window
  std::string credit_rule;  // the live pace's credit rule (credit_rule_name)
  // Live pace, the last reward: how many steps it reached (nullopt before the first), their action
  // numbers (`actions` counts from 1: the first action is 1) and how long before the reward each
  // was taken (seconds), oldest first.
  std::optional<std::size_t> last_credited;
  std::vector<std::uint64_t> credited_actions;
  std::vector<double> credited_delays;
  std::uint64_t version = 0;  // increases with every change
};

// A command that is valid but cannot apply now (HTTP 409): nothing was changed.
class CommandRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TrainingSession {
 public:
  // Takes the robot; loads config.model when it exists (a model of either kind, as the kind that
  // wrote it), else starts a new learner of config.learner for the robot's spec. Throws ModelError
  // for a bad model file, std::invalid_argument for a bad config, a model whose dimensions do not
  // match the robot (naming both; the file is left as it is) or a model of a kind it cannot
  // train (DiscreteQLearner). The learner thread starts at once.
  TrainingSession(std::unique_ptr<Robot> robot, SessionConfig config);
  // shutdown().
  ~TrainingSession();
  TrainingSession(const TrainingSession&) = delete;
  TrainingSession& operator=(const TrainingSession&) = delete;

  // Commands. Each returns the status after it took effect, or throws CommandRefused (nothing
  // changed) or std::invalid_argument (a bad argument; nothing changed). They throw
  // std::runtime_error when the session has shut down or the learner thread does not answer
  // within the timeout.
  // Train mode, after a first action; r in [-1, 1]. Lockstep: for the last action. Live: for the
  // steps in the credit window before now (status().last_credited says how many; 0: none, and
  // nothing learned).
  SessionStatus reward(double reward);
  // Saves the model when config.model is set. paused (a STOP) interrupts the robot first
  // (Robot::interrupt), so that it takes effect at once whatever the robot is doing. After a robot
  // fault, train or run first reconnects
  // the robot (Robot::reconnect); the session stays paused with the fault shown until that
  // succeeds, and retries after 0.5 s, doubling to 8 s.
  SessionStatus set_mode(Mode mode);
  SessionStatus save();                      // refused without config.model; waits for the file
  // Refused without config.model or a good file that fits the robot; the file's kind runs after.
  SessionStatus load();
  SessionStatus reset();                     // forgets everything learned, restarts the robot
  // Moves a world object of the simulated robot; refused for other robots or unknown objects.
  SessionStatus move_object(std::string_view object, sim::Vec2 position);
  // Unplugs motor `motor` (1-based, as the page numbers them) of a simulated robot that has
  // motors to unplug (Thing One and Thing Two's tasks: the limping robot by hand), until a reset.
  // std::invalid_argument for a motor the robot lacks; refused for other robots.
  SessionStatus unplug_motor(std::size_t motor);

  // The latest status, without queueing.
  SessionStatus status() const;
  // The latest {"status": ..., "world": ...} JSON document (docs/protocol.md, Events), and its
  // version. Built once per change, shared by every reader.
  std::shared_ptr<const std::string> snapshot_json(std::uint64_t* version = nullptr) const;
  // The latest world snapshot JSON, or nullptr when the robot has no world to show.
  std::shared_ptr<const std::string> world_json() const;
  // Blocks until the version differs from `seen`, the timeout passes, or the session shuts
  // down. Returns the version now.
  std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const;

  // Stops the learner thread, stops the robot and saves the model (config.model), waiting for the
  // file. Idempotent; commands after it throw.
  void shutdown();
  bool is_shut_down() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace fido::serve

#include "fido/serve/training_session.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

#include "fido/errors.h"
#include "command_queue.h"
#include "learner_kind.h"
#include "model_saver.h"
#include "status_json.h"
#include "status_publisher.h"

namespace fido::serve {

std::string_view to_string(Mode mode) {
  switch (mode) {
    case Mode::train: return "train";
    case Mode::run: return "run";
    case Mode::paused: return "paused";
  }
  return "paused";
}

std::optional<Mode> parse_mode(std::string_view text) {
  if (text == "train") return Mode::train;
  if (text == "run") return Mode::run;
  if (text == "paused") return Mode::paused;
  return std::nullopt;
}

std::string_view to_string(Pace pace) { return pace == Pace::live ? "live" : "lockstep"; }

std::optional<Pace> parse_pace(std::string_view text) {
  if (text == "lockstep") return Pace::lockstep;
  if (text == "live") return Pace::live;
  return std::nullopt;
}

void SessionConfig::validate() const {
  if (!(rate_hz > 0.0 && rate_hz <= 1000.0)) {
    throw std::invalid_argument("rate_hz must be in (0, 1000], got " + std::to_string(rate_hz));
  }
  if (actions_per_reward < 1 || actions_per_reward > 1000) {
    throw std::invalid_argument("actions_per_reward must be in [1, 1000], got " +
                                std::to_string(actions_per_reward));
  }
  if (model && model->empty()) throw std::invalid_argument("model must not be an empty path");
  if (pace != Pace::lockstep && pace != Pace::live) throw std::invalid_argument("pace is unknown");
  credit.validate();
  if (explore) explore->validate();
  if (kernel_memory && (*kernel_memory < kMinSessionKernelMemory || *kernel_memory > kKernelMaxMemory)) {
    throw std::invalid_argument("kernel_memory must be in [" + std::to_string(kMinSessionKernelMemory) + ", " +
                                std::to_string(kKernelMaxMemory) + "] points, got " +
                                std::to_string(*kernel_memory));
  }
  if (kernel_memory && learner != LearnerKind::kernel) {
    throw std::invalid_argument("kernel_memory is the kernel learner's; learner fido has no such memory");
  }
  if (pace == Pace::live && autoreward) {
    throw std::invalid_argument("autoreward is for the lockstep pace (the taskmaster rewards each "
                                "action at once), not live");
  }
}

namespace {

// How long a caller waits for the learner thread to take a command.
constexpr std::chrono::milliseconds kCommandTimeout{10000};
constexpr std::chrono::milliseconds kFirstReconnectBackoff{500};
constexpr std::chrono::milliseconds kMaxReconnectBackoff{8000};

}  // namespace

struct TrainingSession::State {
  State(std::unique_ptr<Robot> r, SessionConfig c)
      : config(std::move(c)),
        robot(std::move(r)),
        learner(open_learner()),
        credit(credit_config()),
        epoch(std::chrono::steady_clock::now()) {}

  // The live pace's credit, its rule the one asked for or the learner's default.
  DelayedCreditConfig credit_config() const {
    DelayedCreditConfig c = config.credit;
    c.rule = config.credit_rule.value_or(default_credit_rule(*learner));
    return c;
  }

  // Seconds since the session started: DelayedCredit's clock.
  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch).count();
  }

  std::unique_ptr<Learner> open_learner() {
    const RobotSpec& spec = robot->spec();
    if (config.autoreward && !spec.has_taskmaster) {
      throw std::invalid_argument("autoreward needs a robot with a taskmaster (the simulator)");
    }
    if (config.model && std::filesystem::exists(*config.model)) {
      return open_model(*config.model, spec);
    }
    if (config.learner != LearnerKind::kernel) return make_learner(config.learner, spec, config.seed);
    // A new kernel learner at the live pace takes the configuration for its credit rule (a larger
    // memory for mixture), then the memory asked for; a model from a file keeps its own.
    KernelQLearnerConfig c = kernel_learner_config(spec, config.seed);
    if (config.pace == Pace::live) c = live_training_config(std::move(c), config.credit_rule.value_or(kKernelDefaultCreditRule));
    if (config.kernel_memory) c.memory_capacity = *config.kernel_memory;
    return std::make_unique<KernelQLearner>(std::move(c));
  }

  // --- Learner thread -------------------------------------------------------------------------
  void loop() {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / config.rate_hz));
    auto next_tick = std::chrono::steady_clock::now();
    for (;;) {
      const auto until = resume_mode ? std::min(next_tick, next_reconnect) : next_tick;
      if (!queue.serve_until(until)) return;  // closed
      const auto now = std::chrono::steady_clock::now();
      if (resume_mode && now >= next_reconnect) {
        try_reconnect();
        publish();
        continue;
      }
      if (now >= next_tick) {
        tick();
        publish();
        next_tick += period;
        if (next_tick < now) next_tick = now + period;  // fell behind: do not burst
      }
    }
  }

  // One control step.
  void tick() {
    try {
      switch (mode) {
        case Mode::paused: return;
        case Mode::run: {
          state = robot->sense();
          action = std::as_const(*learner).best_action(state);
          robot->act(action);
          outputs = action;
          robot->take_reward();  // rewards apply in train mode only
          ++actions;
          world_changed = true;
          return;
        }
        case Mode::train: {
          if (config.pace == Pace::live) {
            live_step();
            return;
          }
          if (actions_since_reward >= config.actions_per_reward) {
            if (!config.autoreward) {
              hold();
              return;
            }
            apply_reward(*robot->taskmaster_reward());
          }
          state = robot->sense();
          action = learner->choose_action(state);
          robot->act(action);
          outputs = action;
          rewarded_state = state;
          rewarded_action = action;
          holding = false;
          ++actions;
          ++actions_since_reward;
          world_changed = true;
          // A button or bumper on the robot rewards the action it answered, as the page would.
          if (const auto r = robot->take_reward()) apply_reward(*r);
          return;
        }
      }
    } catch (const RobotInterrupted&) {
      // A STOP is queued: the action was not taken, or its answer comes late (the robot's
      // business); the STOP runs next.
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }

  // Live pace, train mode: act without waiting, and record the step for rewards to come.
  void live_step() {
    const double t = now_s();
    state = robot->sense();
    if (!explorer) {
      explorer.emplace(config.explore ? *config.explore
                                      : default_live_explorer(*learner, config.credit),
                       robot->spec().action_min, robot->spec().action_max);
    }
    action = explorer->act(t, state, *learner);
    robot->act(action);
    outputs = action;
    ++actions;
    world_changed = true;
    const std::vector<double> next = robot->sense();
    credit.record(t, state, action, next);
    recorded_actions.emplace_back(t, actions);
    while (recorded_actions.size() > config.credit.capacity) recorded_actions.pop_front();
    rewarded_state = state;  // marks that there is an action to reward
    rewarded_action = action;
    if (const auto r = robot->take_reward()) apply_live_reward(*r);
  }

  // Live pace: the reward goes to the steps in the credit window before now.
  void apply_live_reward(double r) {
    const double t = now_s();
    // By the learner's kind: learn(), its model for the model rules, learn_credited() for mixture.
    const std::size_t reached = credit.reward(t, r, *learner);
    last_credited = reached;
    credited_actions.clear();
    credited_delays.clear();
    for (double at : credit.last_credited_times()) {
      credited_delays.push_back(t - at);
      const auto it = std::find_if(recorded_actions.begin(), recorded_actions.end(),
                                   [at](const auto& p) { return p.first == at; });
      credited_actions.push_back(it == recorded_actions.end() ? 0 : it->second);
    }
    if (reached == 0) return;
    ++given_rewards;
    last_reward = r;
    const std::uint64_t rewards = learner->stats().rewards;
    if (config.autosave_every != 0 && rewards >= autosaved_at + config.autosave_every) {
      autosaved_at = rewards;
      save_async();
    }
  }

  void forget_rewarded_action() {
    rewarded_state.clear();
    rewarded_action.clear();
    credit.clear();
    recorded_actions.clear();
    explorer.reset();  // the next live step explores afresh (and takes the robot's action box)
  }

  // Train mode, waiting for a reward: the robot outputs its stop action, once.
  void hold() {
    if (holding) return;
    stop_robot();
    holding = true;
    world_changed = true;
  }

  void stop_robot() {
    robot->stop();
    outputs = robot->spec().stop_action;
  }

  // A robot failure: stop it, pause, keep what was learned in the model file.
  void fail(const std::string& what) {
    fault = what;
    faulted = true;
    resume_mode.reset();
    mode = Mode::paused;
    stop_robot();
    holding = false;
    world_changed = true;
    save_async();
  }

  // Reconnects a faulted robot, then resumes in resume_mode; on failure, tries again later.
  void try_reconnect() {
    try {
      robot->reconnect();
    } catch (const RobotInterrupted&) {
      return;  // a STOP is queued, and ends the reconnecting
    } catch (const std::exception& e) {
      const auto wait = reconnect_backoff;
      reconnect_backoff = std::min(2 * reconnect_backoff, kMaxReconnectBackoff);
      next_reconnect = std::chrono::steady_clock::now() + wait;
      fault = std::string("reconnecting failed: ") + e.what() + " (next try in " +
              std::to_string(wait.count()) + " ms)";
      world_changed = true;
      return;
    }
    faulted = false;
    fault.reset();
    mode = *resume_mode;
    resume_mode.reset();
    reconnect_backoff = kFirstReconnectBackoff;
    // A reward after this applies to an action taken after it.
    forget_rewarded_action();
    actions_since_reward = 0;
    holding = false;
    world_changed = true;
    save_async();
  }

  // The reward applies to the last action taken before it arrived; a second reward before the
  // next action applies to the same one again.
  void apply_reward(double r) {
    learn(*learner, rewarded_state, rewarded_action, r, robot->sense());
    ++given_rewards;
    actions_since_reward = 0;
    last_reward = r;
    if (config.autosave_every != 0 && learner->stats().rewards % config.autosave_every == 0) {
      save_async();
    }
  }

  // --- Saving ---------------------------------------------------------------------------------
  std::optional<std::uint64_t> save_async() {
    if (!saver) return std::nullopt;
    return saver->submit(to_bytes(*learner), learner->stats().rewards);
  }

  // --- Commands (run on the learner thread) ---------------------------------------------------
  void do_reward(double r) {
    if (!std::isfinite(r) || r < -1.0 || r > 1.0) {
      throw std::invalid_argument("reward must be a finite number in [-1, 1]");
    }
    if (mode != Mode::train) {
      throw CommandRefused("rewards apply in train mode only; the mode is " +
                           std::string(to_string(mode)));
    }
    if (rewarded_state.empty()) throw CommandRefused("no action to reward yet");
    try {
      if (config.pace == Pace::live) {
        apply_live_reward(r);
        return;
      }
      apply_reward(r);
    } catch (const std::exception& e) {
      fail(e.what());
      throw CommandRefused(std::string("robot failure: ") + e.what());
    }
    holding = false;
  }

  void do_set_mode(Mode m) {
    // The STOP's interrupt (TrainingSession::set_mode) has done its work: the robot may block again.
    if (m == Mode::paused) robot->clear_interrupt();
    resume_mode.reset();
    if (faulted && m != Mode::paused) {
      // The robot must come back first: the loop reconnects it at once (opening a link may take
      // seconds, which a command must not wait for), and retries until it succeeds or the person
      // pauses.
      resume_mode = m;
      reconnect_backoff = kFirstReconnectBackoff;
      next_reconnect = std::chrono::steady_clock::now();
      fault = "reconnecting the robot after: " + fault.value_or("a fault");
      world_changed = true;
      return;
    }
    if (m != mode) {
      mode = m;
      save_async();
    }
    if (m != Mode::paused) fault.reset();
    // A reward after this applies to an action taken after it.
    forget_rewarded_action();
    actions_since_reward = 0;
    holding = false;
    if (m == Mode::paused) stop_robot();
    world_changed = true;
  }

  void do_load() {
    if (!config.model) throw CommandRefused("no model file: start with --model FILE");
    if (!std::filesystem::exists(*config.model)) {
      throw CommandRefused(config.model->string() + " does not exist yet");
    }
    try {
      learner = open_model(*config.model, robot->spec());
    } catch (const std::exception& e) {
      throw CommandRefused(e.what());
    }
    credit = DelayedCredit(credit_config());  // the model may be of the other kind, with its own rule
    forget_rewarded_action();
    actions_since_reward = 0;
  }

  void do_reset() {
    learner->reset();
    robot->restart();
    forget_rewarded_action();
    actions_since_reward = 0;
    holding = false;
    last_reward.reset();
    given_rewards = 0;
    world_changed = true;
    save_async();
  }

  void do_move(std::string_view object, sim::Vec2 p) {
    if (robot->scene() == nullptr && robot->arm_scene() == nullptr) {
      throw CommandRefused("this robot has no world to edit");
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("x and y must be finite numbers");
    }
    if (!robot->move_object(object, p)) {
      throw CommandRefused("the " + robot->scene_name() + " task has no " + std::string(object) +
                           " to move");
    }
    world_changed = true;
  }

  void do_unplug(std::size_t motor) {
    const std::size_t motors = robot->spec().action_min.size();
    if (motor < 1 || motor > motors) {
      throw std::invalid_argument("motor must be in [1, " + std::to_string(motors) + "]");
    }
    if (!robot->unplug_motor(motor - 1)) {
      throw CommandRefused("this robot has no motor to unplug");
    }
    world_changed = true;
  }

  // --- Publishing -----------------------------------------------------------------------------
  // Builds the status and the JSON documents; called on the learner thread after every change.
  // Returns the status published.
  SessionStatus publish() {
    SessionStatus s;
    s.mode = mode;
    const LearnerStats stats = learner->stats();
    s.rewards = stats.rewards;
    s.given_rewards = given_rewards;
    s.learner = trainable_kind(*learner, "the session's learner");
    s.uncertainty = uncertainty(*learner);
    s.temperature = stats.temperature;
    s.actions = actions;
    s.actions_per_reward = config.actions_per_reward;
    s.waiting_for_reward = mode == Mode::train && !config.autoreward && config.pace == Pace::lockstep &&
                           actions_since_reward >= config.actions_per_reward;
    s.autoreward = config.autoreward;
    s.last_reward = last_reward;
    const RobotSpec& spec = robot->spec();
    s.robot = spec.name;
    s.transport = spec.transport;
    if (std::string task = robot->scene_name(); !task.empty()) s.task = std::move(task);
    s.state = state;
    s.action = action;
    s.sensors = spec.sensors;
    s.actuators = spec.actuators;
    s.readings = robot->readings();
    if (s.readings.empty()) s.readings = state;
    s.outputs = outputs;
    s.watchdog_ms = spec.watchdog_ms;
    s.clamped_readings = robot->clamped_readings();
    s.fault = fault;
    if (config.model) s.model = config.model->string();
    if (saver) {
      if (auto result = saver->last_result()) {
        if (result->ok) {
          saved_rewards = result->rewards;
          save_error.reset();
        } else {
          save_error = result->error;
        }
      }
    }
    s.saved_rewards = saved_rewards;
    s.save_error = save_error;
    s.rate_hz = config.rate_hz;
    s.pace = config.pace;
    s.credit_window_min = config.credit.window_min;
    s.credit_window_max = config.credit.window_max;
    s.credit_rule = std::string(credit_rule_name(credit.config().rule));
    s.last_credited = last_credited;
    s.credited_actions = credited_actions;
    s.credited_delays = credited_delays;

    std::shared_ptr<const std::string> world;
    if (world_changed || !publisher.has_world()) {
      if (const sim::World* scene = robot->scene()) {
        world = std::make_shared<const std::string>(
            world_to_json(*scene, robot->scene_view()).dump());
      } else if (const sim::ArmScene* arm = robot->arm_scene()) {
        world = std::make_shared<const std::string>(arm_to_json(*arm, robot->scene_view()).dump());
      }
      world_changed = false;
    }
    return publisher.publish(std::move(s), std::move(world));
  }

  // --- Queueing -------------------------------------------------------------------------------
  // Runs `command` on the learner thread and returns the status right after it (not a later
  // control step's).
  SessionStatus call(std::function<void()> command) {
    // Shared: if the caller gives up waiting, the command may still run later.
    auto after = std::make_shared<SessionStatus>();
    queue.call(
        [this, after, command = std::move(command)] {
          try {
            command();
          } catch (...) {
            // A refused command changed nothing, but a robot failure on the way paused the
            // robot: readers must see that before the caller hears of the refusal.
            publish();
            throw;
          }
          *after = publish();
        },
        kCommandTimeout);
    return std::move(*after);
  }

  SessionConfig config;
  std::unique_ptr<Robot> robot;
  std::unique_ptr<Learner> learner;  // a kind that trainable_kind() accepts
  std::unique_ptr<ModelSaver> saver;

  // Learner-thread state.
  Mode mode = Mode::paused;
  std::uint64_t actions = 0;
  std::size_t actions_since_reward = 0;
  bool holding = false;
  bool world_changed = true;
  std::optional<double> last_reward;
  std::uint64_t given_rewards = 0;  // SessionStatus::given_rewards
  std::optional<std::string> fault;
  std::optional<std::string> save_error;
  std::optional<std::uint64_t> saved_rewards;
  std::vector<double> state, action;
  std::vector<double> outputs;  // what the actuators output now
  // After a fault: the robot must reconnect before it moves again.
  bool faulted = false;
  std::optional<Mode> resume_mode;  // reconnecting, to resume in this mode
  std::chrono::steady_clock::time_point next_reconnect{};
  std::chrono::milliseconds reconnect_backoff = kFirstReconnectBackoff;
  // The last train action and its state: what a reward applies to. Empty before the first train
  // action, and again after a mode change, a load or a reset.
  std::vector<double> rewarded_state, rewarded_action;
  // Live pace: the steps a reward may reach, and (action time, action number) of each, for the
  // timeline.
  DelayedCredit credit;
  std::optional<LiveExplorer> explorer;  // live: made at the first live step
  std::deque<std::pair<double, std::uint64_t>> recorded_actions;
  std::optional<std::size_t> last_credited;
  std::vector<std::uint64_t> credited_actions;
  std::vector<double> credited_delays;
  std::uint64_t autosaved_at = 0;  // live: learner rewards at the last autosave
  std::chrono::steady_clock::time_point epoch;

  CommandQueue queue;
  StatusPublisher publisher;
  std::mutex shutdown_mutex;

  std::thread thread;
};

TrainingSession::TrainingSession(std::unique_ptr<Robot> robot, SessionConfig config) {
  if (!robot) throw std::invalid_argument("TrainingSession: no robot");
  config.validate();
  state_ = std::make_unique<State>(std::move(robot), std::move(config));
  State& s = *state_;
  if (s.config.model) {
    s.saver = std::make_unique<ModelSaver>(*s.config.model);
    if (std::filesystem::exists(*s.config.model)) s.saved_rewards = s.learner->stats().rewards;
  }
  s.autosaved_at = s.learner->stats().rewards;
  s.mode = s.config.initial_mode;
  if (s.mode == Mode::paused) s.stop_robot();
  s.publish();
  s.thread = std::thread([&s] { s.loop(); });
}

TrainingSession::~TrainingSession() { shutdown(); }

SessionStatus TrainingSession::reward(double reward) {
  return state_->call([this, reward] { state_->do_reward(reward); });
}

SessionStatus TrainingSession::set_mode(Mode mode) {
  // The robot's thread may be blocked in an exchange, a hello or a connect: make it give up, so
  // that the STOP runs next (do_set_mode clears the interrupt).
  if (mode == Mode::paused) state_->robot->interrupt();
  return state_->call([this, mode] { state_->do_set_mode(mode); });
}

SessionStatus TrainingSession::save() {
  State& s = *state_;
  if (!s.config.model) throw CommandRefused("no model file: start with --model FILE");
  // Shared: if the caller gives up waiting, the command may still run later.
  auto ticket = std::make_shared<std::uint64_t>(0);
  s.call([&s, ticket] { *ticket = *s.save_async(); });
  const ModelSaver::Result result = s.saver->wait(*ticket);
  if (!result.ok) throw std::runtime_error("saving failed: " + result.error);
  // Publish the saved count.
  return s.call([] {});
}

SessionStatus TrainingSession::load() {
  return state_->call([this] { state_->do_load(); });
}

SessionStatus TrainingSession::reset() {
  return state_->call([this] { state_->do_reset(); });
}

SessionStatus TrainingSession::move_object(std::string_view object, sim::Vec2 position) {
  std::string name(object);
  return state_->call([this, name, position] { state_->do_move(name, position); });
}

SessionStatus TrainingSession::unplug_motor(std::size_t motor) {
  return state_->call([this, motor] { state_->do_unplug(motor); });
}

SessionStatus TrainingSession::status() const { return state_->publisher.status(); }

std::shared_ptr<const std::string> TrainingSession::snapshot_json(std::uint64_t* version) const {
  return state_->publisher.snapshot(version);
}

std::shared_ptr<const std::string> TrainingSession::world_json() const {
  return state_->publisher.world();
}

std::uint64_t TrainingSession::wait_for_change(std::uint64_t seen,
                                               std::chrono::milliseconds timeout) const {
  return state_->publisher.wait_for_change(seen, timeout);
}

void TrainingSession::shutdown() {
  State& s = *state_;
  std::lock_guard once(s.shutdown_mutex);
  if (s.publisher.is_shut_down()) return;
  s.queue.close();
  s.robot->interrupt();  // the learner thread must not wait for a robot's answer or hello
  s.thread.join();
  s.robot->clear_interrupt();
  // Commands that raced with the stop were still run by the loop before it returned.
  s.robot->stop();
  if (s.saver) {
    const auto ticket = s.save_async();
    s.saver->wait(*ticket);
    s.publish();  // the final save's outcome
    s.saver.reset();
  }
  s.publisher.mark_shut_down();
}

bool TrainingSession::is_shut_down() const { return state_->publisher.is_shut_down(); }

}  // namespace fido::serve

// The training session without HTTP: modes, the reward rule, saving and resuming, failures, and
// the serialisation of commands from many threads.
#include "fido/serve/training_session.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <tuple>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/errors.h"
#include "fido/kernel_q_learner.h"
#include "fido/model_file.h"
#include "fido/serve/sim_robot.h"
#include "serve/scripted_robot.h"
#include "support/temp_dir.h"

namespace fido::serve {
namespace {

using testing::RobotLog;
using testing::ScriptedRobot;
using fido::testing::TempDir;
namespace fs = std::filesystem;

// Polls `done` until it holds or two seconds pass.
bool eventually(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

SessionConfig fast(Mode mode = Mode::train) {
  SessionConfig c;
  c.rate_hz = 500;
  c.initial_mode = mode;
  c.seed = 3;
  return c;
}

// A fast session that saves its model to `model`.
SessionConfig saving_to(const fs::path& model, std::size_t autosave_every = 25) {
  SessionConfig c = fast();
  c.model = model;
  c.autosave_every = autosave_every;
  return c;
}

// Rewards apply once the robot has acted.
void wait_for_an_action(const TrainingSession& session) {
  ASSERT_TRUE(eventually([&] { return session.status().actions >= 1u; }));
}

// A session whose clock never ticks again after the first step: commands alone move it.
SessionConfig frozen(Mode mode) {
  SessionConfig c = fast(mode);
  c.rate_hz = 0.001;
  return c;
}

TEST(TrainingSession, TrainModeWaitsForARewardAfterEachBatchOfActions) {
  RobotLog log;
  SessionConfig c = fast();
  c.actions_per_reward = 3;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  EXPECT_EQ(log.acts, 3u);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));  // 15 ticks: still holding
  EXPECT_EQ(log.acts, 3u);
  EXPECT_GE(log.stops, 1u);
  const SessionStatus after = session.reward(0.5);
  EXPECT_EQ(after.rewards, 1u);
  EXPECT_EQ(after.last_reward, 0.5);
  ASSERT_TRUE(eventually([&] { return log.acts == 6u && session.status().waiting_for_reward; }));
}

TEST(TrainingSession, EveryRewardCountsEvenBeforeTheNextAction) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  // Rewards faster than the robot acts apply to the last action again.
  for (int i = 0; i < 5; ++i) session.reward(i % 2 ? 1.0 : -1.0);
  EXPECT_EQ(session.status().rewards, 5u);
}

TEST(TrainingSession, BadRewardsChangeNothing) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  for (double bad : {1.0000001, -1.5, 2.0, std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    EXPECT_THROW(session.reward(bad), std::invalid_argument) << bad;
  }
  EXPECT_EQ(session.status().rewards, 0u);
  EXPECT_FALSE(session.status().last_reward.has_value());
  EXPECT_EQ(session.reward(1.0).rewards, 1u);
  const SessionStatus second = session.reward(-1.0);
  EXPECT_EQ(second.rewards, 2u);
  EXPECT_EQ(second.given_rewards, 2u);  // lockstep: one learning step per reward
}

TEST(TrainingSession, RewardsAreRefusedOutsideTrainModeAndBeforeAFirstAction) {
  RobotLog log;
  // The loop's first step comes at once, in whatever mode is set by then. Starting in run mode and
  // waiting for that step's action keeps a quick switch to train from landing before it.
  TrainingSession session(std::make_unique<ScriptedRobot>(log), frozen(Mode::run));
  wait_for_an_action(session);
  EXPECT_THROW(session.reward(0.5), CommandRefused);  // run
  session.set_mode(Mode::paused);
  EXPECT_THROW(session.reward(0.5), CommandRefused);  // paused
  session.set_mode(Mode::train);
  // The clock is frozen: no train action has been taken since the switch.
  EXPECT_THROW(session.reward(0.5), CommandRefused);
  EXPECT_EQ(session.status().rewards, 0u);
}

TEST(TrainingSession, RunModeActsGreedilyWithoutLearning) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast(Mode::run));
  ASSERT_TRUE(eventually([&] { return log.acts >= 20u; }));
  const SessionStatus s = session.status();
  EXPECT_EQ(s.rewards, 0u);
  EXPECT_FALSE(s.waiting_for_reward);
  EXPECT_EQ(s.mode, Mode::run);
}

TEST(TrainingSession, PausedStopsTheRobotAtOnce) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast(Mode::run));
  ASSERT_TRUE(eventually([&] { return log.acts >= 5u; }));
  const std::size_t stops = log.stops;
  session.set_mode(Mode::paused);
  EXPECT_GT(log.stops, stops);
  const std::size_t acts = log.acts;
  std::this_thread::sleep_for(std::chrono::milliseconds(40));  // 20 ticks
  EXPECT_EQ(log.acts, acts);
}

TEST(TrainingSession, ARobotFailurePausesAndIsReported) {
  RobotLog log;
  log.fail_at_act = 4;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast(Mode::run));
  ASSERT_TRUE(eventually([&] { return session.status().fault.has_value(); }));
  const SessionStatus s = session.status();
  EXPECT_EQ(s.mode, Mode::paused);
  EXPECT_NE(s.fault->find("motor driver fault"), std::string::npos) << *s.fault;
  EXPECT_GE(log.stops, 1u);
  // Switching back on reconnects the robot first, then clears the fault and runs.
  log.fail_at_act = 0;
  const SessionStatus resuming = session.set_mode(Mode::run);
  EXPECT_EQ(resuming.mode, Mode::paused);
  ASSERT_TRUE(resuming.fault.has_value());
  EXPECT_NE(resuming.fault->find("reconnecting"), std::string::npos) << *resuming.fault;
  ASSERT_TRUE(eventually([&] {
    const SessionStatus now = session.status();
    return now.mode == Mode::run && !now.fault;
  }));
  EXPECT_EQ(log.reconnects, 1u);
  const std::size_t acts = log.acts;
  ASSERT_TRUE(eventually([&] { return log.acts > acts + 3; }));
}

TEST(TrainingSession, AFailedReconnectIsRetriedUntilThePersonPauses) {
  RobotLog log;
  log.fail_at_act = 2;
  log.fail_reconnect = true;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast(Mode::run));
  ASSERT_TRUE(eventually([&] { return session.status().fault.has_value(); }));
  session.set_mode(Mode::train);
  ASSERT_TRUE(eventually([&] {
    const SessionStatus now = session.status();
    return now.fault && now.fault->find("reconnecting failed: the robot's port is gone") !=
                            std::string::npos;
  }));
  EXPECT_EQ(session.status().mode, Mode::paused);
  // It retries after 0.5 s, then 1 s: a second try comes, and the robot never acted meanwhile.
  const std::size_t acts = log.acts;
  ASSERT_TRUE(eventually([&] { return log.reconnects >= 2u; }));
  EXPECT_EQ(log.acts, acts);
  // Pausing gives up; no more tries.
  session.set_mode(Mode::paused);
  const std::size_t tries = log.reconnects;
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  EXPECT_EQ(log.reconnects, tries);
  // The robot is back: train reconnects and trains.
  log.fail_reconnect = false;
  log.fail_at_act = 0;
  session.set_mode(Mode::train);
  ASSERT_TRUE(eventually([&] { return session.status().mode == Mode::train; }));
  EXPECT_FALSE(session.status().fault.has_value());
}

TEST(TrainingSession, TheRobotsOwnRewardsTrainLikeThePagesInTrainModeOnly) {
  RobotLog log;
  log.robot_reward = 0.5;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  // Each action's answer rewards it, so the session never waits for the page.
  ASSERT_TRUE(eventually([&] { return session.status().rewards >= 5u; }));
  EXPECT_EQ(session.status().last_reward, 0.5);
  session.set_mode(Mode::run);
  const std::uint64_t rewards = session.status().rewards;
  const std::size_t acts = log.acts;
  ASSERT_TRUE(eventually([&] { return log.acts > acts + 5; }));
  EXPECT_EQ(session.status().rewards, rewards);
}

TEST(TrainingSession, ASensorFailureDuringARewardPausesAndRefusesIt) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  log.fail_sense = true;
  EXPECT_THROW(session.reward(0.5), CommandRefused);
  const SessionStatus s = session.status();
  EXPECT_EQ(s.rewards, 0u);
  EXPECT_EQ(s.mode, Mode::paused);
  ASSERT_TRUE(s.fault.has_value());
}

TEST(TrainingSession, AutorewardTrainsHandsFree) {
  RobotLog log;
  SessionConfig c = fast();
  c.autoreward = true;
  c.actions_per_reward = 2;
  TrainingSession session(std::make_unique<ScriptedRobot>(log, /*has_taskmaster=*/true), c);
  ASSERT_TRUE(eventually([&] { return session.status().rewards >= 10u; }));
  EXPECT_FALSE(session.status().waiting_for_reward);
  EXPECT_GE(log.acts, 2 * session.status().rewards);
}

TEST(TrainingSession, AutorewardNeedsATaskmaster) {
  RobotLog log;
  SessionConfig c = fast();
  c.autoreward = true;
  EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), std::invalid_argument);
}

TEST(TrainingSession, BadConfigsAreRefused) {
  RobotLog log;
  for (double rate : {0.0, -1.0, 1001.0, std::nan("")}) {
    SessionConfig c = fast();
    c.rate_hz = rate;
    EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), std::invalid_argument);
  }
  for (std::size_t k : {std::size_t{0}, std::size_t{1001}}) {
    SessionConfig c = fast();
    c.actions_per_reward = k;
    EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), std::invalid_argument);
  }
  for (std::size_t points : {std::size_t{0}, std::size_t{7}, std::size_t{1025}}) {
    SessionConfig c = fast();
    c.kernel_memory = points;
    EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), std::invalid_argument) << points;
  }
  {
    SessionConfig c = fast();
    c.learner = LearnerKind::fido;
    c.kernel_memory = 64;  // the kernel learner's: fido's has none
    EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), std::invalid_argument);
  }
  EXPECT_THROW(TrainingSession(nullptr, fast()), std::invalid_argument);
}

TEST(TrainingSession, CommandsFromManyThreadsAreAllApplied) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  wait_for_an_action(session);
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t) {
    threads.emplace_back([&session, t] {
      for (int i = 0; i < 25; ++i) session.reward((t + i) % 2 ? 0.25 : -0.25);
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(session.status().rewards, 200u);
}

// --- Saving and resuming ---------------------------------------------------------------------

TEST(TrainingSessionModel, AutosavesEveryNRewardsAndResumesAfterARestart) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  RobotLog log;
  const SessionConfig c = saving_to(model, 4);
  {
    TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
    wait_for_an_action(session);
    for (int i = 0; i < 4; ++i) session.reward(0.5);
    ASSERT_TRUE(eventually([&] { return fs::exists(model); }));
    EXPECT_EQ(load_learner(model)->stats().rewards, 4u);
    EXPECT_EQ(session.save().saved_rewards, std::optional<std::uint64_t>(4));
    for (int i = 0; i < 3; ++i) session.reward(-0.5);
  }  // shutdown saves: 7 rewards
  EXPECT_EQ(load_learner(model)->stats().rewards, 7u);
  TrainingSession resumed(std::make_unique<ScriptedRobot>(log), c);
  EXPECT_EQ(resumed.status().rewards, 7u);
  EXPECT_EQ(resumed.status().saved_rewards, std::optional<std::uint64_t>(7));
}

TEST(TrainingSessionModel, ModeChangesSave) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  RobotLog log;
  const SessionConfig c = saving_to(model, 0);
  TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
  wait_for_an_action(session);
  session.reward(0.5);
  session.reward(0.5);
  session.set_mode(Mode::run);
  ASSERT_TRUE(eventually([&] { return fs::exists(model); }));
  ASSERT_TRUE(eventually([&] { return load_learner(model)->stats().rewards == 2u; }));
}

TEST(TrainingSessionModel, ARobotFaultSavesWhatWasLearned) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), saving_to(model, 0));
  wait_for_an_action(session);
  session.reward(0.5);
  session.reward(-0.5);
  EXPECT_FALSE(fs::exists(model));  // no autosave, no mode change yet
  // Once the robot waits for the third reward it has acted for it; the act after it fails.
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  log.fail_at_act = 1;
  session.reward(0.5);
  ASSERT_TRUE(eventually([&] { return session.status().fault.has_value(); }));
  ASSERT_TRUE(eventually([&] { return fs::exists(model); }));
  ASSERT_TRUE(eventually([&] { return load_learner(model)->stats().rewards == 3u; }));
}

TEST(TrainingSessionModel, SaveAndLoadNeedAModelFile) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  EXPECT_THROW(session.save(), CommandRefused);
  EXPECT_THROW(session.load(), CommandRefused);
}

TEST(TrainingSessionModel, LoadingABadFileKeepsTheRunningModel) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  RobotLog log;
  const SessionConfig c = saving_to(model);
  TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
  wait_for_an_action(session);
  session.reward(0.5);
  session.save();
  { std::ofstream(model, std::ios::binary | std::ios::trunc) << "not a model"; }
  EXPECT_THROW(session.load(), CommandRefused);
  EXPECT_EQ(session.status().rewards, 1u);
  EXPECT_EQ(session.reward(0.5).rewards, 2u);
}

TEST(TrainingSessionModel, LoadGoesBackToTheSavedModel) {
  TempDir dir;
  RobotLog log;
  const SessionConfig c = saving_to(dir / "robot.fido", 0);
  TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
  wait_for_an_action(session);
  session.reward(0.5);
  session.save();
  session.reward(0.5);
  session.reward(0.5);
  EXPECT_EQ(session.load().rewards, 1u);
}

TEST(TrainingSessionModel, ABadModelFileAtStartIsAnError) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  { std::ofstream(model, std::ios::binary) << "garbage"; }
  RobotLog log;
  const SessionConfig c = saving_to(model);
  EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), ModelError);
}

TEST(TrainingSessionModel, AModelForAnotherRobotIsRefused) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  ControlSystemConfig other;
  other.state_dims = 3;  // the scripted robot has 2 sensors
  other.action_min = {-1.0};
  other.action_max = {1.0};
  ControlSystem(other).save(model);
  RobotLog log;
  const SessionConfig c = saving_to(model);
  EXPECT_THROW(TrainingSession(std::make_unique<ScriptedRobot>(log), c), std::invalid_argument);
}

TEST(TrainingSessionModel, ResetForgetsAndRestartsTheRobot) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  wait_for_an_action(session);
  session.reward(0.5);
  const SessionStatus s = session.reset();
  EXPECT_EQ(s.rewards, 0u);
  EXPECT_FALSE(s.last_reward.has_value());
  EXPECT_EQ(log.restarts, 1u);
}

TEST(TrainingSession, CommandsAfterShutdownThrow) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  session.shutdown();
  session.shutdown();  // idempotent
  EXPECT_TRUE(session.is_shut_down());
  EXPECT_THROW(session.reward(0.5), std::runtime_error);
  EXPECT_THROW(session.set_mode(Mode::run), std::runtime_error);
}

// --- The learner's kind ----------------------------------------------------------------------

// The saved model's kind: "kernel", "fido" or "discrete".
std::string kind_in(const fs::path& model) {
  const std::unique_ptr<Learner> learner = load_learner(model);
  if (dynamic_cast<const KernelQLearner*>(learner.get())) return "kernel";
  if (dynamic_cast<const ControlSystem*>(learner.get())) return "fido";
  return "discrete";
}

std::vector<char> bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(TrainingSessionLearner, TheDefaultIsTheKernelLearner) {
  EXPECT_EQ(SessionConfig{}.learner, LearnerKind::kernel);
  TempDir dir;
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), saving_to(dir / "robot.fido"));
  EXPECT_EQ(session.status().learner, LearnerKind::kernel);
  wait_for_an_action(session);
  session.reward(0.5);
  session.save();
  EXPECT_EQ(kind_in(dir / "robot.fido"), "kernel");
}

TEST(TrainingSessionLearner, FidoRunsTheControlSystem) {
  TempDir dir;
  RobotLog log;
  SessionConfig c = saving_to(dir / "robot.fido");
  c.learner = LearnerKind::fido;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
  EXPECT_EQ(session.status().learner, LearnerKind::fido);
  wait_for_an_action(session);
  session.reward(0.5);
  session.reward(-0.5);  // the same action again: ControlSystem::learn
  EXPECT_EQ(session.save().rewards, 2u);
  EXPECT_EQ(kind_in(dir / "robot.fido"), "fido");
}

TEST(TrainingSessionLearner, TheKindsParseAndPrint) {
  for (LearnerKind kind : {LearnerKind::kernel, LearnerKind::fido}) {
    EXPECT_EQ(parse_learner_kind(to_string(kind)), kind);
  }
  EXPECT_EQ(to_string(LearnerKind::kernel), "kernel");
  EXPECT_FALSE(parse_learner_kind("discrete").has_value());
  EXPECT_FALSE(parse_learner_kind("Kernel").has_value());
}

// A model of either kind resumes as that kind, whatever config.learner says, with its rewards;
// saving writes the same kind back.
TEST(TrainingSessionLearner, AModelOfEitherKindResumesAsItsOwnKind) {
  for (LearnerKind kind : {LearnerKind::kernel, LearnerKind::fido}) {
    const LearnerKind other = kind == LearnerKind::kernel ? LearnerKind::fido : LearnerKind::kernel;
    TempDir dir;
    const fs::path model = dir / "robot.fido";
    RobotLog log;
    SessionConfig c = saving_to(model, 0);
    c.learner = kind;
    {
      TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
      wait_for_an_action(session);
      for (int i = 0; i < 3; ++i) session.reward(i % 2 ? -0.5 : 0.5);
    }
    ASSERT_EQ(kind_in(model), std::string(to_string(kind)));
    c.learner = other;
    TrainingSession resumed(std::make_unique<ScriptedRobot>(log), c);
    EXPECT_EQ(resumed.status().learner, kind) << to_string(kind);
    EXPECT_EQ(resumed.status().rewards, 3u);
    wait_for_an_action(resumed);
    EXPECT_EQ(resumed.reward(1.0).rewards, 4u);
    EXPECT_EQ(resumed.save().saved_rewards, std::optional<std::uint64_t>(4));
    EXPECT_EQ(kind_in(model), std::string(to_string(kind)));
    EXPECT_EQ(load_learner(model)->stats().rewards, 4u);
  }
}

// The check names both shapes, and nothing is written over the file.
TEST(TrainingSessionLearner, AModelForAnotherRobotIsRefusedWhateverItsKind) {
  for (LearnerKind kind : {LearnerKind::kernel, LearnerKind::fido}) {
    TempDir dir;
    const fs::path model = dir / "robot.fido";
    if (kind == LearnerKind::kernel) {
      KernelQLearnerConfig other;
      other.state_dims = 3;  // the scripted robot has 2 sensors and 1 action in [-1, 1]
      other.action_min = {0.0, 0.0};
      other.action_max = {1.0, 1.0};
      KernelQLearner(other).save(model);
    } else {
      ControlSystemConfig other;
      other.state_dims = 3;
      other.action_min = {0.0, 0.0};
      other.action_max = {1.0, 1.0};
      ControlSystem(other).save(model);
    }
    const std::vector<char> before = bytes_of(model);
    const auto written = fs::last_write_time(model);
    RobotLog log;
    try {
      TrainingSession session(std::make_unique<ScriptedRobot>(log), saving_to(model));
      ADD_FAILURE() << "a " << to_string(kind) << " model for another robot was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("robot.fido"), std::string::npos) << what;
      EXPECT_NE(what.find("3 sensors and 2 actions in [0, 1] x [0, 1]"), std::string::npos) << what;
      EXPECT_NE(what.find("2 sensors and 1 action in [-1, 1]"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string(to_string(kind))), std::string::npos) << what;
    }
    EXPECT_EQ(bytes_of(model), before) << to_string(kind);
    EXPECT_EQ(fs::last_write_time(model), written) << to_string(kind);
    EXPECT_EQ(log.acts, 0u);
  }
}

TEST(TrainingSessionLearner, LoadRefusesAModelForAnotherRobotAndKeepsTheRunningOne) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), saving_to(model, 0));
  wait_for_an_action(session);
  session.reward(0.5);
  session.save();
  KernelQLearnerConfig other;
  other.state_dims = 5;
  other.action_min = {-1.0};
  other.action_max = {1.0};
  KernelQLearner(other).save(model);
  try {
    session.load();
    ADD_FAILURE() << "loaded a model for another robot";
  } catch (const CommandRefused& e) {
    EXPECT_NE(std::string(e.what()).find("5 sensors"), std::string::npos) << e.what();
  }
  EXPECT_EQ(session.status().rewards, 1u);
  EXPECT_EQ(session.reward(0.5).rewards, 2u);
}

// Load takes whatever kind the file holds now.
TEST(TrainingSessionLearner, LoadSwitchesToTheKindInTheFile) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), saving_to(model, 0));
  ASSERT_EQ(session.status().learner, LearnerKind::kernel);
  EXPECT_EQ(session.status().credit_rule, "scaled");
  ControlSystemConfig fido;
  fido.state_dims = 2;
  fido.action_min = {-1.0};
  fido.action_max = {1.0};
  ControlSystem(fido).save(model);
  const SessionStatus loaded = session.load();
  EXPECT_EQ(loaded.learner, LearnerKind::fido);
  EXPECT_EQ(loaded.credit_rule, "relative");  // the rule follows the learner (none was asked for)
  EXPECT_FALSE(loaded.waiting_for_reward);
  // A reward applies to an action taken after the load.
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  EXPECT_EQ(session.reward(0.5).rewards, 1u);
}

TEST(TrainingSessionLearner, ADiscreteModelIsRefusedByName) {
  TempDir dir;
  const fs::path model = dir / "robot.fido";
  DiscreteQLearnerConfig discrete;
  discrete.state_dims = 2;
  discrete.actions = {{-1.0}, {0.0}, {1.0}};
  DiscreteQLearner(discrete).save(model);
  const std::vector<char> before = bytes_of(model);
  RobotLog log;
  try {
    TrainingSession session(std::make_unique<ScriptedRobot>(log), saving_to(model));
    ADD_FAILURE() << "a discrete model was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("discrete"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bytes_of(model), before);
}

// The kernel learner's uncertainty is a share of its prior sd: 1 before it has chosen, in [0, 1]
// while it trains; the status carries it.
TEST(TrainingSessionLearner, TheKernelLearnersUncertaintyIsAShareInZeroOne) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), fast());
  wait_for_an_action(session);
  for (int i = 0; i < 10; ++i) {
    const SessionStatus s = session.reward(i % 2 ? 1.0 : -1.0);
    EXPECT_GE(s.uncertainty, 0.0);
    EXPECT_LE(s.uncertainty, 1.0);
  }
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  const SessionStatus s = session.status();
  EXPECT_GE(s.uncertainty, 0.0);
  EXPECT_LT(s.uncertainty, 1.0);  // it has seen this state ten times
}

// --- The simulated robot ---------------------------------------------------------------------

TEST(TrainingSessionSim, TheTargetCanBeDraggedAndTheSnapshotShowsIt) {
  TrainingSession session(std::make_unique<SimRobot>("drive", 1), frozen(Mode::paused));
  session.move_object("target", {123.0, -45.0});
  const auto world = session.world_json();
  ASSERT_TRUE(world);
  EXPECT_NE(world->find("\"target\":{\"radius\":60.0,\"x\":123.0,\"y\":-45.0}"), std::string::npos)
      << *world;
  EXPECT_THROW(session.move_object("ball", {0.0, 0.0}), CommandRefused);
  EXPECT_THROW(session.move_object("target", {std::nan(""), 0.0}), std::invalid_argument);
  std::uint64_t version = 0;
  const auto doc = session.snapshot_json(&version);
  EXPECT_EQ(doc->rfind("{\"status\":", 0), 0u);
  EXPECT_NE(doc->find("\"world\":{"), std::string::npos);
  EXPECT_GT(version, 0u);
}

TEST(TrainingSessionSim, TheLineTaskHasNoTargetToDrag) {
  TrainingSession session(std::make_unique<SimRobot>("line", 1), frozen(Mode::paused));
  EXPECT_THROW(session.move_object("target", {1.0, 1.0}), CommandRefused);
}

TEST(TrainingSessionSim, OtherRobotsHaveNoWorld) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), frozen(Mode::paused));
  EXPECT_EQ(session.world_json(), nullptr);
  EXPECT_THROW(session.move_object("target", {1.0, 1.0}), CommandRefused);
}

TEST(TrainingSessionSim, AMotorCanBeUnpluggedByHandAndAResetPlugsItBack) {
  TrainingSession session(std::make_unique<SimRobot>("fetch", 1), frozen(Mode::paused));
  EXPECT_NE(session.world_json()->find("\"plugged\":[true,true,true]"), std::string::npos);
  EXPECT_NE(session.world_json()->find("\"draggable\":[\"ball\"]"), std::string::npos);
  session.unplug_motor(2);  // 1-based: the second wheel
  EXPECT_NE(session.world_json()->find("\"plugged\":[true,false,true]"), std::string::npos)
      << *session.world_json();
  EXPECT_NE(session.world_json()->find("{\"angle\":0.0,\"plugged\":true}"), std::string::npos);
  EXPECT_THROW(session.unplug_motor(0), std::invalid_argument);
  EXPECT_THROW(session.unplug_motor(4), std::invalid_argument);
  session.move_object("ball", {40.0, 90.0});
  EXPECT_NE(session.world_json()->find("\"ball\":{\"radius\":20.0,\"x\":40.0,\"y\":90.0}"),
            std::string::npos)
      << *session.world_json();
  session.reset();
  EXPECT_NE(session.world_json()->find("\"plugged\":[true,true,true]"), std::string::npos);
}

TEST(TrainingSessionSim, RobotsWithoutMotorsToUnplugRefuse) {
  TrainingSession drive(std::make_unique<SimRobot>("drive", 1), frozen(Mode::paused));
  EXPECT_THROW(drive.unplug_motor(1), CommandRefused);
  TrainingSession arm(std::make_unique<SimRobot>("draw-square", 1), frozen(Mode::paused));
  EXPECT_THROW(arm.unplug_motor(1), CommandRefused);
  RobotLog log;
  TrainingSession real(std::make_unique<ScriptedRobot>(log), frozen(Mode::paused));
  EXPECT_THROW(real.unplug_motor(1), CommandRefused);
}

// Thing Three has no World: its snapshot is the arm's ("body": "arm"), and the ping-pong ball is
// dragged in it as a world's ball is.
TEST(TrainingSessionSim, TheArmTasksPublishTheArm) {
  TrainingSession square(std::make_unique<SimRobot>("draw-square", 1), frozen(Mode::paused));
  ASSERT_TRUE(square.world_json());
  const nlohmann::json w = nlohmann::json::parse(*square.world_json());
  EXPECT_EQ(w.at("body"), "arm");
  const nlohmann::json& a = w.at("arm");
  EXPECT_EQ(a.at("joints").size(), 5u);
  EXPECT_EQ(a.at("waypoints").size(), 4u);
  EXPECT_EQ(a.at("waypoints")[0], (nlohmann::json{{"x", 130.0}, {"y", -40.0}, {"z", 0.0}}));
  EXPECT_TRUE(a.at("waypoint").is_number());
  EXPECT_EQ(a.at("pen").size(), 1u);
  EXPECT_EQ(a.at("reach"), 300.0);
  EXPECT_EQ(a.at("base_height"), 80.0);
  ASSERT_EQ(a.at("sonars").size(), 2u);
  for (const char* key : {"yaw", "height", "half_width", "max_range", "range"}) {
    EXPECT_TRUE(a.at("sonars")[0].at(key).is_number()) << key;
  }
  // The pen is at a waypoint, on the table.
  EXPECT_NEAR(a.at("tool").at("z").get<double>(), 0.0, 1e-6);
  EXPECT_TRUE(a.at("ball").is_null());
  EXPECT_TRUE(w.at("draggable").empty());
  EXPECT_THROW(square.move_object("ball", {150.0, 0.0}), CommandRefused);
  EXPECT_THROW(square.unplug_motor(1), CommandRefused);

  TrainingSession pong(std::make_unique<SimRobot>("ping-pong", 1), frozen(Mode::paused));
  nlohmann::json p = nlohmann::json::parse(*pong.world_json());
  EXPECT_EQ(p.at("draggable"), nlohmann::json::array({"ball"}));
  EXPECT_EQ(p.at("ball"), p.at("arm").at("ball"));
  EXPECT_TRUE(p.at("arm").at("waypoint").is_null());
  pong.move_object("ball", {180.0, 0.0});
  p = nlohmann::json::parse(*pong.world_json());
  EXPECT_NEAR(p.at("ball").at("y").get<double>(), 0.0, 1e-9);
  EXPECT_GT(p.at("ball").at("x").get<double>(), 100.0);
}

TEST(TrainingSessionSim, TheLineOfLineFollowingCanBeDragged) {
  TrainingSession session(std::make_unique<SimRobot>("line-following", 1), frozen(Mode::paused));
  nlohmann::json w = nlohmann::json::parse(*session.world_json());
  EXPECT_EQ(w.at("body"), "kiwi");
  EXPECT_EQ(w.at("draggable"), nlohmann::json::array({"line"}));
  session.move_object("line", {0.0, 150.0});
  w = nlohmann::json::parse(*session.world_json());
  EXPECT_EQ(w.at("line").at("y"), 150.0);
  EXPECT_EQ(w.at("view").at("y"), 150.0);  // the view follows the line
}

TEST(TrainingSessionSim, UnknownTasksAreRefused) {
  EXPECT_THROW(SimRobot("juggle", 1), std::invalid_argument);
}

TEST(TrainingSessionSim, WaitForChangeWakesOnAChange) {
  TrainingSession session(std::make_unique<SimRobot>("float", 1), frozen(Mode::paused));
  std::uint64_t seen = 0;
  session.snapshot_json(&seen);
  std::thread mover([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    session.move_object("beacon", {10.0, 10.0});
  });
  const std::uint64_t now = session.wait_for_change(seen, std::chrono::seconds(5));
  mover.join();
  EXPECT_GT(now, seen);
}


// --- The live pace (issue 20) -------------------------------------------------------------------

SessionConfig live(double rate_hz = 50) {
  SessionConfig c = fast();
  c.rate_hz = rate_hz;
  c.pace = Pace::live;
  c.credit.window_min = 0.05;
  c.credit.window_max = 0.25;
  return c;
}

TEST(TrainingSessionLive, TheRobotKeepsActingWithoutWaitingForARewardAndARewardReachesTheWindow) {
  RobotLog log;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), live());
  ASSERT_TRUE(eventually([&] { return session.status().actions >= 20; }));
  EXPECT_FALSE(session.status().waiting_for_reward);
  const SessionStatus after = session.reward(1.0);
  // 50 Hz and a 0.2 s window: about 10 steps, each 0.05-0.25 s (the oldest up to a step more)
  // before the reward, numbered among the actions taken.
  ASSERT_TRUE(after.last_credited.has_value());
  EXPECT_GE(*after.last_credited, 5u);
  EXPECT_LE(*after.last_credited, 16u);
  EXPECT_EQ(after.credited_actions.size(), *after.last_credited);
  EXPECT_EQ(after.rewards, *after.last_credited);  // one learning step per transition reached
  EXPECT_EQ(after.given_rewards, 1u);              // but one reward from the person
  const SessionStatus second = session.reward(-1.0);
  EXPECT_EQ(second.given_rewards, 2u);
  EXPECT_EQ(second.rewards, after.rewards + *second.last_credited);
  for (std::size_t i = 0; i < after.credited_actions.size(); ++i) {
    EXPECT_GE(after.credited_actions[i], 1u);
    EXPECT_LE(after.credited_actions[i], after.actions);
    if (i > 0) {
      EXPECT_GT(after.credited_actions[i], after.credited_actions[i - 1]);
    }
    EXPECT_GE(after.credited_delays[i], 0.05 - 1e-9);
    EXPECT_LE(after.credited_delays[i], 0.25 + 0.1);
  }
  EXPECT_EQ(after.pace, Pace::live);
  EXPECT_EQ(after.credit_window_min, 0.05);
  EXPECT_EQ(after.credit_window_max, 0.25);
  EXPECT_EQ(after.credit_rule, "scaled");  // the kernel learner's default rule
}

TEST(TrainingSessionLive, TheCreditRuleIsTheOneAskedForOrTheLearnersDefault) {
  for (const auto& [kind, rule, expected] :
       std::vector<std::tuple<LearnerKind, std::optional<CreditRule>, std::string>>{
           {LearnerKind::kernel, std::nullopt, "scaled"},
           {LearnerKind::fido, std::nullopt, "relative"},
           {LearnerKind::kernel, CreditRule::most_likely, "most_likely"}}) {
    RobotLog log;
    SessionConfig c = live();
    c.learner = kind;
    c.credit_rule = rule;
    TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
    EXPECT_EQ(session.status().credit_rule, expected);
  }
}

TEST(TrainingSessionLive, ANewKernelModelSearchesTheLocalScaleAtEitherPace) {
  // A new kernel learner has the default config at either pace, and it searches the local scale.
  for (const Pace pace : {Pace::live, Pace::lockstep}) {
    TempDir dir;
    RobotLog log;
    SessionConfig c = pace == Pace::live ? live() : fast();
    c.model = dir / "model.fido";
    {
      TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
      session.save();
    }
    const KernelQLearner saved = KernelQLearner::load(*c.model);
    EXPECT_EQ(saved.config().local_variance_scales, (std::vector<double>{0.1, 0.3, 1.0, 3.0}))
        << to_string(pace);
  }
}

// The memory a new kernel learner gets: the default's, the credit rule mixture's at the live pace,
// or what kernel_memory asks for at either pace; a model file keeps the memory it was saved with.
TEST(TrainingSessionLive, ANewKernelModelsMemoryIsTheDefaultTheRulesOrTheOneAskedFor) {
  struct Case {
    Pace pace;
    std::optional<CreditRule> rule;
    std::optional<std::size_t> memory;
    std::size_t expected;
  };
  for (const Case& k : std::vector<Case>{{Pace::lockstep, std::nullopt, std::nullopt, 128},
                                         {Pace::live, std::nullopt, std::nullopt, 128},
                                         {Pace::live, CreditRule::mixture, std::nullopt, kLiveMixtureMemory},
                                         {Pace::live, CreditRule::mixture, 256, 256},
                                         {Pace::lockstep, std::nullopt, 64, 64},
                                         {Pace::live, CreditRule::scaled, 8, 8}}) {
    TempDir dir;
    RobotLog log;
    SessionConfig c = k.pace == Pace::live ? live() : fast();
    c.credit_rule = k.rule;
    c.kernel_memory = k.memory;
    c.model = dir / "model.fido";
    {
      TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
      session.save();
    }
    EXPECT_EQ(KernelQLearner::load(*c.model).config().memory_capacity, k.expected)
        << to_string(k.pace) << " " << k.memory.value_or(0);
    // Started again on the file with another memory asked for, it keeps the file's.
    c.kernel_memory = 32;
    {
      TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
      session.save();
    }
    EXPECT_EQ(KernelQLearner::load(*c.model).config().memory_capacity, k.expected);
  }
}

TEST(TrainingSessionLive, ARewardRightAfterTrainingStartsReachesNothingAndLearnsNothing) {
  RobotLog log;
  SessionConfig c = live(5);  // a step every 0.2 s
  c.credit.window_min = 0.5;
  c.credit.window_max = 1.0;
  TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
  ASSERT_TRUE(eventually([&] { return session.status().actions >= 1; }));
  const SessionStatus after = session.reward(1.0);  // the first action is < 0.5 s old
  EXPECT_EQ(after.last_credited, 0u);
  EXPECT_EQ(after.rewards, 0u);
  EXPECT_EQ(after.given_rewards, 0u);  // it reached nothing: not counted
  EXPECT_FALSE(after.last_reward.has_value());
}

TEST(TrainingSessionLive, BothLearnersTrainAndAPauseForgetsTheSteps) {
  for (LearnerKind kind : {LearnerKind::kernel, LearnerKind::fido}) {
    RobotLog log;
    SessionConfig c = live();
    c.learner = kind;
    TrainingSession session(std::make_unique<ScriptedRobot>(log), c);
    ASSERT_TRUE(eventually([&] { return session.status().actions >= 20; }));
    EXPECT_GT(*session.reward(0.5).last_credited, 0u) << to_string(kind);
    session.set_mode(Mode::paused);
    EXPECT_THROW(session.reward(0.5), CommandRefused);  // paused
    const std::uint64_t paused_at = session.status().actions;
    session.set_mode(Mode::train);
    ASSERT_TRUE(eventually([&] { return session.status().actions >= paused_at + 2; }));
    // The steps before the pause are forgotten: a reward reaches only those after it.
    for (std::uint64_t id : session.reward(0.5).credited_actions) {
      EXPECT_GT(id, paused_at) << to_string(kind);
    }
  }
}

TEST(TrainingSessionLive, ABadWindowOrAutorewardIsRefused) {
  SessionConfig c = live();
  c.credit.window_min = 1.0;
  c.credit.window_max = 0.5;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = live();
  c.autoreward = true;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_EQ(parse_pace("live"), Pace::live);
  EXPECT_EQ(parse_pace("lockstep"), Pace::lockstep);
  EXPECT_FALSE(parse_pace("fast").has_value());
}

}  // namespace
}  // namespace fido::serve

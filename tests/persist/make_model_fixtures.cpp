// make_model_fixtures DIR: writes the model fixtures of the current format version into DIR
// (tests/data/models/), for tests/persist/model_fixtures_test.cpp.
//
// For each shape below it trains a learner with fixed seeds and writes
//   <learner>_v<version>_<shape>.fido      the model, as save() writes it;
//   <learner>_v<version>_<shape>.expected  what the learner that wrote it said: its stats, whether
//                                          an action is pending, and its greedy action for a few
//                                          probe states (C99 hex floats, exact).
// The files of every version stay in the repository forever: a build that cannot load them, or
// loads them into a learner that acts differently, has broken users' saved models. Run it once per
// format version, after the version's last change (docs in src/persist/archive.h); never rerun it
// for an old version, since a fixture must come from the code that wrote that version.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/kernel_q_learner.h"
#include "fido/learner.h"
#include "fido/rng.h"
#include "fido/scalar.h"
#include "persist/model_format.h"

namespace {

namespace fs = std::filesystem;

std::string hex(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

std::string hex_list(const std::vector<double>& values) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : " ") + hex(v);
  return out;
}

std::vector<double> random_state(fido::Rng& rng, std::size_t dims, double scale = 1.0) {
  std::vector<double> s(dims);
  for (double& v : s) v = rng.uniform(-scale, scale);
  return s;
}

// `rewards` rounds of choose_action / reward with states and rewards drawn from `world_seed`; then,
// when `leave_pending`, one more choose_action, so that the file holds a pending action.
void train(fido::Learner& learner, std::size_t state_dims, std::uint64_t world_seed, int rewards,
           bool leave_pending) {
  fido::Rng world(world_seed);
  std::vector<double> state = random_state(world, state_dims);
  for (int i = 0; i < rewards; ++i) {
    learner.choose_action(state);
    const double r = world.uniform(-1.0, 1.0);
    state = random_state(world, state_dims);
    learner.reward(r, state);
  }
  if (leave_pending) learner.choose_action(state);
}

template <class L>
void write_fixture(const fs::path& dir, const std::string& learner_name, const std::string& shape,
                   const L& learner, std::size_t state_dims, bool pending) {
  const std::string base =
      learner_name + "_v" + std::to_string(fido::persist::kFormatVersion) + "_" + shape;
  learner.save(dir / (base + ".fido"));
  std::ofstream out(dir / (base + ".expected"));
  const fido::LearnerStats s = learner.stats();
  out << "# " << base << ".fido: written by tests/persist/make_model_fixtures.cpp\n";
  out << "# made by a " << (sizeof(fido::Scalar) == 8 ? "double" : "float") << " build\n";
  out << "format_version " << fido::persist::kFormatVersion << "\n";
  out << "state_dims " << state_dims << "\n";
  out << "pending " << (pending ? 1 : 0) << "\n";
  out << "rewards " << s.rewards << "\n";
  out << "replay_size " << s.replay_size << "\n";
  out << "hidden_neurons " << s.hidden_neurons << "\n";
  out << "wires " << s.wires << "\n";
  out << "actions " << s.actions << "\n";
  out << "architecture_changes " << s.architecture_changes << "\n";
  out << "temperature " << hex(s.temperature) << "\n";
  // Probe states: inside the usual range, and one far outside it.
  fido::Rng probes(4242);
  for (int i = 0; i < 6; ++i) {
    const std::vector<double> state = random_state(probes, state_dims, i == 5 ? 40.0 : 1.0);
    out << "probe " << hex_list(state) << " -> " << hex_list(learner.best_action(state)) << "\n";
  }
  std::printf("%s: %zu rewards, %zu hidden, %zu wires, %zu actions, %zu replayed, %llu "
              "architecture changes, %s\n",
              base.c_str(), static_cast<std::size_t>(s.rewards), s.hidden_neurons, s.wires,
              s.actions, s.replay_size, static_cast<unsigned long long>(s.architecture_changes),
              pending ? "pending" : "not pending");
}

fido::ControlSystemConfig box(std::size_t state_dims, std::vector<double> lo,
                              std::vector<double> hi, std::uint64_t seed) {
  fido::ControlSystemConfig c;
  c.state_dims = state_dims;
  c.action_min = std::move(lo);
  c.action_max = std::move(hi);
  c.seed = seed;
  return c;
}

void control_system_fixtures(const fs::path& dir) {
  const auto make = [&](const std::string& shape, const fido::ControlSystemConfig& c, int rewards,
                        bool pending) {
    fido::ControlSystem l(c);
    train(l, c.state_dims, 100 + c.seed, rewards, pending);
    write_fixture(dir, "control_system", shape, l, c.state_dims, pending);
  };
  // Flash's shape (1 sensor, 1 output), never trained.
  fido::ControlSystemConfig flash = box(1, {0.0}, {1.0}, 7);
  flash.replay_capacity = 16;
  make("1x1_fresh", flash, 0, false);

  // Two sensors, two outputs; trained past a wrapped replay ring and several architecture steps
  // (16-64 replays, which change the shape more often than the defaults), an action pending.
  fido::ControlSystemConfig drive = box(2, {-1.0, 0.0}, {1.0, 5.0}, 5);
  drive.replay_capacity = 32;
  drive.architecture_interval = 20;
  drive.spsa_sample = 16;
  drive.replay_min = 16;
  drive.replay_max = 64;
  make("2x2_trained_pending", drive, 120, true);

  // Two hidden layers of ReLU, Adadelta, fixed temperature, no replay or architecture search, wires
  // at the centre, five wires.
  fido::ControlSystemConfig deep = box(3, {-2.0}, {2.0}, 11);
  deep.hidden_layers = {6, 5};
  deep.hidden_activation = fido::nn::Activation::relu;
  deep.trainer = {fido::nn::TrainerKind::adadelta, 1.0};
  deep.adaptive_temperature = false;
  deep.experience_replay = false;
  deep.architecture_search = false;
  deep.spread_initial_wires = false;
  deep.wires = 5;
  deep.replay_capacity = 8;  // kept in the file even when unused: keeps it small
  make("3x1_deep_relu_adadelta", deep, 40, false);

  // One sensor, three outputs, SGD with momentum, sigmoid.
  fido::ControlSystemConfig wide = box(1, {0.0, -10.0, 100.0}, {1.0, 10.0, 200.0}, 3);
  wide.hidden_layers = {8};
  wide.hidden_activation = fido::nn::Activation::sigmoid;
  wide.trainer = {fido::nn::TrainerKind::sgd, 0.05, 0.5};
  wide.replay_capacity = 24;
  make("1x3_sgd_sigmoid", wide, 60, false);
}

void discrete_q_learner_fixtures(const fs::path& dir) {
  const auto make = [&](const std::string& shape, const fido::DiscreteQLearnerConfig& c,
                        int rewards, bool pending) {
    fido::DiscreteQLearner l(c);
    train(l, c.state_dims, 200 + c.seed, rewards, pending);
    write_fixture(dir, "discrete_q_learner", shape, l, c.state_dims, pending);
  };
  fido::DiscreteQLearnerConfig flash;
  flash.state_dims = 1;
  flash.actions = fido::action_grid(std::vector<double>{0.0}, std::vector<double>{1.0}, 5);
  flash.seed = 7;
  flash.replay_capacity = 16;
  make("1x1_fresh", flash, 0, false);

  fido::DiscreteQLearnerConfig grid;
  grid.state_dims = 2;
  grid.actions =
      fido::action_grid(std::vector<double>{-1.0, 0.0}, std::vector<double>{1.0, 5.0}, 3);
  grid.seed = 5;
  grid.replay_capacity = 32;
  grid.exploration = fido::Exploration::epsilon_greedy;
  make("2x2_grid_trained_pending", grid, 100, true);

  fido::DiscreteQLearnerConfig deep;
  deep.state_dims = 3;
  deep.actions = {{-1.0}, {0.5}, {2.0}, {7.25}};
  deep.seed = 13;
  deep.hidden_layers = {5, 7};
  deep.hidden_activation = fido::nn::Activation::sigmoid;
  deep.trainer = {fido::nn::TrainerKind::sgd, 0.1, 0.9};
  deep.experience_replay = false;
  deep.replay_capacity = 8;
  make("3x1_deep_sgd_noreplay", deep, 50, false);
}

void kernel_q_learner_fixtures(const fs::path& dir) {
  const auto make = [&](const std::string& shape, const fido::KernelQLearnerConfig& c, int rewards,
                        bool pending) {
    fido::KernelQLearner l(c);
    train(l, c.state_dims, 300 + c.seed, rewards, pending);
    write_fixture(dir, "kernel_q_learner", shape, l, c.state_dims, pending);
  };
  // The shapes of earlier versions: each one's twin is its version-3 file as this build loads and
  // saves it (version-3 files load with the local scale fixed at 1, version-2 files also without
  // the shared action term, and behave as they did). Training them again would not do: a trained
  // shape of version 2 cannot be trained bit for bit since aec77c3 reordered the forward solve's
  // arithmetic, and the version-3 shapes were trained with the grids of their day. Loading and
  // saving keeps the twin a check on how the older files are read.
  const auto resave_version_3 = [&](const std::string& shape, std::size_t state_dims, bool pending) {
    const fido::KernelQLearner l = fido::KernelQLearner::load(dir / ("kernel_q_learner_v3_" + shape + ".fido"));
    write_fixture(dir, "kernel_q_learner", shape, l, state_dims, pending);
  };
  resave_version_3("1x1_fresh", 1, false);
  resave_version_3("2x2_trained_pending", 2, true);
  resave_version_3("3x1_grids_noforgetting", 3, false);
  resave_version_3("2x2_shared", 2, false);

  // Since version 4: the live pace's grids (live_training_config), the local scale searched with
  // the rest; a sweep in progress on a snapshot, an action pending.
  fido::KernelQLearnerConfig local;
  local.state_dims = 2;
  local.action_min = {-1.0, -1.0};
  local.action_max = {1.0, 1.0};
  local.seed = 17;
  local.memory_capacity = 40;
  make("2x2_local_scale", fido::live_training_config(local), 60, true);

  // Since version 5: credit groups (learn_credited), as the live pace's rule mixture makes them:
  // 14 groups of 3-5 transitions after 10 lockstep rewards, in a memory of 40, so that groups
  // have been cut by the oldest leaving and a sweep runs on a snapshot; an action pending.
  fido::KernelQLearnerConfig credited = local;
  credited.seed = 23;
  fido::KernelQLearner l(credited);
  train(l, 2, 323, 10, false);
  fido::Rng world(324);
  for (int g = 0; g < 14; ++g) {
    const std::size_t members = 3 + static_cast<std::size_t>(g % 3);
    std::vector<std::vector<double>> states, actions, nexts;
    std::vector<fido::CreditedTransition> group;
    for (std::size_t j = 0; j < members; ++j) {
      states.push_back(random_state(world, 2));
      actions.push_back(random_state(world, 2));
      nexts.push_back(random_state(world, 2));
    }
    for (std::size_t j = 0; j < members; ++j) {
      group.push_back({states[j], actions[j], nexts[j], j == 0 || j + 1 == members ? 0.05 : 0.3});
    }
    l.learn_credited(group, world.uniform(-1.0, 1.0));
  }
  l.choose_action(random_state(world, 2));
  write_fixture(dir, "kernel_q_learner", "2x2_credited", l, 2, true);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_model_fixtures DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  control_system_fixtures(dir);
  discrete_q_learner_fixtures(dir);
  kernel_q_learner_fixtures(dir);
  return 0;
}

// make_seeds DIR: writes the model fuzz targets' seed corpora, DIR/<target>/<shape>.fido: small
// models of each learner in several shapes (fresh, trained with a wrapped replay ring, an action
// pending, deep, other activations and trainers, no replay), kept small so that the fuzzer runs
// fast. The seeds are committed (fuzz/corpus/); rerun it when the format version changes.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/kernel_q_learner.h"
#include "fido/rng.h"

namespace {

namespace fs = std::filesystem;

void train(fido::Learner& l, std::size_t dims, std::uint64_t seed, int rewards, bool pending) {
  fido::Rng world(seed);
  std::vector<double> s(dims);
  const auto draw = [&] {
    for (double& v : s) v = world.uniform(-1.0, 1.0);
  };
  draw();
  for (int i = 0; i < rewards; ++i) {
    l.choose_action(s);
    const double r = world.uniform(-1.0, 1.0);
    draw();
    l.reward(r, s);
  }
  if (pending) l.choose_action(s);
}

fido::ControlSystemConfig small_cs(std::size_t dims, std::vector<double> lo, std::vector<double> hi) {
  fido::ControlSystemConfig c;
  c.state_dims = dims;
  c.action_min = std::move(lo);
  c.action_max = std::move(hi);
  c.seed = 3;
  c.hidden_layers = {4};
  c.min_hidden = 2;
  c.max_hidden = 6;
  c.max_wires = 6;
  c.replay_capacity = 4;
  c.replay_min = 1;
  c.replay_max = 2;
  c.random_candidates = 2;
  c.local_candidates = 1;
  c.architecture_interval = 5;
  c.spsa_sample = 4;
  c.wire_steps = 2;
  return c;
}

fido::DiscreteQLearnerConfig small_dq(std::size_t dims, std::vector<std::vector<double>> actions) {
  fido::DiscreteQLearnerConfig c;
  c.state_dims = dims;
  c.actions = std::move(actions);
  c.seed = 3;
  c.hidden_layers = {4};
  c.replay_capacity = 4;
  c.replays_per_reward = 2;
  return c;
}

template <class L>
void write(const fs::path& dir, const std::string& shape, L l, std::size_t dims, int rewards, bool pending) {
  train(l, dims, 11, rewards, pending);
  l.save(dir / (shape + ".fido"));
  std::printf("%s/%s.fido: %zu bytes\n", dir.filename().c_str(), shape.c_str(), l.to_bytes().size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const fs::path cs = fs::path(argv[1]) / "control_system_model";
  const fs::path dq = fs::path(argv[1]) / "discrete_q_learner_model";
  fs::create_directories(cs);
  fs::create_directories(dq);
  const fs::path kq = fs::path(argv[1]) / "kernel_q_learner_model";
  fs::create_directories(kq);

  fido::ControlSystemConfig tiny = small_cs(1, {0.0}, {1.0});
  tiny.hidden_layers = {1};
  tiny.min_hidden = 1;
  tiny.max_hidden = 2;
  tiny.wires = 1;
  tiny.min_wires = 1;
  tiny.max_wires = 2;
  tiny.replay_capacity = 1;
  write(cs, "1x1_tiny_pending", fido::ControlSystem(tiny), 1, 3, true);
  write(cs, "1x1_fresh", fido::ControlSystem(small_cs(1, {0.0}, {1.0})), 1, 0, false);
  write(cs, "1x1_trained_pending", fido::ControlSystem(small_cs(1, {0.0}, {1.0})), 1, 12, true);
  fido::ControlSystemConfig two = small_cs(2, {-1.0, 0.0}, {1.0, 5.0});
  two.hidden_layers = {3, 3};
  two.hidden_activation = fido::nn::Activation::relu;
  two.trainer = {fido::nn::TrainerKind::adadelta, 1.0};
  write(cs, "2x2_deep_relu_adadelta", fido::ControlSystem(two), 2, 8, false);
  fido::ControlSystemConfig plain = small_cs(1, {-3.0}, {3.0});
  plain.experience_replay = false;
  plain.architecture_search = false;
  plain.adaptive_temperature = false;
  plain.spread_initial_wires = false;
  plain.hidden_activation = fido::nn::Activation::sigmoid;
  plain.trainer = {fido::nn::TrainerKind::sgd, 0.1, 0.5};
  write(cs, "1x1_no_replay_sgd_sigmoid", fido::ControlSystem(plain), 1, 6, true);

  fido::DiscreteQLearnerConfig tiny_dq = small_dq(1, {{0.0}, {1.0}});
  tiny_dq.hidden_layers = {1};
  tiny_dq.replay_capacity = 1;
  write(dq, "1x2_tiny_pending", fido::DiscreteQLearner(tiny_dq), 1, 3, true);
  write(dq, "1x2_fresh", fido::DiscreteQLearner(small_dq(1, {{0.0}, {1.0}})), 1, 0, false);
  write(dq, "1x3_trained_pending", fido::DiscreteQLearner(small_dq(1, {{0.0}, {0.5}, {1.0}})), 1, 12, true);
  fido::DiscreteQLearnerConfig grid = small_dq(2, {{0.0, 0.0}, {0.0, 1.0}, {1.0, 0.0}, {1.0, 1.0}});
  grid.hidden_layers = {3, 2};
  grid.exploration = fido::Exploration::epsilon_greedy;
  grid.trainer = {fido::nn::TrainerKind::sgd, 0.1, 0.5};
  write(dq, "2x4_deep_epsilon_sgd", fido::DiscreteQLearner(grid), 2, 8, false);
  fido::DiscreteQLearnerConfig off = small_dq(3, {{-1.0}, {2.0}});
  off.experience_replay = false;
  off.hidden_activation = fido::nn::Activation::relu;
  write(dq, "3x2_no_replay_relu", fido::DiscreteQLearner(off), 3, 5, true);

  // The kernel learner: a memory of 6 keeps each seed small, and 10 rewards make points leave it.
  const auto small_kq = [](std::size_t dims, std::vector<double> lo, std::vector<double> hi) {
    fido::KernelQLearnerConfig c;
    c.state_dims = dims;
    c.action_min = std::move(lo);
    c.action_max = std::move(hi);
    c.seed = 3;
    c.memory_capacity = 6;
    c.targets_per_reward = 2;
    c.change_window = 2;
    return c;
  };
  write(kq, "1x1_fresh", fido::KernelQLearner(small_kq(1, {0.0}, {1.0})), 1, 0, false);
  write(kq, "1x1_trained_pending", fido::KernelQLearner(small_kq(1, {0.0}, {1.0})), 1, 10, true);
  fido::KernelQLearnerConfig grids = small_kq(2, {-1.0, 0.0}, {1.0, 5.0});
  grids.state_length_scales = {0.5};
  grids.state_degrees = {1, 2};
  grids.change_window = 0;
  write(kq, "2x2_grids", fido::KernelQLearner(grids), 2, 8, false);
  return 0;
}

// The C++ side of the Python <-> C++ model interchange test (test_interchange.py).
//   model_tool train KIND SEED REWARDS FILE   trains a learner on Flash in C++, saves it to FILE
//   and
//                                             prints its greedy actions
//   model_tool greedy KIND FILE               loads FILE and prints its greedy actions
// KIND is control (fido::ControlSystem), discrete (fido::DiscreteQLearner, 5-level grid) or kernel
// (fido::KernelQLearner). The greedy actions are best_action({i / 10}) for i = 0..10, one a line,
// with 17 significant digits (enough to round-trip a double exactly). Exits 2 on a usage error, 1
// on any exception.
#include <fido/fido.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

void print_greedy(const fido::Learner& learner) {
  for (int i = 0; i <= 10; ++i) std::printf("%.17g\n", learner.best_action({i / 10.0})[0]);
}

template <class L>
void train(L& learner, std::uint64_t seed, int rewards) {
  fido::Rng env(seed + 1000);
  double v = env.uniform();
  for (int i = 0; i < rewards; ++i) {
    const double b = learner.choose_action({v})[0];
    const double r = 1.0 - std::abs(b - v);
    v = env.uniform();
    learner.reward(r, {v});
  }
}

template <class L>
L make(std::uint64_t seed);

template <>
fido::ControlSystem make(std::uint64_t seed) {
  fido::ControlSystemConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  c.seed = seed;
  return fido::ControlSystem(c);
}

template <>
fido::DiscreteQLearner make(std::uint64_t seed) {
  fido::DiscreteQLearnerConfig c;
  c.state_dims = 1;
  const std::vector<double> lo = {0.0}, hi = {1.0};
  c.actions = fido::action_grid(lo, hi, 5);
  c.seed = seed;
  return fido::DiscreteQLearner(c);
}

template <>
fido::KernelQLearner make(std::uint64_t seed) {
  fido::KernelQLearnerConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  c.seed = seed;
  return fido::KernelQLearner(c);
}

template <class L>
int run(const std::vector<std::string>& args) {
  if (args[0] == "train" && args.size() == 5) {
    L learner = make<L>(std::stoull(args[2]));
    train(learner, std::stoull(args[2]), std::stoi(args[3]));
    learner.save(args[4]);
    print_greedy(learner);
    return 0;
  }
  if (args[0] == "greedy" && args.size() == 3) {
    print_greedy(L::load(args[2]));
    return 0;
  }
  std::fprintf(stderr, "usage: model_tool train KIND SEED REWARDS FILE | greedy KIND FILE\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() < 3) return run<fido::ControlSystem>({""});
  try {
    if (args[1] == "control") return run<fido::ControlSystem>(args);
    if (args[1] == "discrete") return run<fido::DiscreteQLearner>(args);
    if (args[1] == "kernel") return run<fido::KernelQLearner>(args);
    return run<fido::ControlSystem>({""});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "model_tool: %s\n", e.what());
    return 1;
  }
}

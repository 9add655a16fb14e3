// Micro-benchmarks of the three learners' per-step cost: choose_action() and reward().
//
// What is measured, and how
// -------------------------
// Every benchmark first warms a fresh learner up with kWarmup choose_action() + reward() steps on
// a learnable task (below), outside the timed loop, so that replay memory is populated and the
// architecture search has already run a few SPSA steps. The timed loop then keeps running the
// same task, so the learner stays in its steady state: each reward() still trains the network,
// replays past experiences and, every `architecture_interval` (50) rewards, runs an architecture
// search step. Those slow calls are part of the average. At the default --benchmark_min_time of
// 0.5 s a reward() of up to 1 ms still runs 500 times per repetition, i.e. at least 10 search
// steps; the counter search_steps reports how many the timed loop actually contained.
//
// Three benchmarks per learner and shape:
//   *_Choose     choose_action() alone, timed by the library. Calling it repeatedly without reward()
//                is allowed: it only replaces the pending action.
//   *_Reward     reward() alone. Each iteration needs a pending action, so choose_action() runs
//                untimed first and reward() alone is timed with std::chrono::steady_clock
//                (UseManualTime). PauseTiming()/ResumeTiming() would do the same job but cost far
//                more than a clock read and add noise; a steady_clock read is ~20 ns against a
//                reward() of tens of microseconds or more. The per-call times are also kept, and
//                the counters p50_us / p99_us / max_us give their distribution within the run
//                (the reported time is the mean, which includes the architecture-search calls).
//                These are wall-clock times, so on a shared machine they include preemption (the
//                multi-millisecond max_us values are mostly scheduler time slices). The counter
//                cpu_us is the mean thread CPU time of reward() alone (CLOCK_THREAD_CPUTIME_ID,
//                a ~0.2 us syscall per read), which is robust to other load on the machine.
//   *_Step       choose_action() + reward() as one timed pair, with no manual clock at all: a
//                cross-check, Step - Choose should agree with Reward.
// Counters hidden / wires / uncertainty / replay show the learner's state at the end of the run;
// search_steps counts the architecture-search steps (every 50th reward) inside the timed loop.
//
// The KernelQLearner (Args: state_dims, action_dims, memory_capacity) runs the same three, plus
//   Kernel_ChoosePrepared  choose_action() for the state the last reward() was given, as a robot's
//                loop calls it (reward() prepared that action), so this is the call's real cost;
//                the same as KernelQ_Choose below, over the kernel learner's shapes and memories.
//                (Kernel_Choose draws a fresh state each call and so measures the full optimistic
//                search, which the usual loop never pays inside choose_action().)
// Its warm-up (300 rewards) fills the memory, so reward() runs at full memory throughout.
//
// Shapes (Args: state_dims, action_dims; every action dimension's box is [0, 1]):
//   {1, 1}   the default config (state_dims 1, action box [0, 1], everything else default)
//   {4, 1}, {16, 1}   state dimensions 1, 4, 16 with one action dimension
//   {4, 2}, {4, 4}    action dimensions 1, 2, 4 with four state dimensions
// The DiscreteQLearner baseline uses a 5-level grid over the same box (fido::action_grid), i.e.
// 5^action_dims discrete actions.
//
// The kernel learner (fido::KernelQLearner, default config) has BM_KernelQ_Choose only, the C++
// side of the Python bindings' per-call cost (bench/python/binding_overhead.py --learner kernel):
// choose_action() for the state the last reward() was given, the robot loop's call, whose action
// reward() prepared (a comparison and a copy). A choose_action() for any other state is a full
// optimistic action search, whose cost depends on the points the learner keeps, so two learners
// warmed up on different random states (C++ and Python) would differ by far more than a binding.
//
// Suggested run:
//   fido_bench_micro --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <benchmark/benchmark.h>

#include <fido/fido.h>

namespace {

constexpr std::size_t kWarmup = 300;       // steps before timing starts
constexpr std::size_t kStatePool = 1024;   // pre-drawn random states, cycled through

// A learnable task, so that uncertainty, exploration temperature and the number of replays per
// reward settle as they would in real use (a random reward would keep uncertainty high and the
// replay count at its minimum, which flatters reward()). Action j should copy state[j % dims];
// states lie in [0, 1] like the action box. Reward in [-1, 1].
double task_reward(std::span<const double> state, std::span<const double> action) {
  double error = 0.0;
  for (std::size_t j = 0; j < action.size(); ++j) error += std::abs(action[j] - state[j % state.size()]);
  return 1.0 - 2.0 * error / static_cast<double>(action.size());
}

// This thread's CPU time in seconds (0 where the clock is missing).
double thread_cpu_seconds() {
#if defined(CLOCK_THREAD_CPUTIME_ID)
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
#else
  return 0.0;
#endif
}

// Random states in [0, 1]^dims from fido::Rng, drawn before timing.
class StatePool {
 public:
  StatePool(std::size_t dims, std::uint64_t seed) : dims_(dims), values_(dims * kStatePool) {
    fido::Rng rng(seed);
    for (double& v : values_) v = rng.uniform();
  }
  std::span<const double> next() {
    const std::span<const double> s(values_.data() + index_ * dims_, dims_);
    index_ = (index_ + 1) % kStatePool;
    return s;
  }

 private:
  std::size_t dims_;
  std::vector<double> values_;
  std::size_t index_ = 0;
};

struct Shape {
  std::size_t state_dims;
  std::size_t action_dims;
};

Shape shape_of(const benchmark::State& st) {
  return {static_cast<std::size_t>(st.range(0)), static_cast<std::size_t>(st.range(1))};
}

fido::ControlSystem make_control_system(Shape shape) {
  fido::ControlSystemConfig config;  // defaults otherwise
  config.state_dims = shape.state_dims;
  config.action_min.assign(shape.action_dims, 0.0);
  config.action_max.assign(shape.action_dims, 1.0);
  config.seed = 1;
  return fido::ControlSystem(config);
}

fido::DiscreteQLearner make_discrete(Shape shape) {
  const std::vector<double> lo(shape.action_dims, 0.0), hi(shape.action_dims, 1.0);
  fido::DiscreteQLearnerConfig config;  // defaults otherwise
  config.state_dims = shape.state_dims;
  config.actions = fido::action_grid(lo, hi, 5);
  config.seed = 1;
  return fido::DiscreteQLearner(config);
}

fido::KernelQLearner make_kernel_sized(Shape shape, std::size_t memory) {
  fido::KernelQLearnerConfig config;  // defaults otherwise
  config.state_dims = shape.state_dims;
  config.action_min.assign(shape.action_dims, 0.0);
  config.action_max.assign(shape.action_dims, 1.0);
  config.memory_capacity = memory;
  config.seed = 1;
  return fido::KernelQLearner(config);
}

fido::KernelQLearner make_kernel(Shape shape) { return make_kernel_sized(shape, fido::KernelQLearnerConfig{}.memory_capacity); }

// One step of the task: choose for `state`, reward it, observe `next`. Returns the next state.
std::span<const double> step(fido::Learner& learner, StatePool& pool, std::span<const double> state) {
  const std::vector<double> action = learner.choose_action(state);
  const std::span<const double> next = pool.next();
  learner.reward(task_reward(state, action), next);
  return next;
}

std::span<const double> warm_up(fido::Learner& learner, StatePool& pool) {
  std::span<const double> state = pool.next();
  for (std::size_t i = 0; i < kWarmup; ++i) state = step(learner, pool, state);
  return state;
}

template <typename LearnerT>
void report_state(benchmark::State& st, const LearnerT& learner, std::uint64_t rewards_before) {
  const fido::LearnerStats s = learner.stats();
  if constexpr (std::is_same_v<LearnerT, fido::ControlSystem>) {
    if (learner.config().architecture_search) {
      const std::uint64_t interval = learner.config().architecture_interval;
      st.counters["search_steps"] = static_cast<double>(s.rewards / interval - rewards_before / interval);
    }
  }
  st.counters["hidden"] = static_cast<double>(s.hidden_neurons);
  st.counters["wires"] = static_cast<double>(s.wires);
  st.counters["uncertainty"] = s.uncertainty;
  st.counters["replay"] = static_cast<double>(s.replay_size);
}

template <typename MakeLearner>
void bench_choose(benchmark::State& st, MakeLearner make) {
  auto learner = make(shape_of(st));
  StatePool pool(shape_of(st).state_dims, 42);
  warm_up(learner, pool);
  const std::uint64_t rewards_before = learner.stats().rewards;
  for (auto _ : st) {
    std::vector<double> action = learner.choose_action(pool.next());
    benchmark::DoNotOptimize(action.data());
    benchmark::ClobberMemory();
  }
  report_state(st, learner, rewards_before);
}

// choose_action() for the state the last reward() prepared the action for, again and again.
template <typename MakeLearner>
void bench_choose_prepared(benchmark::State& st, MakeLearner make) {
  auto learner = make(shape_of(st));
  StatePool pool(shape_of(st).state_dims, 42);
  const std::span<const double> state = warm_up(learner, pool);
  const std::uint64_t rewards_before = learner.stats().rewards;
  for (auto _ : st) {
    std::vector<double> action = learner.choose_action(state);
    benchmark::DoNotOptimize(action.data());
    benchmark::ClobberMemory();
  }
  report_state(st, learner, rewards_before);
}

// Times one call per iteration (manual time), and reports the percentiles of the calls and their
// mean thread CPU time.
class CallTimer {
 public:
  CallTimer() { per_call_us_.reserve(1 << 16); }
  template <typename Call>
  void time(benchmark::State& st, Call call) {
    using Clock = std::chrono::steady_clock;
    const double cpu_start = thread_cpu_seconds();
    const auto start = Clock::now();
    call();
    const auto stop = Clock::now();
    cpu_seconds_ += thread_cpu_seconds() - cpu_start;
    const double seconds = std::chrono::duration<double>(stop - start).count();
    st.SetIterationTime(seconds);
    per_call_us_.push_back(seconds * 1e6);
  }
  void report(benchmark::State& st) {
    if (per_call_us_.empty()) return;
    std::sort(per_call_us_.begin(), per_call_us_.end());
    const auto at = [&](double q) {
      return per_call_us_[static_cast<std::size_t>(q * static_cast<double>(per_call_us_.size() - 1))];
    };
    st.counters["p50_us"] = at(0.5);
    st.counters["p99_us"] = at(0.99);
    st.counters["max_us"] = per_call_us_.back();
    st.counters["cpu_us"] = cpu_seconds_ * 1e6 / static_cast<double>(per_call_us_.size());
  }

 private:
  std::vector<double> per_call_us_;
  double cpu_seconds_ = 0.0;
};

template <typename MakeLearner>
void bench_reward(benchmark::State& st, MakeLearner make) {
  auto learner = make(shape_of(st));
  StatePool pool(shape_of(st).state_dims, 42);
  std::span<const double> state = warm_up(learner, pool);
  const std::uint64_t rewards_before = learner.stats().rewards;
  CallTimer timer;
  for (auto _ : st) {
    const std::vector<double> action = learner.choose_action(state);  // untimed: the pending action
    const std::span<const double> next = pool.next();
    const double r = task_reward(state, action);
    timer.time(st, [&] { learner.reward(r, next); });
    state = next;
  }
  timer.report(st);
  report_state(st, learner, rewards_before);
}

template <typename MakeLearner>
void bench_step(benchmark::State& st, MakeLearner make) {
  auto learner = make(shape_of(st));
  StatePool pool(shape_of(st).state_dims, 42);
  std::span<const double> state = warm_up(learner, pool);
  const std::uint64_t rewards_before = learner.stats().rewards;
  for (auto _ : st) {
    state = step(learner, pool, state);
    benchmark::ClobberMemory();
  }
  report_state(st, learner, rewards_before);
}

// The kernel learner's benchmarks take the memory capacity as a third argument.
template <typename Bench>
void bench_kernel(benchmark::State& st, Bench bench) {
  const auto memory = static_cast<std::size_t>(st.range(2));
  bench(st, [memory](Shape shape) { return make_kernel_sized(shape, memory); });
}

void BM_Kernel_Choose(benchmark::State& st) {
  bench_kernel(st, [](benchmark::State& s, auto make) { bench_choose(s, make); });
}
void BM_Kernel_ChoosePrepared(benchmark::State& st) {
  bench_kernel(st, [](benchmark::State& s, auto make) { bench_choose_prepared(s, make); });
}
void BM_Kernel_Reward(benchmark::State& st) {
  bench_kernel(st, [](benchmark::State& s, auto make) { bench_reward(s, make); });
}
// At full memory: no forgetting (change_window 0), so that the memory stays at its capacity and
// every reward pays the downdate and the largest hyperparameter candidate; `shared` 0 is the
// kernel without the shared action term (its grid {0}), for the cost the term adds, and
// `searched_scale` 0 the kernel with the local scale fixed at 1 (its grid {1}), for the cost its
// search adds.
void BM_Kernel_RewardFullMemory(benchmark::State& st) {
  const auto memory = static_cast<std::size_t>(st.range(2));
  const bool shared = st.range(3) != 0;
  const bool searched_scale = st.range(4) != 0;
  bench_reward(st, [memory, shared, searched_scale](Shape shape) {
    fido::KernelQLearner base = make_kernel_sized(shape, memory);
    fido::KernelQLearnerConfig config = base.config();
    config.change_window = 0;
    if (!shared) config.shared_action_weights = {0.0};
    if (!searched_scale) config.local_variance_scales = {1.0};
    return fido::KernelQLearner(config);
  });
}
// One live reward under the credit rule mixture (docs/live-training.md): learn_credited() of a
// window of `members` transitions (9 at 10 Hz), at full memory of groups like it, change detector
// off as above. Each call adds `members` points, runs the E-step over every group in memory and
// factors again when a responsibility moves.
void BM_Kernel_LearnCreditedFullMemory(benchmark::State& st) {
  const Shape shape = shape_of(st);
  const auto memory = static_cast<std::size_t>(st.range(2));
  const auto members = static_cast<std::size_t>(st.range(3));
  fido::KernelQLearnerConfig config = make_kernel_sized(shape, memory).config();
  config.change_window = 0;
  fido::KernelQLearner learner(config);
  StatePool pool(shape.state_dims, 42);
  fido::Rng actions(43);
  std::vector<std::vector<double>> states(members), taken(members), nexts(members);
  std::vector<fido::CreditedTransition> group(members);
  const auto next_group = [&]() -> double {
    double r = 0;
    for (std::size_t j = 0; j < members; ++j) {
      const std::span<const double> s = pool.next();
      states[j].assign(s.begin(), s.end());
      taken[j].resize(config.action_dims());
      for (std::size_t d = 0; d < taken[j].size(); ++d) {
        taken[j][d] = actions.uniform(config.action_min[d], config.action_max[d]);
      }
      const std::span<const double> n = pool.next();
      nexts[j].assign(n.begin(), n.end());
      const double w = j == 0 || j + 1 == members ? 0.5 : 1.0;
      group[j] = {states[j], taken[j], nexts[j], w};
      if (j == members / 2) r = task_reward(states[j], taken[j]);  // the rated one
    }
    return r;
  };
  for (std::size_t filled = 0; filled < memory + 2 * members; filled += members) {
    learner.learn_credited(group, next_group());
  }
  const std::uint64_t rewards_before = learner.stats().rewards;
  CallTimer timer;
  for (auto _ : st) {
    const double r = next_group();  // untimed
    timer.time(st, [&] { learner.learn_credited(group, r); });
  }
  timer.report(st);
  report_state(st, learner, rewards_before);
}
void BM_Kernel_Step(benchmark::State& st) {
  bench_kernel(st, [](benchmark::State& s, auto make) { bench_step(s, make); });
}

void BM_ControlSystem_Choose(benchmark::State& st) { bench_choose(st, make_control_system); }
void BM_ControlSystem_Reward(benchmark::State& st) { bench_reward(st, make_control_system); }
void BM_ControlSystem_Step(benchmark::State& st) { bench_step(st, make_control_system); }
void BM_DiscreteQ_Choose(benchmark::State& st) { bench_choose(st, make_discrete); }
void BM_DiscreteQ_Reward(benchmark::State& st) { bench_reward(st, make_discrete); }
void BM_DiscreteQ_Step(benchmark::State& st) { bench_step(st, make_discrete); }
void BM_KernelQ_Choose(benchmark::State& st) { bench_choose_prepared(st, make_kernel); }

void shapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"state_dims", "action_dims"});
  b->Args({1, 1});   // the default config
  b->Args({4, 1});   // state sweep 1, 4, 16 ...
  b->Args({16, 1});
  b->Args({4, 2});   // ... action sweep 1, 2, 4 (with {4, 1})
  b->Args({4, 4});
}

// The range (1-4 state and 1-3 action dimensions) at the default memory, and the memory
// sweep 64, 128, 256 at {4, 2}.
void kernel_shapes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"state_dims", "action_dims", "memory"});
  b->Args({1, 1, 128});
  b->Args({4, 1, 128});
  b->Args({1, 3, 128});
  b->Args({4, 3, 128});
  b->Args({4, 2, 64});
  b->Args({4, 2, 128});
  b->Args({4, 2, 256});
}

BENCHMARK(BM_ControlSystem_Choose)->Apply(shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlSystem_Reward)->Apply(shapes)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControlSystem_Step)->Apply(shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DiscreteQ_Choose)->Apply(shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DiscreteQ_Reward)->Apply(shapes)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DiscreteQ_Step)->Apply(shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KernelQ_Choose)->Apply(shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_Choose)->Apply(kernel_shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_ChoosePrepared)->Apply(kernel_shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_Reward)->Apply(kernel_shapes)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_Step)->Apply(kernel_shapes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_RewardFullMemory)
    ->ArgNames({"state_dims", "action_dims", "memory", "shared", "searched_scale"})
    ->ArgsProduct({{1, 4}, {1, 3}, {128}, {0, 1}, {1}})
    ->Args({4, 2, 128, 0, 1})
    ->Args({4, 2, 128, 1, 1})
    ->Args({4, 2, 128, 1, 0})
    ->Args({4, 3, 128, 1, 0})
    ->Args({4, 2, 256, 1, 1})  // memories the live pace may want (docs/live-training.md, "Memory")
    ->Args({4, 2, 384, 1, 1})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Kernel_LearnCreditedFullMemory)
    ->ArgNames({"state_dims", "action_dims", "memory", "members"})
    ->Args({1, 1, 128, 9})
    ->Args({4, 2, 128, 9})
    ->Args({4, 2, 256, 9})
    ->Args({4, 2, 384, 9})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#if defined(FIDO_SCALAR_FLOAT)
  benchmark::AddCustomContext("fido_scalar", "float");
#else
  benchmark::AddCustomContext("fido_scalar", "double");
#endif
#if defined(FIDO_BENCH_BUILD_TYPE)
  benchmark::AddCustomContext("fido_build_type", FIDO_BENCH_BUILD_TYPE);
#endif
  benchmark::AddCustomContext("warmup_steps", std::to_string(kWarmup));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

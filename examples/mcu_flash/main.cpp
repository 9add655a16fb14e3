// Fido on a microcontroller: a ControlSystem learns the paper's Flash task (set an LED's brightness
// to the light level it senses; docs/benchmark.md) on a Cortex-M4F, inside a 64 KiB heap.
//
// For each of kRuns seeds it trains until the greedy policy passes docs/benchmark.md's predicate
// (the same FlashTask and predicate as `fido bench --task flash`), then keeps training for
// kSteadyRewards more rewards so that the costs include architecture steps (every 100 rewards).
// The architecture steps run between control steps (adapt_architecture()), not inside reward():
// one takes several times a reward's budget, which a control loop cannot wait for.
// It prints, through semihosting, one `key value` line per figure (scripts/ci-arm.sh parses them),
// round-trips the model through to_bytes()/from_bytes() (the board has no file system), and exits
// with 0 only when every run solved the task, the heap stayed within budget and within
// fido::memory_bound(config).
//
// Run: qemu-system-arm -M mps2-an386 -nographic -semihosting -icount shift=0 -kernel mcu_flash.elf
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>
#include <optional>
#include <vector>

#include <fido/fido.h>
#include <fido/sim/benchmark_tasks.h>

#include "board.h"

namespace {

constexpr std::size_t kHeapBudget = 64 * 1024;  // bytes: the budget of docs/small-hardware.md
constexpr std::size_t kRuns = 10;
constexpr std::size_t kCap = 500;            // docs/benchmark.md's iteration cap
constexpr std::size_t kSteadyRewards = 300;  // after solving: three architecture steps
constexpr std::uint64_t kBaseSeed = 1;

// The config the board runs: ControlSystemConfig's defaults (the ones the host bench uses),
// except the architecture search's ceilings. With the defaults (max_hidden 32, max_wires 16) the
// worst-case heap, fido::memory_bound, is about 91 KiB in float: more than the 64 KiB budget,
// although no Flash run comes near it. Ceilings of 16 neurons and 8 wires bring the bound under
// the budget, so that the fit is guaranteed rather than observed.
fido::ControlSystemConfig flash_config(std::uint64_t seed) {
  fido::ControlSystemConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  c.seed = seed;
  c.max_hidden = 16;
  c.max_wires = 8;
  // The firmware takes the architecture steps itself, between control steps, every
  // architecture_interval rewards: the same steps at the same points (tests/api checks that the
  // results are identical), but outside the reward() call whose latency the loop depends on.
  c.architecture_search = false;
  // 16 to 32 replays per reward (default 48 to 96), so that every reward() call, not only the
  // mean, stays within the 1.7 M-instruction budget once the model has grown to its ceilings.
  c.replay_min = 16;
  c.replay_max = 32;
  return c;
}

struct CallCost {
  std::uint64_t total = 0, max = 0, calls = 0;
  void add(std::uint64_t n) {
    total += n;
    max = std::max(max, n);
    ++calls;
  }
  std::uint64_t mean() const { return calls == 0 ? 0 : total / calls; }
};

struct Figures {
  CallCost choose, reward, reward_learning;  // reward_learning: until solved
  CallCost architecture;                     // adapt_architecture(), between control steps
  std::vector<std::size_t> iterations;       // per run; 0 = not solved within kCap
  std::size_t learner_heap = 0;  // training's high-water mark minus what was in use before
  std::size_t heap_to_bytes = 0;  // the same, once to_bytes() has run (learner + its bytes)
  std::size_t bound = 0;
  std::size_t model_bytes = 0;
  bool bytes_round_trip = true;
};

// One run of the benchmark protocol (src/bench/run.cpp), with instruction counts per call.
// The last run also round-trips the model through to_bytes()/from_bytes().
void run_one(std::uint64_t seed, Figures& f, std::size_t heap_before, bool round_trip) {
  fido::sim::FlashTask task;
  std::optional<fido::ControlSystem> learner(flash_config(seed));
  fido::ControlSystem& fido = *learner;
  task.reset(seed);
  std::vector<double> state = task.observe();
  std::size_t solved_at = 0;
  // Until solved (at most kCap iterations), then kSteadyRewards more.
  for (std::size_t i = 1; solved_at == 0 ? i <= kCap : i <= solved_at + kSteadyRewards; ++i) {
    const std::uint64_t t0 = board::instructions();
    const std::vector<double> action = fido.choose_action(state);
    const std::uint64_t t1 = board::instructions();
    const double reward = task.step(action);
    std::vector<double> next = task.observe();
    const std::uint64_t t2 = board::instructions();
    fido.reward(reward, next);
    const std::uint64_t t3 = board::instructions();
    f.choose.add(t1 - t0);
    f.reward.add(t3 - t2);
    if (solved_at == 0) f.reward_learning.add(t3 - t2);
    if (i % fido.config().architecture_interval == 0) {
      const std::uint64_t t4 = board::instructions();
      fido.adapt_architecture();
      f.architecture.add(board::instructions() - t4);
    }
    state = std::move(next);
    if (solved_at == 0 && task.solved(fido)) solved_at = i;
  }
  f.iterations.push_back(solved_at);
  f.learner_heap = std::max(f.learner_heap, board::heap_high_water() - heap_before);
  if (!round_trip) return;

  // As a board would: store the model's bytes, drop the learner, restore it from the bytes.
  const std::vector<double> greedy = fido.best_action({0.3});
  const std::vector<std::uint8_t> bytes = fido.to_bytes();
  f.model_bytes = bytes.size();
  f.heap_to_bytes = board::heap_high_water() - heap_before;
  learner.reset();
  const fido::ControlSystem restored = fido::ControlSystem::from_bytes(bytes);
  f.bytes_round_trip = restored.to_bytes() == bytes && restored.best_action({0.3}) == greedy;
}

std::size_t median(std::vector<std::size_t> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int report(const Figures& f, std::size_t heap_before) {
  std::size_t solved = 0;
  for (std::size_t n : f.iterations) solved += n != 0 ? 1 : 0;
  std::printf("runs %u\n", static_cast<unsigned>(f.iterations.size()));
  std::printf("solved %u\n", static_cast<unsigned>(solved));
  std::printf("iterations");
  for (std::size_t n : f.iterations) std::printf(" %u", static_cast<unsigned>(n));
  std::printf("\n");
  std::printf("median_iterations %u\n", static_cast<unsigned>(median(f.iterations)));
  std::printf("heap_high_water_bytes %u\n", static_cast<unsigned>(board::heap_high_water()));
  std::printf("heap_before_learner_bytes %u\n", static_cast<unsigned>(heap_before));
  std::printf("learner_heap_bytes %u\n", static_cast<unsigned>(f.learner_heap));
  std::printf("heap_with_to_bytes %u\n", static_cast<unsigned>(f.heap_to_bytes));
  std::printf("memory_bound_bytes %u\n", static_cast<unsigned>(f.bound));
  std::printf("heap_budget_bytes %u\n", static_cast<unsigned>(kHeapBudget));
  std::printf("model_bytes %u\n", static_cast<unsigned>(f.model_bytes));
  std::printf("choose_action_instructions_mean %lu\n", static_cast<unsigned long>(f.choose.mean()));
  std::printf("choose_action_instructions_max %lu\n", static_cast<unsigned long>(f.choose.max));
  std::printf("reward_instructions_mean_learning %lu\n", static_cast<unsigned long>(f.reward_learning.mean()));
  std::printf("reward_instructions_mean %lu\n", static_cast<unsigned long>(f.reward.mean()));
  std::printf("reward_instructions_max %lu\n", static_cast<unsigned long>(f.reward.max));
  std::printf("calls %lu\n", static_cast<unsigned long>(f.reward.calls));
  std::printf("architecture_step_instructions_mean %lu\n",
              static_cast<unsigned long>(f.architecture.mean()));
  std::printf("architecture_step_instructions_max %lu\n",
              static_cast<unsigned long>(f.architecture.max));
  std::printf("architecture_steps %lu\n", static_cast<unsigned long>(f.architecture.calls));
  std::printf("bytes_round_trip %s\n", f.bytes_round_trip ? "ok" : "FAILED");

  int status = 0;
  if (solved != f.iterations.size()) {
    std::printf("FAIL: %u of %u runs did not solve flash within %u iterations\n",
                static_cast<unsigned>(f.iterations.size() - solved),
                static_cast<unsigned>(f.iterations.size()), static_cast<unsigned>(kCap));
    status = 1;
  }
  if (f.learner_heap > f.bound) {
    std::printf("FAIL: the learner's heap (%u bytes) exceeds memory_bound (%u bytes)\n",
                static_cast<unsigned>(f.learner_heap), static_cast<unsigned>(f.bound));
    status = 1;
  }
  // (A host stub board counts no heap: its double-precision bound says nothing of the MCU's.)
  if (board::heap_capacity() != 0 && heap_before + f.bound > kHeapBudget) {
    std::printf("FAIL: memory_bound (%u bytes) does not fit the budget beside stdio's %u bytes\n",
                static_cast<unsigned>(f.bound), static_cast<unsigned>(heap_before));
    status = 1;
  }
  if (!f.bytes_round_trip) status = 1;
  return status;
}

}  // namespace

namespace {

// A loop of a known instruction count (2 per iteration: subs, bne), so the log shows that the
// board's counter counts instructions (QEMU -icount shift=0). Hosts report 0.
std::uint64_t calibration_count(std::uint32_t iterations) {
  const std::uint64_t t0 = board::instructions();
#if defined(__arm__)
  __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(iterations) : : "cc");
#else
  (void)iterations;
#endif
  return board::instructions() - t0;
}

}  // namespace

int main() {
  board::start_instruction_counter();
  board::set_heap_limit(kHeapBudget);
  std::printf("fido mcu_flash: scalar %s, heap budget %u bytes\n",
              sizeof(fido::Scalar) == 4 ? "float" : "double", static_cast<unsigned>(kHeapBudget));
  std::printf("calibration_instructions %lu (a loop of 200000 instructions)\n",
              static_cast<unsigned long>(calibration_count(100000)));
  Figures f;
  try {
    f.bound = fido::memory_bound(flash_config(kBaseSeed));
    f.iterations.reserve(kRuns);
    const std::size_t heap_before = board::heap_high_water();
    for (std::size_t r = 0; r < kRuns; ++r) run_one(kBaseSeed + r, f, heap_before, r + 1 == kRuns);
    return report(f, heap_before);
  } catch (const std::bad_alloc&) {
    std::printf("FAIL: out of memory: the %u-byte heap budget is too small (high water %u)\n",
                static_cast<unsigned>(kHeapBudget), static_cast<unsigned>(board::heap_high_water()));
    return 2;
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 2;
  }
}

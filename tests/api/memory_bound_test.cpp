// fido::memory_bound: it bounds the heap a ControlSystem really holds (every allocation counted by
// replacing malloc in this test program), and it is not vacuous: a learner built at its largest
// shape uses at least half of it. (On the microcontroller, examples/mcu_flash checks the bound
// against the board's heap high-water mark.)
#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "fido/rng.h"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(FIDO_TEST_NO_MALLOC_HOOK)
#define FIDO_COUNTS_MALLOC 1
#include <malloc.h>

namespace {

// Live heap bytes (malloc_usable_size of every block) and their peak since the last reset. Eigen
// allocates with malloc, so malloc itself is replaced (glibc lets a program interpose it and
// exports its own as __libc_*); a static or sanitized build skips these tests.
std::size_t g_live = 0;
std::size_t g_peak = 0;

void* counted(void* p) {
  if (p != nullptr) {
    g_live += malloc_usable_size(p);
    g_peak = std::max(g_peak, g_live);
  }
  return p;
}
void uncount(void* p) {
  if (p != nullptr) g_live -= malloc_usable_size(p);
}

}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) { return counted(__libc_malloc(n)); }
void* calloc(std::size_t n, std::size_t size) { return counted(__libc_calloc(n, size)); }
void* realloc(void* p, std::size_t n) {
  uncount(p);
  return counted(__libc_realloc(p, n));
}
void* memalign(std::size_t alignment, std::size_t n) {
  return counted(__libc_memalign(alignment, n));
}
void* aligned_alloc(std::size_t alignment, std::size_t n) { return memalign(alignment, n); }
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  *out = memalign(alignment, n);
  return *out != nullptr ? 0 : ENOMEM;
}
void free(void* p) {
  uncount(p);
  __libc_free(p);
}
}
#endif

namespace {

fido::ControlSystemConfig flash_config(std::uint64_t seed) {
  fido::ControlSystemConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  c.seed = seed;
  return c;
}

// The peak of live bytes over construction and `rewards` steps of the Flash task
// (docs/benchmark.md), with architecture steps every 100 rewards, greedy queries, and the
// learner's destruction.
#if defined(FIDO_COUNTS_MALLOC)
std::size_t measured_peak(const fido::ControlSystemConfig& config, int rewards) {
  const std::size_t before = g_live;
  g_peak = g_live;
  {
    fido::ControlSystem fido(config);
    fido::Rng world(config.seed + 1000);
    double light = world.uniform();
    for (int i = 0; i < rewards; ++i) {
      const double b = fido.choose_action({light})[0];
      const double reward = 1.0 - std::abs(b - light);
      light = world.uniform();
      fido.reward(reward, {light});
      (void)fido.best_action({0.5});
    }
  }
  EXPECT_EQ(g_live, before) << "the learner leaked";
  return g_peak - before;
}

TEST(MemoryBound, BoundsTheHeapOfTheDefaultFlashLearnerOverManySeeds) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const fido::ControlSystemConfig config = flash_config(seed);
    const std::size_t peak = measured_peak(config, 450);
    EXPECT_LE(peak, fido::memory_bound(config)) << "seed " << seed;
  }
}

// Built at its largest shape (initial = max hidden neurons and wires) the learner holds at least
// half of the bound: the formula's terms are real allocations, not padding.
TEST(MemoryBound, IsTightForALearnerAtItsLargestShape) {
  for (std::size_t replay : {16u, 64u, 256u, 2048u}) {
    fido::ControlSystemConfig config = flash_config(3);
    config.hidden_layers = {config.max_hidden};
    config.wires = config.max_wires;
    config.replay_capacity = replay;
    const std::size_t peak = measured_peak(config, 350);
    const std::size_t bound = fido::memory_bound(config);
    EXPECT_LE(peak, bound) << "replay " << replay;
    EXPECT_GE(2 * peak, bound) << "replay " << replay << ": peak " << peak << ", bound " << bound;
    std::printf("replay %zu: peak %zu bytes, bound %zu bytes\n", replay, peak, bound);
  }
}

#endif

TEST(MemoryBound, GrowsWithTheReplayCapacityAndTheLargestShape) {
  fido::ControlSystemConfig small = flash_config(1);
  fido::ControlSystemConfig bigger_replay = small;
  bigger_replay.replay_capacity *= 2;
  fido::ControlSystemConfig bigger_net = small;
  bigger_net.max_hidden *= 2;
  EXPECT_GT(fido::memory_bound(bigger_replay), fido::memory_bound(small));
  EXPECT_GT(fido::memory_bound(bigger_net), fido::memory_bound(small));
}

#if defined(FIDO_COUNTS_MALLOC)
// The kernel learner at full memory, with to_bytes() (its peak) and a copy-free load, for several
// memories and shapes: the bound holds and is within 2x of the peak.
TEST(MemoryBound, BoundsTheKernelLearnersHeap) {
  struct Case {
    std::size_t state_dims, action_dims, memory;
  };
  for (const Case& k : {Case{1, 1, 16}, Case{1, 1, 128}, Case{4, 2, 64}, Case{3, 3, 256}}) {
    fido::KernelQLearnerConfig c;
    c.state_dims = k.state_dims;
    c.action_min.assign(k.action_dims, 0.0);
    c.action_max.assign(k.action_dims, 1.0);
    c.memory_capacity = k.memory;
    c.seed = 3;
    const std::size_t before = g_live;
    g_peak = g_live;
    {
      fido::KernelQLearner l(c);
      fido::Rng world(7);
      std::vector<double> s(k.state_dims);
      for (std::size_t i = 0; i < k.memory + 40; ++i) {
        for (double& v : s) v = world.uniform();
        const auto a = l.choose_action(s);
        l.reward(1.0 - std::abs(a[0] - s[0]), s);
        (void)l.best_action(s);
      }
      const auto bytes = l.to_bytes();
      EXPECT_GT(bytes.size(), 0u);
    }
    EXPECT_EQ(g_live, before) << "the learner leaked";
    const std::size_t peak = g_peak - before, bound = fido::memory_bound(c);
    EXPECT_LE(peak, bound) << "memory " << k.memory;
    EXPECT_GE(2 * peak, bound) << "memory " << k.memory << ": peak " << peak << ", bound " << bound;
    std::printf("kernel %zux%zu memory %zu: peak %zu bytes, bound %zu bytes\n", k.state_dims, k.action_dims,
                k.memory, peak, bound);
  }
}
#endif

TEST(MemoryBound, RejectsAnInvalidConfig) {
  fido::ControlSystemConfig bad = flash_config(1);
  bad.state_dims = 0;
  EXPECT_THROW((void)fido::memory_bound(bad), std::invalid_argument);
}

}  // namespace

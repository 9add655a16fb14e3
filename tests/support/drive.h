// drive(): runs a learner through seeded rounds of choose_action / best_action / reward and
// records what it did, so that two learners (an original and its copy, its loaded model, its
// reset self) can be compared bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fido/learner.h"
#include "fido/rng.h"

namespace fido::testing {

inline std::vector<double> random_state(Rng& rng, std::size_t dims) {
  std::vector<double> s(dims);
  for (double& v : s) v = rng.uniform(-1.0, 1.0);
  return s;
}

// The exact bit patterns, so that -0.0 != 0.0 and NaN == NaN of the same payload.
inline std::vector<std::uint64_t> bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> out;
  out.reserve(values.size());
  for (double v : values) out.push_back(std::bit_cast<std::uint64_t>(v));
  return out;
}

// What a learner did over a run of steps: every chosen and every greedy action, in order.
struct Trace {
  std::vector<std::vector<std::uint64_t>> chosen, best;
};

// Drives `learner` for `steps` choose_action / best_action / reward rounds with states in
// [-1, 1]^state_dims and rewards in [-1, 1] drawn from `input_seed`, so that two learners given
// the same seed see the same world.
inline Trace drive(Learner& learner, std::size_t state_dims, std::uint64_t input_seed, int steps) {
  Rng world(input_seed);
  Trace t;
  std::vector<double> state = random_state(world, state_dims);
  for (int i = 0; i < steps; ++i) {
    t.chosen.push_back(bits(learner.choose_action(state)));
    t.best.push_back(bits(learner.best_action(state)));
    const double r = world.uniform(-1.0, 1.0);
    state = random_state(world, state_dims);
    learner.reward(r, state);
  }
  return t;
}

inline void expect_same_trace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.chosen.size(), b.chosen.size());
  for (std::size_t i = 0; i < a.chosen.size(); ++i) {
    ASSERT_EQ(a.chosen[i], b.chosen[i]) << "choose_action differs at step " << i;
    ASSERT_EQ(a.best[i], b.best[i]) << "best_action differs at step " << i;
  }
}

}  // namespace fido::testing

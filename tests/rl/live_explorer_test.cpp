#include "fido/live_explorer.h"

#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

namespace fido {
namespace {

// A learner whose greedy action is {state[0]} and whose exploring action is {state[0] + 0.5};
// it counts the calls.
class FakeLearner : public Learner {
 public:
  using Learner::best_action;
  using Learner::choose_action;
  std::vector<double> choose_action(std::span<const double> s) override {
    ++chosen;
    return {s[0] + 0.5};
  }
  std::vector<double> best_action(std::span<const double> s) const override {
    ++greedy;
    return {s[0]};
  }
  void reward(double, std::span<const double>) override {}
  void reset() override {}
  LearnerStats stats() const override { return {}; }
  int chosen = 0;
  mutable int greedy = 0;
};

std::vector<double> act_at(LiveExplorer& e, double t, double s, Learner& l) {
  return e.act(t, std::span(&s, 1), l);
}

TEST(LiveExplorer, EveryExploresAtEachStep) {
  FakeLearner l;
  LiveExplorer e;
  for (int k = 0; k < 5; ++k) EXPECT_EQ(act_at(e, 0.1 * k, 0.0, l), std::vector<double>{0.5});
  EXPECT_EQ(l.chosen, 5);
  EXPECT_EQ(l.greedy, 0);
}

TEST(LiveExplorer, HoldExploresOncePerHold) {
  FakeLearner l;
  LiveExplorer e({.mode = ExploreMode::hold, .hold = 0.8});
  std::vector<bool> explored;
  for (int k = 0; k < 17; ++k) {
    const auto a = act_at(e, 0.1 * k, 0.0, l);
    explored.push_back(e.explored());
    EXPECT_DOUBLE_EQ(a[0], e.explored() ? 0.5 : 0.0);
  }
  EXPECT_EQ(l.chosen, 3);  // at 0, 0.8 and 1.6 s (0.1 * 8 carries rounding)
  EXPECT_TRUE(explored[0] && explored[8] && explored[16]);
  EXPECT_FALSE(explored[1] || explored[7] || explored[9]);
}

TEST(LiveExplorer, OffsetKeepsTheExploringOffsetClipped) {
  FakeLearner l;
  LiveExplorer e({.mode = ExploreMode::offset, .hold = 1.0}, {-1.0}, {1.0});
  EXPECT_DOUBLE_EQ(act_at(e, 0.0, 0.0, l)[0], 0.5);
  EXPECT_DOUBLE_EQ(act_at(e, 0.1, 0.2, l)[0], 0.7);  // greedy 0.2 + offset 0.5
  EXPECT_DOUBLE_EQ(act_at(e, 0.2, 0.8, l)[0], 1.0);  // clipped to the box
  EXPECT_EQ(l.chosen, 1);
  e.clear();
  EXPECT_DOUBLE_EQ(act_at(e, 0.3, 0.0, l)[0], 0.5);  // clear(): explores again
  EXPECT_EQ(l.chosen, 2);
}

TEST(LiveExplorer, RepeatRepeatsTheAction) {
  FakeLearner l;
  LiveExplorer e({.mode = ExploreMode::repeat, .hold = 0.5});
  EXPECT_DOUBLE_EQ(act_at(e, 0.0, 0.0, l)[0], 0.5);
  EXPECT_DOUBLE_EQ(act_at(e, 0.2, 0.3, l)[0], 0.5);
  EXPECT_DOUBLE_EQ(act_at(e, 0.5, 0.3, l)[0], 0.8);
  EXPECT_EQ(l.chosen, 2);
  EXPECT_EQ(l.greedy, 0);
}

TEST(LiveExplorer, BadInputThrowsAndChangesNothing) {
  FakeLearner l;
  EXPECT_THROW(LiveExplorer({.mode = ExploreMode::hold, .hold = 0.0}), std::invalid_argument);
  EXPECT_THROW(LiveExplorer({.mode = ExploreMode::hold,
                             .hold = std::numeric_limits<double>::infinity()}),
               std::invalid_argument);
  EXPECT_THROW(LiveExplorer({.mode = ExploreMode::offset}), std::invalid_argument);  // no box
  EXPECT_THROW(LiveExplorer({}, {1.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(LiveExplorer({}, {0.0}, {}), std::invalid_argument);
  EXPECT_THROW(parse_explore_mode("sometimes"), std::invalid_argument);
  EXPECT_EQ(parse_explore_mode("offset"), ExploreMode::offset);
  LiveExplorer e({.mode = ExploreMode::hold, .hold = 0.8});
  act_at(e, 1.0, 0.0, l);
  EXPECT_THROW(act_at(e, 0.5, 0.0, l), std::invalid_argument);
  EXPECT_THROW(act_at(e, std::numeric_limits<double>::quiet_NaN(), 0.0, l),
               std::invalid_argument);
  EXPECT_EQ(l.chosen, 1);
  act_at(e, 1.1, 0.0, l);  // still held from 1.0 s: greedy
  EXPECT_EQ(l.chosen, 1);
}

// The measured default: offset over the window's length for Fido's learner, every otherwise.
TEST(LiveExplorer, DefaultIsOffsetForControlSystemAndEveryOtherwise) {
  ControlSystemConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  KernelQLearnerConfig k;
  k.state_dims = 1;
  k.action_min = {0.0};
  k.action_max = {1.0};
  const DelayedCreditConfig credit{.window_min = 0.3, .window_max = 1.0};
  const LiveExplorerConfig fido = default_live_explorer(ControlSystem(c), credit);
  EXPECT_EQ(fido.mode, ExploreMode::offset);
  EXPECT_DOUBLE_EQ(fido.hold, 0.7);
  EXPECT_EQ(default_live_explorer(KernelQLearner(k), credit).mode, ExploreMode::every);
  FakeLearner other;
  EXPECT_EQ(default_live_explorer(other, credit).mode, ExploreMode::every);
}

}  // namespace
}  // namespace fido

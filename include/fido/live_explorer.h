// How a learner that acts without waiting explores (docs/live-training.md, "Coherent
// exploration"). At the live pace a person's reward is spread over the ~8 steps of its credit window
// (fido::DelayedCredit); a learner that calls choose_action() at every step takes a different
// exploring action at each of them, so the reward is smeared over unrelated actions. LiveExplorer
// can instead keep the behaviour inside a window coherent:
//
//   every   choose_action() at every step (the learner's own exploration)
//   hold    choose_action() once per `hold` seconds, best_action() (greedy) at the steps between
//   offset  choose_action() once per `hold` seconds; at the steps between, best_action() plus the
//           offset that exploring action had from best_action() then, clipped to the action box
//   repeat  choose_action() once per `hold` seconds, the same action repeated at the steps between
//
// Usage, in a loop at the control rate (times in seconds on any monotone clock):
//   fido::LiveExplorer explorer({.mode = fido::ExploreMode::hold, .hold = 0.8});
//   auto action = explorer.act(now, state, learner);
//
// default_live_explorer() gives the measured choice for a learner. The class never reads a clock
// and draws no random numbers of its own. Not thread-safe.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "fido/delayed_credit.h"
#include "fido/learner.h"

namespace fido {

enum class ExploreMode { every, hold, offset, repeat };

// "every", "hold", "offset", "repeat".
std::string_view explore_mode_name(ExploreMode mode);
// The mode named `name`. Throws std::invalid_argument otherwise.
ExploreMode parse_explore_mode(std::string_view name);

struct LiveExplorerConfig {
  ExploreMode mode = ExploreMode::every;
  double hold = 0.8;  // seconds between two exploring choices; finite, > 0 (unused by every)
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

// The live pace's exploration when none is asked for, by measurement (docs/live-training.md,
// "Coherent exploration"): for Fido's ControlSystem, offset held for the credit window's length
// (window_max - window_min); for any other learner (the kernel learner), every.
LiveExplorerConfig default_live_explorer(const Learner& learner, const DelayedCreditConfig& credit);

class LiveExplorer {
 public:
  // `action_min`, `action_max`: the learner's action box (needed by offset only; may be empty for
  // the other modes). Throws std::invalid_argument for a bad config or box.
  explicit LiveExplorer(LiveExplorerConfig config = {}, std::vector<double> action_min = {},
                        std::vector<double> action_max = {});

  // The action to take at `time` (non-decreasing; NaN, infinity or time going backwards throw
  // std::invalid_argument and change nothing) in `state`. Calls learner.choose_action() when an
  // exploring choice is due, best_action() otherwise (repeat: neither). Exceptions from the
  // learner propagate and change nothing here.
  std::vector<double> act(double time, std::span<const double> state, Learner& learner);
  // True when the last act() explored (called choose_action()).
  bool explored() const { return explored_; }
  // Forgets the held choice: the next act() explores.
  void clear();
  const LiveExplorerConfig& config() const { return config_; }

 private:
  LiveExplorerConfig config_;
  std::vector<double> min_, max_;
  bool has_choice_ = false, has_time_ = false, explored_ = false;
  double until_ = 0.0, last_time_ = 0.0;
  std::vector<double> held_;  // repeat: the action; offset: the offset
};

}  // namespace fido

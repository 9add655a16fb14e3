#include "fido/live_explorer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <string>

#include "fido/control_system.h"

namespace fido {

std::string_view explore_mode_name(ExploreMode mode) {
  switch (mode) {
    case ExploreMode::every: return "every";
    case ExploreMode::hold: return "hold";
    case ExploreMode::offset: return "offset";
    case ExploreMode::repeat: return "repeat";
  }
  return "every";
}

ExploreMode parse_explore_mode(std::string_view name) {
  for (ExploreMode m : {ExploreMode::every, ExploreMode::hold, ExploreMode::offset,
                        ExploreMode::repeat}) {
    if (explore_mode_name(m) == name) return m;
  }
  throw std::invalid_argument("explore mode must be every, hold, offset or repeat, got '" +
                              std::string(name) + "'");
}

LiveExplorerConfig default_live_explorer(const Learner& learner,
                                         const DelayedCreditConfig& credit) {
  if (dynamic_cast<const ControlSystem*>(&learner) != nullptr) {
    return {.mode = ExploreMode::offset, .hold = credit.window_max - credit.window_min};
  }
  return {.mode = ExploreMode::every};
}

void LiveExplorerConfig::validate() const {
  if (mode != ExploreMode::every && mode != ExploreMode::hold && mode != ExploreMode::offset &&
      mode != ExploreMode::repeat) {
    throw std::invalid_argument("LiveExplorerConfig: mode is unknown");
  }
  if (!std::isfinite(hold) || hold <= 0.0) {
    std::ostringstream text;
    text << "LiveExplorerConfig: hold must be finite and > 0, got " << hold;
    throw std::invalid_argument(text.str());
  }
}

LiveExplorer::LiveExplorer(LiveExplorerConfig config, std::vector<double> action_min,
                           std::vector<double> action_max)
    : config_(config), min_(std::move(action_min)), max_(std::move(action_max)) {
  config_.validate();
  if (min_.size() != max_.size()) {
    throw std::invalid_argument("LiveExplorer: action_min and action_max differ in size");
  }
  for (std::size_t i = 0; i < min_.size(); ++i) {
    if (!std::isfinite(min_[i]) || !std::isfinite(max_[i]) || !(min_[i] < max_[i])) {
      throw std::invalid_argument("LiveExplorer: the action box needs finite min < max in dim " +
                                  std::to_string(i));
    }
  }
  if (config_.mode == ExploreMode::offset && min_.empty()) {
    throw std::invalid_argument("LiveExplorer: mode offset needs the action box");
  }
}

void LiveExplorer::clear() {
  has_choice_ = false;
  explored_ = false;
  held_.clear();
}

std::vector<double> LiveExplorer::act(double time, std::span<const double> state,
                                      Learner& learner) {
  if (!std::isfinite(time)) throw std::invalid_argument("LiveExplorer::act: time must be finite");
  if (has_time_ && time < last_time_) {
    throw std::invalid_argument("LiveExplorer::act: time went backwards");
  }
  // A tick's time carries rounding: a choice due within a microsecond is due now.
  const bool due = config_.mode == ExploreMode::every || !has_choice_ || time >= until_ - 1e-6;
  std::vector<double> action;
  if (due) {
    action = learner.choose_action(state);
    if (config_.mode == ExploreMode::offset) {
      const std::vector<double> best = std::as_const(learner).best_action(state);
      if (best.size() != action.size() || best.size() != min_.size()) {
        throw std::invalid_argument("LiveExplorer::act: the action box has " +
                                    std::to_string(min_.size()) + " dims, the learner's actions " +
                                    std::to_string(action.size()));
      }
      held_.resize(action.size());
      for (std::size_t i = 0; i < action.size(); ++i) held_[i] = action[i] - best[i];
    } else if (config_.mode == ExploreMode::repeat) {
      held_ = action;
    }
    has_choice_ = true;
    until_ = time + config_.hold;
    explored_ = true;
  } else if (config_.mode == ExploreMode::repeat) {
    action = held_;
    explored_ = false;
  } else {
    action = std::as_const(learner).best_action(state);
    if (config_.mode == ExploreMode::offset) {
      for (std::size_t i = 0; i < action.size() && i < held_.size(); ++i) {
        action[i] = std::clamp(action[i] + held_[i], min_[i], max_[i]);
      }
    }
    explored_ = false;
  }
  has_time_ = true;
  last_time_ = time;
  return action;
}

}  // namespace fido

#include "live_options.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string_view>

#include "cli.h"

namespace fido::cli {
namespace {

// The whole of `text` as a finite number, or false.
bool whole_number(const std::string& text, double& value) {
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return !text.empty() && used == text.size() && std::isfinite(value);
}

}  // namespace

void parse_credit_window(const std::string& text, DelayedCreditConfig& credit) {
  const auto comma = text.find(',');
  double min = 0, max = 0;
  if (comma == std::string::npos || !whole_number(text.substr(0, comma), min) ||
      !whole_number(text.substr(comma + 1), max)) {
    throw UsageError("--credit-window must be MIN,MAX in seconds (e.g. 0.2,1.0), not '" + text + "'");
  }
  if (!(min >= 0 && min < max)) throw UsageError("--credit-window needs 0 <= MIN < MAX, got '" + text + "'");
  credit.window_min = min;
  credit.window_max = max;
}

CreditRule parse_credit_rule_option(const std::string& text) {
  try {
    return parse_credit_rule(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--credit-rule: ") + e.what());
  }
}

LiveExplorerConfig parse_explore(const std::string& text) {
  const std::size_t colon = text.find(':');
  LiveExplorerConfig explore;
  bool ok = true;
  try {
    explore.mode = parse_explore_mode(std::string_view(text).substr(0, colon));
  } catch (const std::invalid_argument&) {
    ok = false;
  }
  if (ok && colon != std::string::npos) {
    ok = explore.mode != ExploreMode::every && whole_number(text.substr(colon + 1), explore.hold) && explore.hold > 0;
  }
  if (!ok) {
    throw UsageError("--explore must be every, or hold, offset or repeat with :HOLD seconds > 0 "
                     "(e.g. offset:0.8), not '" + text + "'");
  }
  return explore;
}

}  // namespace fido::cli

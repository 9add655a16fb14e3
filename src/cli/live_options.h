// The live pace's options, as `fido bench --person live` and `fido serve --pace live` both take
// them. Each parser throws UsageError (cli.h) with a one-line message naming the option.
#pragma once

#include <string>

#include "fido/delayed_credit.h"
#include "fido/live_explorer.h"

namespace fido::cli {

// --credit-window MIN,MAX: two numbers of seconds with 0 <= MIN < MAX, into `credit`'s window.
void parse_credit_window(const std::string& text, DelayedCreditConfig& credit);
// --credit-rule NAME (delayed_credit.h's names).
CreditRule parse_credit_rule_option(const std::string& text);
// --explore MODE[:HOLD]: every, or hold, offset or repeat with HOLD seconds > 0 (the mode's
// default hold when it is left out).
LiveExplorerConfig parse_explore(const std::string& text);

}  // namespace fido::cli

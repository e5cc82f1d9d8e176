#pragma once
// canyon-ctl set-window's arguments as the request they make: seconds, "batch", or "adaptive"
// with optional --min/--max bounds (left out: the server's smoother.adaptive_window values).
// The server checks the bounds against its rules (AdaptiveWindowOptions::problem) and refuses a
// request that breaks one; here only what the wire cannot carry is refused.
#include <optional>
#include <string>

#include "clients/common/control_client.h"

namespace canyon {

// Throws std::invalid_argument naming the argument: no window, a bound that is no positive
// number of seconds, or a bound without "adaptive".
WindowRequest parseWindowArgument(const std::string& window, std::optional<double> min_s, std::optional<double> max_s);

}  // namespace canyon

#include "clients/ctl/window_argument.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace canyon {
namespace {

// 0 on the wire means "the server's bound", so a bound given must be a positive number.
double bound(const char* flag, std::optional<double> seconds) {
  if (!seconds) return 0;
  if (!(std::isfinite(*seconds) && *seconds > 0))
    throw std::invalid_argument(fmt::format("{} {}: must be a positive number of seconds", flag, *seconds));
  return *seconds;
}

}  // namespace

WindowRequest parseWindowArgument(const std::string& window, std::optional<double> min_s, std::optional<double> max_s) {
  WindowRequest out;
  if (window == "adaptive") {
    out.adaptive = AdaptiveBounds{bound("--min", min_s), bound("--max", max_s)};
    return out;
  }
  if (min_s || max_s)
    throw std::invalid_argument(fmt::format("--min and --max bound an adaptive window only, not '{}'", window));
  out.window = Window::parse(window);
  return out;
}

}  // namespace canyon

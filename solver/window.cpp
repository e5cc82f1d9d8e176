#include "solver/window.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace canyon {

Window Window::ofSeconds(double seconds) {
  if (std::isinf(seconds) && seconds > 0) return batch();
  if (!(seconds >= 0)) throw std::invalid_argument(fmt::format("window {} s: must be seconds >= 0 or batch", seconds));
  return Window(false, seconds);
}

Window Window::parse(std::string_view text) {
  if (text == "batch") return batch();
  double seconds = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seconds);
  const bool number = ec == std::errc() && end == text.data() + text.size();
  if (number && std::isfinite(seconds) && seconds >= 0) return Window(false, seconds);
  if (number && std::isinf(seconds))
    throw std::invalid_argument(fmt::format("'{}' is not a window: write batch for an unbounded one", text));
  throw std::invalid_argument(fmt::format("'{}' is not a window: expected seconds >= 0 or batch", text));
}

double Window::seconds() const { return batch_ ? std::numeric_limits<double>::infinity() : seconds_; }

std::string Window::label() const { return batch_ ? std::string("batch") : fmt::format("{:g} s", seconds_); }

}  // namespace canyon

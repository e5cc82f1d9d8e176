#include "idl/conversions/window.h"

#include <cmath>

#include "idl/codes.h"

namespace canyon::wire {

WireWindow windowToWire(const Window& window) {
  return window.isBatch() ? WireWindow{true, 0.0} : WireWindow{false, window.seconds()};
}

WireWindow windowToWire(const std::optional<Window>& window) { return window ? windowToWire(*window) : WireWindow{}; }

std::optional<Window> windowFromWire(bool batch, double window_s) {
  if (batch) return Window::batch();
  if (!(std::isfinite(window_s) && window_s >= 0)) return std::nullopt;
  return Window::ofSeconds(window_s);
}

std::optional<Window> windowOf(std::uint8_t estimator_code, bool batch, double window_s) {
  const auto estimator = estimatorFromCode(estimator_code);
  if (estimator && isFilter(*estimator)) return std::nullopt;
  return windowFromWire(batch, window_s);
}

}  // namespace canyon::wire

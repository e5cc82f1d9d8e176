#pragma once
// The window's one wire form (ControlRequest, ControlReply, EstimatorStatus): a batch flag and,
// when not batch, window_s in seconds (0 when batch).
#include <cstdint>
#include <optional>

#include "solver/window.h"

namespace canyon::wire {

struct WireWindow {
  bool batch = false;
  double window_s = 0;
};

WireWindow windowToWire(const Window& window);
// A filter's none travels as batch false, window_s 0.
WireWindow windowToWire(const std::optional<Window>& window);
// nullopt for a window_s that is not seconds >= 0 (with batch unset).
std::optional<Window> windowFromWire(bool batch, double window_s);
// The window a reply or status carries for an estimator code: nullopt for a filter (EKF-LC,
// EKF-TC: no window, whatever the fields hold) and for fields that are no window.
std::optional<Window> windowOf(std::uint8_t estimator_code, bool batch, double window_s);

}  // namespace canyon::wire

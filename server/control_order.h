#pragma once
// A control request as the session executes it (decoded from ControlRequest by the server), and
// its outcome for the ControlReply: ok or the reason, and what is in force afterwards.
#include <optional>
#include <string>

#include "solver/estimation/estimator.h"
#include "solver/window.h"

namespace canyon {

// GetProgress: the vehicle's newest processed epoch (replay --resume); changes nothing, like GetWindow.
enum class ControlCommand { GetWindow, SetWindow, Enable, Disable, Reset, GetProgress };

struct ControlOrder {
  ControlCommand command = ControlCommand::GetWindow;
  std::optional<EstimatorKind> estimator;  // nullopt: all four
  std::optional<Window> window;            // SetWindow's (none for the other commands)
};

struct ControlOutcome {
  bool ok = false;
  std::string reason;   // empty when ok
  std::optional<Window> window;  // in force afterwards (none for a filter, which has no window)
  bool enabled = false;
};

}  // namespace canyon

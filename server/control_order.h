#pragma once
// A control request as the session executes it (decoded from ControlRequest by the server), and
// its outcome for the ControlReply: ok or the reason, and what is in force afterwards.
#include <optional>
#include <string>

#include "solver/estimation/estimator.h"

namespace canyon {

// GetProgress: the vehicle's newest processed epoch (replay --resume); changes nothing, like GetWindow.
enum class ControlCommand { GetWindow, SetWindow, Enable, Disable, Reset, GetProgress };

struct ControlOrder {
  ControlCommand command = ControlCommand::GetWindow;
  std::optional<EstimatorKind> estimator;  // nullopt: all four
  double window_s = 0;                     // SetWindow: seconds, infinity = batch
};

struct ControlOutcome {
  bool ok = false;
  std::string reason;   // empty when ok
  double window_s = 0;  // window in force afterwards (infinity = batch; 0 for a filter)
  bool enabled = false;
};

}  // namespace canyon

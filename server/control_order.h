#pragma once
// A control request as the session executes it (decoded from ControlRequest by the server), and
// its outcome for the ControlReply: ok or the reason, and what is in force afterwards.
#include <optional>
#include <string>

#include "solver/estimation/adaptive_window.h"
#include "solver/estimation/estimator.h"
#include "solver/window.h"

namespace canyon {

// GetProgress: the vehicle's newest processed epoch (replay --resume); changes nothing, like GetWindow.
enum class ControlCommand { GetWindow, SetWindow, Enable, Disable, Reset, GetProgress };

struct ControlOrder {
  // Positional like the aggregate it was ({command, estimator, window}); adaptive last.
  ControlOrder(ControlCommand command_ = ControlCommand::GetWindow,
               std::optional<EstimatorKind> estimator_ = std::nullopt, std::optional<Window> window_ = std::nullopt,
               std::optional<AdaptiveWindowOptions> adaptive_ = std::nullopt)
      : command(command_), estimator(estimator_), window(window_), adaptive(adaptive_) {}

  ControlCommand command = ControlCommand::GetWindow;
  std::optional<EstimatorKind> estimator;  // nullopt: all four
  std::optional<Window> window;            // SetWindow's (none for the other commands)
  // SetWindow to the adaptive policy within these bounds (window unused); ControlDesk fills the
  // bounds a request leaves at 0 from the config (SessionOptions::window).
  std::optional<AdaptiveWindowOptions> adaptive;
};

struct ControlOutcome {
  bool ok = false;
  std::string reason;   // empty when ok
  std::optional<Window> window;  // in force afterwards (none for a filter, which has no window)
  bool enabled = false;
  std::optional<AdaptiveWindowOptions> adaptive;  // the policy's bounds when it chooses the window
};

}  // namespace canyon

#pragma once
// A factor graph's window policy: a fixed window, or the adaptive policy (adaptive_window.h)
// choosing it after each epoch for the next update. The offline runner and the server's vehicle
// sessions both drive their factor graphs through it, so a switch between fixed and adaptive and
// every choice of the policy happen at the same points in both and their estimates agree.
#include <optional>

#include "solver/estimation/adaptive_window.h"
#include "solver/estimation/estimator.h"
#include "solver/window.h"

namespace canyon {

class WindowPolicy {
 public:
  explicit WindowPolicy(Window fixed) : fixed_(fixed) {}

  // From now on this window, until the next change.
  void setFixed(Window window);
  // From now on adaptive within `bounds`, starting at bounds.max_s with no residual history.
  // Throws std::invalid_argument naming the rule when bounds.problem() finds one (a caller that
  // must refuse instead checks problem() first).
  void setAdaptive(const AdaptiveWindowOptions& bounds);
  // For a new estimator (enable, reset): an adaptive policy forgets the residuals of the old one
  // and starts again at its longest window; a fixed one is unchanged.
  void restart();

  // In force for the next update.
  Window window() const { return adaptive_ ? adaptive_->window() : fixed_; }
  // The bounds when adaptive; none when fixed.
  std::optional<AdaptiveWindowOptions> adaptiveBounds() const;

  // Gives the factor graph the window in force (a filter has none and is left alone).
  void applyTo(Estimator& estimator) const;
  // After `estimator` returned `epoch`: an adaptive policy takes its residuals and gives the
  // estimator the window of its next update; a fixed one changes nothing.
  void afterEpoch(const EpochResult& epoch, Estimator& estimator);

 private:
  Window fixed_;
  std::optional<AdaptiveWindow> adaptive_;
};

}  // namespace canyon

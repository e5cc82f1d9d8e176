#pragma once
// The adaptive window policy (docs/models.md, "Adaptive window"): after each epoch, from the
// whitened residuals of the epochs of the last max_s seconds, the longest candidate window whose
// older part agrees with the newest recent_s seconds. Agreement is a two-sided test of the ratio
// of mean squared whitened residuals, newest against older: its logarithm is about normal with
// variance 2/n_recent + 2/n_older when both parts come from one error model, so the part is
// consistent while |ln ratio| stays within the normal quantile of false_alarm / 2 times that sigma.
// Entering a canyon (newest residuals larger) or leaving one (smaller) fails the long candidates
// and the window shrinks; it grows back as the new regime fills the older part. No DDS, no
// smoother: the estimator applies the choice through the smoother's setWindow.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "solver/estimation/estimator.h"
#include "solver/time.h"
#include "solver/window.h"

namespace canyon {

// smoother.window: adaptive and smoother.adaptive_window (config/canyon.yaml): the candidates are
// max_s, max_s - step_s, ..., min_s.
struct AdaptiveWindowOptions {
  double min_s = 5;            // s, the shortest window (must exceed recent_s)
  double max_s = 30;           // s, the longest and the start (retention_s keeps the history to grow back)
  double step_s = 5;           // s between candidate lengths
  double recent_s = 2;         // s, the newest epochs tested against the older part
  double false_alarm = 1e-3;   // probability that residuals of one error model fail the (two-sided) test
  // The first broken rule, naming the field ("max_s 3 must be ..."); none when usable.
  std::optional<std::string> problem() const;
};

// The epoch's residuals in sigma units: each pseudorange over its sigma (tight coupling), or the
// fix residual whitened by the covariance it was weighted with (loose).
std::vector<double> whitenedResiduals(const EpochResiduals& residuals);

// "adaptive 5-30 s": the bounds, for tables and logs.
std::string adaptiveWindowLabel(const AdaptiveWindowOptions& options);

class AdaptiveWindow {
 public:
  // Throws std::invalid_argument naming the rule when options.problem() finds one.
  explicit AdaptiveWindow(const AdaptiveWindowOptions& options);

  // One epoch's whitened residuals (measured minus predicted over sigma), epochs in time order;
  // an epoch not after the previous one, or one without a finite residual, changes nothing.
  // Returns the window for the next update.
  Window addEpoch(GpsNanos time, const std::vector<double>& whitened);
  // A factor graph's epoch as the estimator returned it: an accepted in-order one enters with its
  // whitened residuals at the real-time estimate; a refused or late one changes nothing.
  Window addEpoch(const EpochResult& epoch);
  Window window() const { return window_; }
  const AdaptiveWindowOptions& options() const { return options_; }

 private:
  struct Epoch {
    GpsNanos time = 0;
    double sum_squares = 0;
    int count = 0;
  };
  // Whether the epochs in [newest - length, newest - recent_s] agree with the newest recent_s.
  bool consistent(double length_s, double recent_mean_square, int recent_count) const;

  AdaptiveWindowOptions options_;
  std::deque<Epoch> epochs_;  // the last max_s seconds, oldest first
  Window window_;
};

}  // namespace canyon

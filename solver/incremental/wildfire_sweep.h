#pragma once
// Bookkeeping of a partial back-substitution (iSAM2's "wildfire"). The solution is computed from
// the last position downward. A position must be recomputed when its own row or right-hand side
// changed (at or above the lowest position modified since the last solve), or when a later
// position it depends on moved by more than `threshold` since that position last propagated.
// reach[p] is the lowest position whose solution reads the solution at p (the lowest column of row
// p of the factor, which is the lowest position sharing a factor with p). Below the lowest such
// position nothing more can change, and the sweep stops there.
//
// With threshold 0 every position that moved at all propagates: the result equals a full
// back-substitution. With threshold t a skipped position is stale by a small multiple of t.
#include <algorithm>
#include <cmath>
#include <vector>

namespace canyon {

class WildfireSweep {
 public:
  WildfireSweep(long lowest_modified, const std::vector<long>& reach, double threshold,
                std::vector<double>& propagated)
      : lowest_needed_(lowest_modified), reach_(reach), threshold_(threshold), propagated_(propagated) {}

  // Whether the sweep, going down, must still compute position p (false: stop here).
  bool mustVisit(long p) const { return p >= lowest_needed_; }

  // Records the new solution at p; a move beyond the threshold widens the sweep to p's reach.
  void record(long p, double value) {
    if (std::abs(value - propagated_[p]) > threshold_ || !std::isfinite(value)) {
      lowest_needed_ = std::min(lowest_needed_, reach_[p]);
      propagated_[p] = value;
    }
  }

  // After the sweep ended at `low`: positions whose every dependant was recomputed now count as
  // propagated at their current value.
  void finish(long low, long end, const std::vector<double>& solution) {
    for (long p = low; p < end; ++p)
      if (reach_[p] >= low) propagated_[p] = solution[p];
  }

 private:
  long lowest_needed_;
  const std::vector<long>& reach_;
  double threshold_;
  std::vector<double>& propagated_;
};

}  // namespace canyon

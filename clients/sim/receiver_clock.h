#pragma once
// The simulated receiver clock, in metres (bias * c): a common bias b and drift d,
//   b[k+1] = b[k] + d[k] dt + q_b sqrt(dt) w,  d[k+1] = d[k] + q_d sqrt(dt) w',
// plus a constant inter-system bias per constellation (GPS is the reference, 0). The estimators'
// delta_sys is b + isb[sys].
#include <array>
#include <random>

#include "clients/sim/scenario.h"
#include "solver/gnss/system.h"

namespace canyon::sim {

class ReceiverClock {
 public:
  ReceiverClock(const ReceiverClockOptions& options, std::mt19937_64& rng);

  void advance(double dt, std::mt19937_64& rng);

  double bias(GnssSystem system) const { return bias_ + inter_system_[index(system)]; }  // m
  double drift() const { return drift_; }  // m/s

 private:
  ReceiverClockOptions options_;
  double bias_ = 0, drift_ = 0;
  std::array<double, kNumSystems> inter_system_{};
  std::normal_distribution<double> normal_;
};

}  // namespace canyon::sim

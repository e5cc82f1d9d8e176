#pragma once
// The receiver clocks of two consecutive tightly coupled states as random walks with a common
// drift (the clock part of core/process_model.h, for states the strapdown INS moves instead of a
// ProcessModel):
//   e = [c_j - c_i - d_i dt (one per constellation); d_j - d_i],
//   sigmas clock_sigma sqrt(dt), clock_drift_sigma sqrt(dt) (ProcessNoise).
#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"

namespace canyon {

class ClockRandomWalkFactor : public Factor {
 public:
  // Throws std::invalid_argument for dt <= 0 or sigmas that are not finite and positive.
  ClockRandomWalkFactor(StateKey i, StateKey j, double dt, const ProcessNoise& noise);

  std::string_view type() const override { return "clock_random_walk"; }
  // Throws std::invalid_argument unless both states hold the TC clocks (at least 14 entries).
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;

 private:
  double dt_;
};

}  // namespace canyon

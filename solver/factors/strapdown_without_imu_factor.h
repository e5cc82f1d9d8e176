#pragma once
// Two consecutive strapdown states (LC or TC layout) when the IMU does not cover the interval
// between them (a gap in the samples): the constant-velocity model of the GNSS state, with the
// attitude held and let wander, so the graph stays connected until the IMU is back:
//   e = [p_j - p_i - v_i dt; v_j - v_i; Log(R_i^T R_j)]
//   sigmas position_sigma sqrt(dt), no_imu_velocity_sigma sqrt(dt) (ProcessNoise), attitude_sigma sqrt(dt)
// Jacobians on each state's tangent (attitude perturbed on the right). The biases and clocks are
// the random-walk factors' (bias_random_walk_factor.h, clock_random_walk_factor.h).
#include "solver/core/estimator_options.h"
#include "solver/core/factor.h"
#include "solver/factors/strapdown_offsets.h"

namespace canyon {

class StrapdownWithoutImuFactor : public Factor {
 public:
  // attitude_sigma: rad/sqrt(s). Throws std::invalid_argument for dt <= 0 or a sigma that is not
  // finite and positive.
  StrapdownWithoutImuFactor(StateKey i, StateKey j, double dt, const ProcessNoise& noise, double attitude_sigma,
                            Coupling coupling);

  std::string_view type() const override { return "strapdown_without_imu"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;

 private:
  double dt_;
  StrapdownOffsets layout_;
};

}  // namespace canyon

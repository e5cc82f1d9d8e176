#pragma once
// The IMU biases of two consecutive strapdown states (LC or TC layout) as random walks:
//   e = [Ba_j - Ba_i; Bg_j - Bg_i],  sigmas q_a sqrt(dt), q_g sqrt(dt)
// with the densities of ins::ImuNoise (bias instability over its correlation time).
#include "solver/core/factor.h"
#include "solver/factors/strapdown_offsets.h"
#include "solver/ins/imu_noise.h"

namespace canyon {

class BiasRandomWalkFactor : public Factor {
 public:
  // Throws std::invalid_argument for dt <= 0 or invalid noise. coupling: the layout of both states.
  BiasRandomWalkFactor(StateKey i, StateKey j, double dt, const ins::ImuNoise& noise, Coupling coupling);

  std::string_view type() const override { return "bias_random_walk"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;

 private:
  StrapdownOffsets layout_;
};

}  // namespace canyon

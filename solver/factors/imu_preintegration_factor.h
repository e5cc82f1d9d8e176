#pragma once
// The IMU between two strapdown states i and j (StateLayout::strapdownDimension: LC or TC) as one preintegrated
// measurement (Forster et al. 2017, with the Earth's rotation as in ins/imu_preintegration.h).
// With W = Exp(w_ie dt), the deltas d at the bias of state i (first-order corrected), and the
// gravitation gamma held over the interval (G_v, G_p: ins::earthTerms):
//   e_R = Log(dR^T R_i^T W R_j)
//   e_v = R_i^T (W (v_j + w_ie x p_j) - (v_i + w_ie x p_i) - G_v) - dv
//   e_p = R_i^T (W p_j - p_i - (v_i + w_ie x p_i) dt - G_p) - dp
// Noise: the preintegration's covariance. Jacobians are analytic, with respect to each state's
// tangent (attitude perturbed on the right, core/state_manifold.h). The bias random walk is a
// separate factor (bias_random_walk_factor.h).
#include "solver/core/factor.h"
#include "solver/core/state_manifold.h"
#include "solver/factors/strapdown_offsets.h"
#include "solver/ins/imu_preintegration.h"

namespace canyon {

class ImuPreintegrationFactor : public Factor {
 public:
  // gravitation: ins::gravitationEcef at a position of the interval (the caller's best estimate of
  // p_i; its gradient, ~3e-6 s^-2, makes a metre of error there 3e-6 m/s^2 of gravitation).
  // Throws std::invalid_argument when the preintegration's covariance is not positive definite
  // (fewer than two intervals integrated). coupling: the layout of both states.
  ImuPreintegrationFactor(StateKey i, StateKey j, ins::ImuPreintegration preintegration, const Vec3& gravitation,
                          Coupling coupling);

  std::string_view type() const override { return "imu_preintegration"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;

  const ins::ImuPreintegration& preintegration() const { return preintegration_; }

 private:
  ins::ImuPreintegration preintegration_;
  ins::EarthTerms earth_;
  StrapdownOffsets layout_;
};

// The manifold of a strapdown state: the attitude block rotates, the rest is Euclidean.
StateManifold insStateManifold(Coupling coupling);

}  // namespace canyon

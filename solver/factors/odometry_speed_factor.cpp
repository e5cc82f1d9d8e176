#include "solver/factors/odometry_speed_factor.h"

#include <cmath>

namespace canyon {
namespace {
// |v| has no derivative at v = 0 (a state not yet moving, e.g. the first one): there the factor
// gives no direction and contributes a constant cost until the velocity is estimated.
constexpr double kDirectionlessSpeed = 1e-3;  // m/s
}  // namespace

OdometrySpeedFactor::OdometrySpeedFactor(StateKey key, double speed, double variance)
    : Factor({key}, sqrtInformationFromSigmas(VecX::Constant(1, std::sqrt(variance)))), speed_(std::abs(speed)) {}

void OdometrySpeedFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                   std::vector<MatX>* jacobians) const {
  const VecX& x = *states[0];
  const Eigen::Vector3d v = x.segment<3>(StateLayout::kVelocity);
  const double norm = v.norm();
  error = VecX::Constant(1, norm - speed_);
  if (jacobians) {
    MatX j = MatX::Zero(1, x.size());
    if (norm > kDirectionlessSpeed) j.block<1, 3>(0, StateLayout::kVelocity) = v.transpose() / norm;
    *jacobians = {j};
  }
}

}  // namespace canyon

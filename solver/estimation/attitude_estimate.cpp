#include "solver/estimation/attitude_estimate.h"

#include <cmath>

#include "solver/ins/so3.h"

namespace canyon {
namespace {

// The diagonal of a covariance block, -1 where it was not computed (NaN) or is not a variance.
Vec3 variances(const Mat3& covariance) {
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    const double c = covariance(i, i);
    v[i] = std::isfinite(c) && c >= 0 ? c : -1.0;
  }
  return v;
}

}  // namespace

void setCovarianceBlocks(StateEstimate& e, const MatX& covariance, Coupling coupling) {
  using L = StateLayout;
  e.position_covariance = covariance.block<3, 3>(L::kPosition, L::kPosition);
  if (covariance.rows() != L::strapdownDimension(coupling)) return;
  const int a = L::attitudeIndex(coupling), g = L::gyroBiasIndex(coupling);
  e.attitude_covariance = covariance.block<3, 3>(a, a);
  e.gyro_bias_covariance = covariance.block<3, 3>(g, g);
}

Eigen::Quaterniond bodyToEcefQuaternion(const Mat3& r_eb) {
  Eigen::Quaterniond q(r_eb);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

std::optional<AttitudeEstimate> attitudeOf(const StateEstimate& e, Coupling coupling) {
  if (e.state.size() != StateLayout::strapdownDimension(coupling)) return std::nullopt;
  const Mat3 r_eb = ins::expMap(e.state.segment<3>(StateLayout::attitudeIndex(coupling)));
  AttitudeEstimate a;
  a.body_to_ecef = bodyToEcefQuaternion(r_eb);
  a.local = ins::localAnglesAt(r_eb, e.state.segment<3>(StateLayout::kPosition));
  a.attitude_variance = variances(e.attitude_covariance);
  a.gyro_bias = e.state.segment<3>(StateLayout::gyroBiasIndex(coupling));
  a.gyro_bias_variance = variances(e.gyro_bias_covariance);
  return a;
}

}  // namespace canyon

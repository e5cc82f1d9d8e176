#include "solver/factors/imu_preintegration_factor.h"

#include <stdexcept>

#include "solver/ins/so3.h"
#include "solver/ins/strapdown.h"

namespace canyon {

StateManifold insStateManifold(Coupling coupling) {
  return StateManifold::withRotationsAt({StateLayout::attitudeIndex(coupling)});
}

ImuPreintegrationFactor::ImuPreintegrationFactor(StateKey i, StateKey j, ins::ImuPreintegration preintegration,
                                                 const Vec3& gravitation, Coupling coupling)
    : Factor({i, j}, sqrtInformationFromCovariance(preintegration.covariance())),
      preintegration_(std::move(preintegration)),
      earth_(ins::earthTerms(preintegration_.dt(), gravitation)),
      layout_(coupling) {}

void ImuPreintegrationFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                       std::vector<MatX>* jacobians) const {
  layout_.check("imu_preintegration", states);
  const VecX& xi = *states[0];
  const VecX& xj = *states[1];
  const Vec3 w = ins::earthRotationEcef();
  const double dt = preintegration_.dt();
  const Mat3 r_i = ins::expMap(xi.segment<3>(layout_.attitude));
  const Mat3 r_j = ins::expMap(xj.segment<3>(layout_.attitude));
  const Vec3 p_i = xi.segment<3>(StateLayout::kPosition), v_i = xi.segment<3>(StateLayout::kVelocity);
  const Vec3 p_j = xj.segment<3>(StateLayout::kPosition), v_j = xj.segment<3>(StateLayout::kVelocity);
  const ins::ImuBias bias{xi.segment<3>(StateLayout::kAccelBias), xi.segment<3>(layout_.gyro_bias)};
  const ins::PreintegratedDeltas d = preintegration_.corrected(bias);
  const Mat3& big_w = earth_.rotation;

  const Mat3 e_rot = d.rotation.transpose() * r_i.transpose() * big_w * r_j;
  const Vec3 r_rot = ins::logMap(e_rot);
  const Vec3 inertial_v_i = v_i + w.cross(p_i);
  const Vec3 u_v = big_w * (v_j + w.cross(p_j)) - inertial_v_i - earth_.gravity_velocity;
  const Vec3 u_p = big_w * p_j - p_i - inertial_v_i * dt - earth_.gravity_position;
  error.resize(9);
  error.segment<3>(0) = r_rot;
  error.segment<3>(3) = r_i.transpose() * u_v - d.velocity;
  error.segment<3>(6) = r_i.transpose() * u_p - d.position;
  if (!jacobians) return;

  const Mat3 jr_inv = ins::rightJacobianInverse(r_rot);
  const Mat3 wx = ins::skew(w);
  const Mat3 ri_t = r_i.transpose();
  const Vec3 d_gyro = bias.gyro - preintegration_.bias().gyro;
  MatX ji = MatX::Zero(9, xi.size()), jj = MatX::Zero(9, xj.size());
  // Rotation row.
  ji.block<3, 3>(0, layout_.attitude) = -jr_inv * r_j.transpose() * big_w.transpose() * r_i;
  ji.block<3, 3>(0, layout_.gyro_bias) = -jr_inv * e_rot.transpose() *
                                                 ins::rightJacobian(preintegration_.rotationByGyro() * d_gyro) *
                                                 preintegration_.rotationByGyro();
  jj.block<3, 3>(0, layout_.attitude) = jr_inv;
  // Velocity row.
  ji.block<3, 3>(3, layout_.attitude) = ins::skew(ri_t * u_v);
  ji.block<3, 3>(3, StateLayout::kVelocity) = -ri_t;
  ji.block<3, 3>(3, StateLayout::kPosition) = -ri_t * wx;
  ji.block<3, 3>(3, StateLayout::kAccelBias) = -preintegration_.velocityByAccel();
  ji.block<3, 3>(3, layout_.gyro_bias) = -preintegration_.velocityByGyro();
  jj.block<3, 3>(3, StateLayout::kVelocity) = ri_t * big_w;
  jj.block<3, 3>(3, StateLayout::kPosition) = ri_t * big_w * wx;
  // Position row.
  ji.block<3, 3>(6, layout_.attitude) = ins::skew(ri_t * u_p);
  ji.block<3, 3>(6, StateLayout::kVelocity) = -ri_t * dt;
  ji.block<3, 3>(6, StateLayout::kPosition) = -ri_t * (Mat3::Identity() + wx * dt);
  ji.block<3, 3>(6, StateLayout::kAccelBias) = -preintegration_.positionByAccel();
  ji.block<3, 3>(6, layout_.gyro_bias) = -preintegration_.positionByGyro();
  jj.block<3, 3>(6, StateLayout::kPosition) = ri_t * big_w;
  *jacobians = {ji, jj};
}

}  // namespace canyon

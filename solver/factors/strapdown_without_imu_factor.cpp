#include "solver/factors/strapdown_without_imu_factor.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/ins/so3.h"

namespace canyon {
namespace {

using L = StateLayout;

double positiveSigma(double sigma, const char* name) {
  if (!(sigma > 0) || !std::isfinite(sigma))
    throw std::invalid_argument(std::string("strapdown_without_imu: ") + name + " must be finite and positive");
  return sigma;
}

MatX withoutImuSqrtInformation(double dt, const ProcessNoise& noise, double attitude_sigma) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("strapdown_without_imu: dt must be positive");
  VecX sigmas(9);
  sigmas.segment<3>(0).setConstant(positiveSigma(noise.position_sigma, "process.position_sigma") * std::sqrt(dt));
  sigmas.segment<3>(3).setConstant(positiveSigma(noise.no_imu_velocity_sigma, "process.no_imu_velocity_sigma") *
                                   std::sqrt(dt));
  sigmas.segment<3>(6).setConstant(positiveSigma(attitude_sigma, "the attitude sigma") * std::sqrt(dt));
  return sqrtInformationFromSigmas(sigmas);
}

}  // namespace

StrapdownWithoutImuFactor::StrapdownWithoutImuFactor(StateKey i, StateKey j, double dt, const ProcessNoise& noise,
                                                     double attitude_sigma, Coupling coupling)
    : Factor({i, j}, withoutImuSqrtInformation(dt, noise, attitude_sigma)), dt_(dt), layout_(coupling) {}

void StrapdownWithoutImuFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                         std::vector<MatX>* jacobians) const {
  layout_.check("strapdown_without_imu", states);
  const VecX& xi = *states[0];
  const VecX& xj = *states[1];
  const Mat3 between = ins::expMap(xi.segment<3>(layout_.attitude)).transpose() * ins::expMap(xj.segment<3>(layout_.attitude));
  const Vec3 e_r = ins::logMap(between);
  error.resize(9);
  error.segment<3>(0) = xj.segment<3>(L::kPosition) - xi.segment<3>(L::kPosition) - xi.segment<3>(L::kVelocity) * dt_;
  error.segment<3>(3) = xj.segment<3>(L::kVelocity) - xi.segment<3>(L::kVelocity);
  error.segment<3>(6) = e_r;
  if (!jacobians) return;
  const Mat3 i3 = Mat3::Identity();
  const Mat3 jr_inv = ins::rightJacobianInverse(e_r);
  MatX ji = MatX::Zero(9, xi.size()), jj = MatX::Zero(9, xj.size());
  ji.block<3, 3>(0, L::kPosition) = -i3;
  ji.block<3, 3>(0, L::kVelocity) = -i3 * dt_;
  ji.block<3, 3>(3, L::kVelocity) = -i3;
  // Log(Exp(-d) E) = Log(E Exp(-E^T d)) ~ e_R - Jr^-1(e_R) E^T d for a turn d of R_i.
  ji.block<3, 3>(6, layout_.attitude) = -jr_inv * between.transpose();
  jj.block<3, 3>(0, L::kPosition) = i3;
  jj.block<3, 3>(3, L::kVelocity) = i3;
  jj.block<3, 3>(6, layout_.attitude) = jr_inv;
  *jacobians = {ji, jj};
}

}  // namespace canyon

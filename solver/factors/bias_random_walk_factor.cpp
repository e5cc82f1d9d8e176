#include "solver/factors/bias_random_walk_factor.h"

#include <cmath>
#include <stdexcept>


namespace canyon {
namespace {

MatX biasSqrtInformation(double dt, const ins::ImuNoise& noise) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("bias_random_walk: dt must be positive");
  noise.validate();
  VecX sigmas(6);
  sigmas.head<3>().setConstant(noise.accelBiasRandomWalk() * std::sqrt(dt));
  sigmas.tail<3>().setConstant(noise.gyroBiasRandomWalk() * std::sqrt(dt));
  return sqrtInformationFromSigmas(sigmas);
}

}  // namespace

BiasRandomWalkFactor::BiasRandomWalkFactor(StateKey i, StateKey j, double dt, const ins::ImuNoise& noise,
                                           Coupling coupling)
    : Factor({i, j}, biasSqrtInformation(dt, noise)), layout_(coupling) {}

void BiasRandomWalkFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                    std::vector<MatX>* jacobians) const {
  layout_.check("bias_random_walk", states);
  const VecX& xi = *states[0];
  const VecX& xj = *states[1];
  error.resize(6);
  error.head<3>() = xj.segment<3>(StateLayout::kAccelBias) - xi.segment<3>(StateLayout::kAccelBias);
  error.tail<3>() = xj.segment<3>(layout_.gyro_bias) - xi.segment<3>(layout_.gyro_bias);
  if (!jacobians) return;
  MatX ji = MatX::Zero(6, xi.size()), jj = MatX::Zero(6, xj.size());
  ji.block<3, 3>(0, StateLayout::kAccelBias) = -Eigen::Matrix3d::Identity();
  ji.block<3, 3>(3, layout_.gyro_bias) = -Eigen::Matrix3d::Identity();
  jj.block<3, 3>(0, StateLayout::kAccelBias) = Eigen::Matrix3d::Identity();
  jj.block<3, 3>(3, layout_.gyro_bias) = Eigen::Matrix3d::Identity();
  *jacobians = {ji, jj};
}

}  // namespace canyon

#include "solver/factors/bias_random_walk_factor.h"

#include <cmath>
#include <stdexcept>

#include "solver/ins/ins_state_layout.h"

namespace canyon {
namespace {

using ins::InsStateLayout;

MatX biasSqrtInformation(double dt, const ins::ImuNoise& noise) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("bias_random_walk: dt must be positive");
  noise.validate();
  VecX sigmas(6);
  sigmas.head<3>().setConstant(noise.accelBiasRandomWalk() * std::sqrt(dt));
  sigmas.tail<3>().setConstant(noise.gyroBiasRandomWalk() * std::sqrt(dt));
  return sqrtInformationFromSigmas(sigmas);
}

}  // namespace

BiasRandomWalkFactor::BiasRandomWalkFactor(StateKey i, StateKey j, double dt, const ins::ImuNoise& noise)
    : Factor({i, j}, biasSqrtInformation(dt, noise)) {}

void BiasRandomWalkFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                    std::vector<MatX>* jacobians) const {
  if (states.size() != 2 || states[0]->size() < InsStateLayout::kDim || states[1]->size() < InsStateLayout::kDim)
    throw std::invalid_argument("bias_random_walk: needs two INS states of at least 15 entries");
  const VecX& xi = *states[0];
  const VecX& xj = *states[1];
  error.resize(6);
  error.head<3>() = xj.segment<3>(InsStateLayout::kAccelBias) - xi.segment<3>(InsStateLayout::kAccelBias);
  error.tail<3>() = xj.segment<3>(InsStateLayout::kGyroBias) - xi.segment<3>(InsStateLayout::kGyroBias);
  if (!jacobians) return;
  MatX ji = MatX::Zero(6, xi.size()), jj = MatX::Zero(6, xj.size());
  ji.block<3, 3>(0, InsStateLayout::kAccelBias) = -Eigen::Matrix3d::Identity();
  ji.block<3, 3>(3, InsStateLayout::kGyroBias) = -Eigen::Matrix3d::Identity();
  jj.block<3, 3>(0, InsStateLayout::kAccelBias) = Eigen::Matrix3d::Identity();
  jj.block<3, 3>(3, InsStateLayout::kGyroBias) = Eigen::Matrix3d::Identity();
  *jacobians = {ji, jj};
}

}  // namespace canyon

#include "solver/factors/clock_random_walk_factor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace canyon {
namespace {

using L = StateLayout;
constexpr int kRows = kNumSystems + 1;

MatX clockSqrtInformation(double dt, const ProcessNoise& noise) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("clock_random_walk: dt must be positive");
  if (!(noise.clock_sigma > 0 && std::isfinite(noise.clock_sigma)) ||
      !(noise.clock_drift_sigma > 0 && std::isfinite(noise.clock_drift_sigma)))
    throw std::invalid_argument("clock_random_walk: process.clock_sigma and clock_drift_sigma must be finite and positive");
  VecX sigmas(kRows);
  sigmas.head<kNumSystems>().setConstant(noise.clock_sigma * std::sqrt(dt));
  sigmas(kNumSystems) = noise.clock_drift_sigma * std::sqrt(dt);
  return sqrtInformationFromSigmas(sigmas);
}

}  // namespace

ClockRandomWalkFactor::ClockRandomWalkFactor(StateKey i, StateKey j, double dt, const ProcessNoise& noise)
    : Factor({i, j}, clockSqrtInformation(dt, noise)), dt_(dt) {}

void ClockRandomWalkFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                     std::vector<MatX>* jacobians) const {
  if (states.size() != 2 || states[0]->size() < L::kTightDim || states[1]->size() < L::kTightDim)
    throw std::invalid_argument("clock_random_walk: needs two tightly coupled states of at least " +
                                std::to_string(L::kTightDim) + " entries");
  const VecX& xi = *states[0];
  const VecX& xj = *states[1];
  error.resize(kRows);
  error.head<kNumSystems>() = xj.segment<kNumSystems>(L::kClock) - xi.segment<kNumSystems>(L::kClock) -
                              VecX::Constant(kNumSystems, xi(L::kClockDrift) * dt_);
  error(kNumSystems) = xj(L::kClockDrift) - xi(L::kClockDrift);
  if (!jacobians) return;
  MatX ji = MatX::Zero(kRows, xi.size()), jj = MatX::Zero(kRows, xj.size());
  ji.block<kNumSystems, kNumSystems>(0, L::kClock) = -MatX::Identity(kNumSystems, kNumSystems);
  ji.block<kNumSystems, 1>(0, L::kClockDrift).setConstant(-dt_);
  ji(kNumSystems, L::kClockDrift) = -1;
  jj.block<kNumSystems, kNumSystems>(0, L::kClock).setIdentity();
  jj(kNumSystems, L::kClockDrift) = 1;
  *jacobians = {ji, jj};
}

}  // namespace canyon

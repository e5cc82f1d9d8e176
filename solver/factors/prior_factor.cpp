#include "solver/factors/prior_factor.h"

namespace canyon {

PriorFactor::PriorFactor(StateKey key, VecX mean, MatX sqrt_information, StateManifold manifold)
    : Factor({key}, std::move(sqrt_information)), mean_(std::move(mean)), manifold_(std::move(manifold)) {}

void PriorFactor::evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const {
  if (manifold_.euclidean()) {
    error = *states[0] - mean_;
    if (jacobians) *jacobians = {MatX::Identity(mean_.size(), mean_.size())};
    return;
  }
  error = manifold_.localCoordinates(mean_, *states[0]);
  if (jacobians) *jacobians = {manifold_.localCoordinatesJacobian(mean_, *states[0])};
}

}  // namespace canyon

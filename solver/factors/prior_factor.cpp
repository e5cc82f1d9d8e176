#include "solver/factors/prior_factor.h"

namespace canyon {

PriorFactor::PriorFactor(StateKey key, VecX mean, MatX sqrt_information)
    : Factor({key}, std::move(sqrt_information)), mean_(std::move(mean)) {}

void PriorFactor::evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const {
  error = *states[0] - mean_;
  if (jacobians) *jacobians = {MatX::Identity(mean_.size(), mean_.size())};
}

}  // namespace canyon

#include "solver/factors/transition_factor.h"

namespace canyon {

TransitionFactor::TransitionFactor(StateKey previous, StateKey next, ProcessModel model)
    : Factor({previous, next}, sqrtInformationFromSigmas(model.sigmas)), model_(std::move(model)) {}

void TransitionFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                std::vector<MatX>* jacobians) const {
  error = *states[1] - (model_.F * *states[0] + model_.u);
  if (jacobians) *jacobians = {-model_.F, MatX::Identity(model_.F.rows(), model_.F.cols())};
}

}  // namespace canyon

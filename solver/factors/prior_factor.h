#pragma once
// Gaussian prior on one whole state: e = x [-] mean, the tangent at the mean
// (StateManifold::localCoordinates; x - mean on a Euclidean state).
#include "solver/core/factor.h"
#include "solver/core/state_manifold.h"

namespace canyon {

class PriorFactor final : public Factor {
 public:
  PriorFactor(StateKey key, VecX mean, MatX sqrt_information, StateManifold manifold = {});
  std::string_view type() const override { return "prior"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  const VecX& mean() const { return mean_; }

 private:
  VecX mean_;
  StateManifold manifold_;
};

}  // namespace canyon

#pragma once
// A weak linear prior that keeps directions nothing else determines finite:
// e = [x_1 [-] x0_1; ...; x_n [-] x0_n] (the keys' states stacked, each in its tangent at x0:
// StateManifold::localCoordinates), square-root information W (m x dim), one row per undetermined
// direction. The incremental smoother adds one when a new state arrives without enough
// information and reports the directions as rank deficiency.
#include "solver/core/factor.h"
#include "solver/core/state_manifold.h"

namespace canyon {

class RegularizationFactor final : public Factor {
 public:
  // manifolds: one per key, or none when every state is Euclidean.
  RegularizationFactor(std::vector<StateKey> keys, VecX x0, MatX sqrt_information,
                       std::vector<StateManifold> manifolds = {});
  std::string_view type() const override { return "regularization"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;

 private:
  VecX x0_;
  std::vector<StateManifold> manifolds_;
};

}  // namespace canyon

#pragma once
// Non-holonomic constraint: a wheeled vehicle does not move sideways or vertically in its own
// frame, e = A v - b, where the rows of A are the ECEF unit vectors of the constrained vehicle
// axes (left, up) and b their measured velocities (zero, or the odometer's body velocity).
// Linear in v (docs/models.md, "Odometry").
#include "solver/core/factor.h"

namespace canyon {

class NonHolonomicFactor final : public Factor {
 public:
  NonHolonomicFactor(StateKey key, MatX axes, VecX velocities, double sigma);
  std::string_view type() const override { return "non_holonomic"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;

 private:
  MatX axes_;  // rows x 3, ECEF
  VecX velocities_;
};

}  // namespace canyon

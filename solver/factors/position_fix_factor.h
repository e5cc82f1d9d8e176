#pragma once
// GNSS position factor (30): e = X - z with covariance (11), (HDOP * s_UERE)^2 I, or the fix's own.
#include "solver/core/factor.h"
#include "solver/measurements.h"

namespace canyon {

class PositionFixFactor final : public Factor {
 public:
  PositionFixFactor(StateKey key, const Vec3& position, const Mat3& covariance);
  std::string_view type() const override { return "position_fix"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  const Vec3& position() const { return position_; }

 private:
  Vec3 position_;
};

}  // namespace canyon

#pragma once
// Odometry speed: e = |v| - |s|. The forward speed of a vehicle that neither slides nor climbs
// off its wheels' direction is the norm of its velocity (docs/models.md, "Odometry"); the sign of
// s (reversing) does not change the norm.
#include "solver/core/factor.h"

namespace canyon {

class OdometrySpeedFactor final : public Factor {
 public:
  OdometrySpeedFactor(StateKey key, double speed, double variance);
  std::string_view type() const override { return "odometry_speed"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  double speed() const { return speed_; }

 private:
  double speed_;
};

}  // namespace canyon

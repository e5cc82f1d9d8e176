#pragma once
// GNSS position factor (30): e = X - z with covariance (11), (HDOP * s_UERE)^2 I, or the fix's own.
// With an antenna offset (a strapdown state, antenna_offset.h) X is the IMU and e = X + R_EB l - z.
#include "solver/core/factor.h"
#include "solver/factors/antenna_offset.h"
#include "solver/measurements.h"

namespace canyon {

class PositionFixFactor final : public Factor {
 public:
  PositionFixFactor(StateKey key, const Vec3& position, const Mat3& covariance,
                    std::optional<AntennaOffset> offset = std::nullopt);
  std::string_view type() const override { return "position_fix"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  const Vec3& position() const { return position_; }

 private:
  Vec3 position_;
  std::optional<AntennaOffset> offset_;
};

}  // namespace canyon

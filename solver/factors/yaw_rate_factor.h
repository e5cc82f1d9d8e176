#pragma once
// Odometry yaw rate: the turn of the velocity direction in the local horizontal plane between two
// epochs equals the integrated yaw rate, e = wrap(course(v_k) - course(v_{k-1}) - dpsi)
// (docs/models.md, "Odometry"). A factor graph ties both states; a filter, which keeps only the
// current state, holds v_{k-1} fixed at its filtered value and adds that value's uncertainty,
// mapped onto the course, to the factor's variance (the same model, one state).
#include <optional>

#include "solver/core/factor.h"
#include "solver/factors/horizontal_course.h"

namespace canyon {

class YawRateFactor final : public Factor {
 public:
  // Between the states `previous` and `next`.
  YawRateFactor(StateKey previous, StateKey next, const Vec3& anchor, double turn, double variance, double min_speed);
  // On `next` alone, with the previous velocity given with its covariance (ECEF, (m/s)^2).
  YawRateFactor(StateKey next, const Vec3& previous_velocity, const Mat3& previous_covariance, const Vec3& anchor,
                double turn, double variance, double min_speed);
  std::string_view type() const override { return "yaw_rate"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  double turn() const { return turn_; }

 private:
  HorizontalCourse course_;
  double turn_;  // rad, integrated yaw rate over the interval
  double min_speed_;
  std::optional<Vec3> previous_velocity_;
};

}  // namespace canyon

#pragma once
// The direction of travel in the local horizontal plane, for the odometry factors: without an
// attitude in the state, the velocity direction is the vehicle's heading (docs/models.md,
// "Odometry"). The course is counter-clockwise from east, so a positive yaw rate increases it.
#include "solver/measurements.h"

namespace canyon {

class HorizontalCourse {
 public:
  // The local level frame at `anchor` (ECEF), held fixed for the factor's life: over one epoch
  // the vehicle moves far too little for the frame to turn.
  explicit HorizontalCourse(const Vec3& anchor);

  // Course of an ECEF velocity (rad, in (-pi, pi]); the Jacobian row d course / d v (ECEF).
  // Below min_speed (m/s) the Jacobian is taken at min_speed so it stays bounded near standstill.
  double course(const Vec3& velocity_ecef) const;
  Eigen::RowVector3d jacobian(const Vec3& velocity_ecef, double min_speed) const;
  // The local up unit vector in ECEF.
  Vec3 up() const { return ecef_to_enu_.row(2).transpose(); }
  const Mat3& ecefToEnu() const { return ecef_to_enu_; }

 private:
  Mat3 ecef_to_enu_;
};

// a - b wrapped into (-pi, pi].
double angleDifference(double a, double b);

}  // namespace canyon

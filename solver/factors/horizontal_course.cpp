#include "solver/factors/horizontal_course.h"

#include <algorithm>
#include <cmath>

#include "solver/geodesy.h"

namespace canyon {

HorizontalCourse::HorizontalCourse(const Vec3& anchor) : ecef_to_enu_(enuToEcefRotation(anchor).transpose()) {}

double HorizontalCourse::course(const Vec3& velocity_ecef) const {
  const Vec3 enu = ecef_to_enu_ * velocity_ecef;
  return std::atan2(enu.y(), enu.x());
}

Eigen::RowVector3d HorizontalCourse::jacobian(const Vec3& velocity_ecef, double min_speed) const {
  const Vec3 enu = ecef_to_enu_ * velocity_ecef;
  // d atan2(n, e) = (e dn - n de) / (e^2 + n^2)
  const double squared = std::max(enu.x() * enu.x() + enu.y() * enu.y(), min_speed * min_speed);
  const Eigen::RowVector3d d_enu(-enu.y() / squared, enu.x() / squared, 0.0);
  return d_enu * ecef_to_enu_;
}

double angleDifference(double a, double b) {
  double d = std::remainder(a - b, 2.0 * M_PI);
  if (d <= -M_PI) d += 2.0 * M_PI;
  return d;
}

}  // namespace canyon

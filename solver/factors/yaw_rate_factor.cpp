#include "solver/factors/yaw_rate_factor.h"

#include <cmath>

namespace canyon {
namespace {
MatX sqrtInformationOf(double variance) { return sqrtInformationFromSigmas(VecX::Constant(1, std::sqrt(variance))); }
}  // namespace

YawRateFactor::YawRateFactor(StateKey previous, StateKey next, const Vec3& anchor, double turn, double variance,
                             double min_speed)
    : Factor({previous, next}, sqrtInformationOf(variance)), course_(anchor), turn_(turn), min_speed_(min_speed) {}

YawRateFactor::YawRateFactor(StateKey next, const Vec3& previous_velocity, const Mat3& previous_covariance,
                             const Vec3& anchor, double turn, double variance, double min_speed)
    : Factor({next}, sqrtInformationOf(variance + [&] {
                       const Eigen::RowVector3d j = HorizontalCourse(anchor).jacobian(previous_velocity, min_speed);
                       return (j * previous_covariance * j.transpose())(0, 0);
                     }())),
      course_(anchor),
      turn_(turn),
      min_speed_(min_speed),
      previous_velocity_(previous_velocity) {}

void YawRateFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                             std::vector<MatX>* jacobians) const {
  const VecX& next = *states.back();
  const Vec3 v1 = next.segment<3>(StateLayout::kVelocity);
  const Vec3 v0 = previous_velocity_ ? *previous_velocity_ : Vec3(states[0]->segment<3>(StateLayout::kVelocity));
  error = VecX::Constant(1, angleDifference(course_.course(v1) - course_.course(v0), turn_));
  if (!jacobians) return;
  MatX j1 = MatX::Zero(1, next.size());
  j1.block<1, 3>(0, StateLayout::kVelocity) = course_.jacobian(v1, min_speed_);
  if (previous_velocity_) {
    *jacobians = {j1};
    return;
  }
  MatX j0 = MatX::Zero(1, states[0]->size());
  j0.block<1, 3>(0, StateLayout::kVelocity) = -course_.jacobian(v0, min_speed_);
  *jacobians = {j0, j1};
}

}  // namespace canyon

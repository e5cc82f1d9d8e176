#include "solver/factors/position_fix_factor.h"

namespace canyon {

PositionFixFactor::PositionFixFactor(StateKey key, const Vec3& position, const Mat3& covariance)
    : Factor({key}, sqrtInformationFromCovariance(covariance)), position_(position) {}

void PositionFixFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                 std::vector<MatX>* jacobians) const {
  const VecX& x = *states[0];
  error = x.segment<3>(StateLayout::kPosition) - position_;
  if (jacobians) {
    MatX j = MatX::Zero(3, x.size());
    j.block<3, 3>(0, StateLayout::kPosition).setIdentity();
    *jacobians = {j};
  }
}

}  // namespace canyon

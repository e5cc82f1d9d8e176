#include "solver/factors/position_fix_factor.h"

namespace canyon {

PositionFixFactor::PositionFixFactor(StateKey key, const Vec3& position, const Mat3& covariance,
                                     std::optional<AntennaOffset> offset)
    : Factor({key}, sqrtInformationFromCovariance(covariance)), position_(position), offset_(offset) {}

void PositionFixFactor::evaluate(const std::vector<const VecX*>& states, VecX& error,
                                 std::vector<MatX>* jacobians) const {
  const VecX& x = *states[0];
  error = antennaPosition(x, offset_) - position_;
  if (jacobians) {
    MatX j = MatX::Zero(3, x.size());
    j.block<3, 3>(0, StateLayout::kPosition).setIdentity();
    if (offset_) j.block<3, 3>(0, offset_->attitude_index) = antennaByAttitude(x, *offset_);
    *jacobians = {j};
  }
}

}  // namespace canyon

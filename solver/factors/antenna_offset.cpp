#include "solver/factors/antenna_offset.h"

#include "solver/ins/so3.h"

namespace canyon {

Vec3 antennaPosition(const VecX& state, const std::optional<AntennaOffset>& offset) {
  const Vec3 imu = state.segment<3>(StateLayout::kPosition);
  if (!offset) return imu;
  return imu + ins::expMap(state.segment<3>(offset->attitude_index)) * offset->lever_arm;
}

Mat3 antennaByAttitude(const VecX& state, const AntennaOffset& offset) {
  return -ins::expMap(state.segment<3>(offset.attitude_index)) * ins::skew(offset.lever_arm);
}

}  // namespace canyon

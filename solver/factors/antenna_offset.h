#pragma once
// The GNSS antenna sits at a lever arm from the IMU (imu.lever_arm, body frame). A strapdown state's
// position is the IMU's, so a GNSS factor on it measures the antenna at X + R_EB l, with R_EB =
// Exp(phi) the state's attitude. On the attitude's right-perturbation tangent,
// R Exp(d) l ~ R l - R [l]x d, so the antenna position moves by -R_EB [l]x per unit of d.
#include <optional>

#include "solver/core/state_layout.h"
#include "solver/measurements.h"

namespace canyon {

struct AntennaOffset {
  int attitude_index = 0;        // where phi starts in the state
  Vec3 lever_arm = Vec3::Zero(); // IMU -> antenna, body frame, m
};

// The antenna's ECEF position: X, plus R_EB l with an offset.
Vec3 antennaPosition(const VecX& state, const std::optional<AntennaOffset>& offset);

// d(antenna position) / d(phi tangent): -R_EB [l]x.
Mat3 antennaByAttitude(const VecX& state, const AntennaOffset& offset);

}  // namespace canyon

#pragma once
// The navigation state of a strapdown INS in the ECEF frame: attitude (body -> ECEF), velocity
// and position. canyon's estimator states are ECEF already (positions, velocities, the GNSS models),
// so ECEF as the navigation frame needs no frame conversion at the GNSS factors, has no
// singularity at the poles and no wander angle, and its mechanisation is short: Earth rotation
// appears only as the Coriolis term and in normal gravity (docs/models.md, "Strapdown INS").
#include "solver/measurements.h"

namespace canyon::ins {

struct NavState {
  Mat3 attitude = Mat3::Identity();  // R_EB: body -> ECEF
  Vec3 velocity = Vec3::Zero();      // ECEF, m/s
  Vec3 position = Vec3::Zero();      // ECEF, m
};

// Accelerometer and gyro biases (body frame), as the INS estimates them.
struct ImuBias {
  Vec3 accel = Vec3::Zero();  // m/s^2
  Vec3 gyro = Vec3::Zero();   // rad/s
};

// The Earth's rotation rate vector in ECEF (WGS84 omega_e about z), rad/s.
Vec3 earthRotationEcef();

}  // namespace canyon::ins

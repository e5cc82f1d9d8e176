#pragma once
// Layout of one epoch's strapdown INS state: [X V Ba phi Bg] (15). Position, velocity and
// accelerometer bias keep the offsets of StateLayout (core/state_layout.h), so the GNSS factors
// that read X and V read an INS state unchanged; the attitude and the gyro bias follow.
// The attitude is stored as a rotation vector phi (R_EB = Exp(phi), body -> ECEF) and updated on
// the manifold: phi (+) d = Log(Exp(phi) Exp(d)) (core/state_manifold.h), never as Euler angles.
namespace canyon::ins {

struct InsStateLayout {
  static constexpr int kPosition = 0;   // ECEF, m
  static constexpr int kVelocity = 3;   // ECEF, m/s
  static constexpr int kAccelBias = 6;  // body frame, m/s^2
  static constexpr int kAttitude = 9;   // rotation vector of R_EB, rad (tangent: right perturbation)
  static constexpr int kGyroBias = 12;  // body frame, rad/s
  static constexpr int kDim = 15;
};

}  // namespace canyon::ins

#pragma once
// Integration of every IMU sample between two GNSS epochs (the paper's (3), (26)-(27) made real).
// Each sample's specific force holds until the next sample (zero-order hold). With the AHRS
// attitude R_LB of each sample, the increments are accumulated in the local ENU frame as sums that
// stay linear in the accelerometer bias B:
//   dV = R_GL (vel_force - vel_rotation * B) + g dt
//   dX = V dt + R_GL (pos_force - pos_rotation * B) + g dt^2 / 2
// where R_GL and g are taken at the previous state's position (fixed for the interval: over one
// epoch a car moves far too little for R_GL or g to change measurably).
#include <vector>

#include "solver/measurements.h"

namespace canyon {

struct ImuIncrement {
  bool valid = false;        // false: no usable IMU over the interval (no samples, no attitude, gaps)
  double dt = 0;             // s, epoch interval
  int samples = 0;
  Vec3 vel_force = Vec3::Zero();      // sum R_LB f tau                 (ENU, m/s)
  Mat3 vel_rotation = Mat3::Zero();   // sum R_LB tau                   (s)
  Vec3 pos_force = Vec3::Zero();      // sum R_LB f (tau rem + tau^2/2) (ENU, m)
  Mat3 pos_rotation = Mat3::Zero();   // sum R_LB (tau rem + tau^2/2)   (s^2)
};

// How the estimators use an IMU: with each sample's AHRS attitude (the paper's model above, the
// default), or as a raw strapdown IMU (specific force and angular rate only; attitude and gyro
// bias become states, docs/models.md "Strapdown INS").
enum class ImuMechanisation { Ahrs, Strapdown };

struct ImuIntegrationOptions {
  double max_gap_s = 0.1;  // a longer stretch without samples makes the interval unusable
  ImuMechanisation mechanisation = ImuMechanisation::Ahrs;  // imu.mechanisation: ahrs | strapdown
  // imu.lever_arm: the GNSS antenna's position from the IMU in the body frame (x forward, y left,
  // z up), m. Used by the strapdown INS, whose state is the IMU's.
  Vec3 lever_arm = Vec3::Zero();
};

// Integrates over [t0, t1] using `samples` sorted by time; the sample at or before t0 (if any)
// covers the start of the interval. Samples without orientation make the increment invalid.
ImuIncrement integrateImu(const std::vector<ImuSample>& samples, GpsNanos t0, GpsNanos t1,
                          const ImuIntegrationOptions& options = {});

}  // namespace canyon

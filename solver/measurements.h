#pragma once
// The sensor samples canyon consumes, independent of how they arrive (log file, DDS, adapter).
// Frames: positions and velocities in ECEF (WGS84, metres, m/s); IMU quantities in the body frame.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "solver/gnss/system.h"
#include "solver/time.h"

namespace canyon {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// One IMU sample. specific_force is what an accelerometer measures (includes the reaction to
// gravity: about +9.8 m/s^2 up at rest). orientation, when present, rotates body vectors into the
// local ENU frame (the AHRS attitude R_LB of the paper's (4)).
struct ImuSample {
  GpsNanos time = 0;
  Vec3 specific_force = Vec3::Zero();  // m/s^2, body frame
  Vec3 angular_rate = Vec3::Zero();    // rad/s, body frame
  std::optional<Eigen::Quaterniond> orientation;  // body -> ENU
};

// One pseudorange with everything needed to predict it. Corrections are in metres and are the
// amounts the adapter or simulator computed; the model applies them as
//   rho_corrected = pseudorange + satellite_clock - iono - tropo.
struct SatelliteObservation {
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  double pseudorange = 0;        // m
  Vec3 sat_position = Vec3::Zero();  // ECEF at transmission time, m (Sagnac applied by the model)
  Vec3 sat_velocity = Vec3::Zero();  // ECEF, m/s
  double satellite_clock = 0;    // m, satellite clock bias * c (relativistic and group delay included)
  double iono = 0;               // m, ionospheric delay on this signal
  double tropo = 0;              // m, tropospheric delay
  double elevation = 0;          // rad, as seen from the receiver
  double azimuth = 0;            // rad, clockwise from north
  double cn0 = 0;                // dB-Hz
  double doppler = 0;            // Hz (0 when absent)
};

struct PseudorangeEpoch {
  GpsNanos time = 0;
  std::vector<SatelliteObservation> observations;
};

// A position solution from a receiver (or SPP), for loosely coupled integration.
struct PositionFix {
  GpsNanos time = 0;
  Vec3 position = Vec3::Zero();  // ECEF, m
  std::optional<Mat3> covariance;  // ECEF, m^2
  double hdop = 0;               // 0 when unknown
  int num_satellites = 0;
};

// One vehicle odometry sample (wheel speed and a yaw-rate gyro, or the vehicle bus). Forward is
// the vehicle's x axis; yaw rate turns about its up axis, positive to the left (counter-clockwise
// seen from above). body_velocity, when present, is the whole velocity in the vehicle frame
// (x forward, y left, z up), e.g. from a multi-wheel odometer.
struct OdometrySample {
  GpsNanos time = 0;
  double speed = 0;              // m/s, forward (negative when reversing)
  double yaw_rate = 0;           // rad/s
  double speed_variance = 0;     // (m/s)^2, > 0
  double yaw_rate_variance = 0;  // (rad/s)^2, > 0
  std::optional<Vec3> body_velocity;  // m/s, vehicle frame
};

// Reference trajectory point (from a simulator or an RTK/INS reference).
struct GroundTruth {
  GpsNanos time = 0;
  Vec3 position = Vec3::Zero();  // ECEF, m
  Vec3 velocity = Vec3::Zero();  // ECEF, m/s
  bool fixed = true;             // RTK quality: false for float or worse
};

}  // namespace canyon

#pragma once
// What the simulator knows beyond the log: how each pseudorange was made and the hidden states
// (receiver clocks, IMU biases) at each GNSS epoch. Tests and evaluations compare against these.
#include <array>
#include <string_view>

#include "solver/measurements.h"

namespace canyon {

// How a received signal reached the antenna (the component of the error mixture it drew from).
enum class SignalPath { LineOfSight, Multipath, NonLineOfSight };
std::string_view signalPathName(SignalPath path);  // "LOS", "multipath", "NLOS"

struct ObservationTruth {
  GpsNanos time = 0;
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  SignalPath path = SignalPath::LineOfSight;
  // correctedPseudorange(obs) - predictRange(sat, truth).range - receiver clock of the system
  // = mixture_error + iono_residual + tropo_residual.
  double total_error = 0;
  double mixture_error = 0;     // m, drawn from the signal's component of the mixture
  double iono_residual = 0;     // m, applied minus reported ionospheric delay
  double tropo_residual = 0;    // m, applied minus reported tropospheric delay
  double los_sigma = 0;         // m, sigma of the LOS component at this elevation and reported C/N0
  double skyline_elevation = 0; // rad, building skyline towards the satellite (0 in open sky)
};

struct EpochTruth {
  GpsNanos time = 0;
  std::array<double, kNumSystems> receiver_clock{};  // m, the delta_sys the estimators estimate
  double receiver_clock_drift = 0;                    // m/s
  Vec3 accel_bias = Vec3::Zero();                     // m/s^2, body frame (0 without an IMU)
  Vec3 gyro_bias = Vec3::Zero();                      // rad/s, body frame
  int satellites_above_mask = 0;                      // in view geometrically, blocked or not
  int blocked_not_received = 0;                       // above the mask but not received
};

}  // namespace canyon

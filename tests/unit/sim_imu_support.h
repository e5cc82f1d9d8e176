#pragma once
// What the tests of the simulated IMU and of the INS take from a simulated run: a scenario with a
// perfect IMU, the IMU samples and the truth of a log, the drive simulate() builds, and the true
// body -> ECEF attitude at a time of that drive.
#include <cmath>
#include <map>
#include <variant>
#include <vector>

#include "clients/sim/drive.h"
#include "clients/sim/random_streams.h"
#include "clients/sim/simulator.h"
#include "solver/geodesy.h"

namespace canyon::test {

// A run whose IMU is perfect: no noise, no bias, exact attitude.
inline ScenarioOptions perfectImu(double duration_s) {
  ScenarioOptions o;
  o.drive.duration_s = duration_s;
  o.position_fixes = false;
  ImuOptions& i = o.imu;
  i.accel_noise_density = i.accel_bias_sigma_mps2 = i.accel_bias_random_walk = 0;
  i.gyro_noise_density_dps = i.gyro_bias_sigma_dps = i.gyro_bias_random_walk_dps = 0;
  i.attitude_roll_pitch_sigma_deg = i.attitude_yaw_sigma_deg = 0;
  return o;
}

inline std::vector<ImuSample> imuOf(const SimulatedLog& log) {
  std::vector<ImuSample> out;
  for (const LogRecord& r : log.records) {
    if (const auto* s = std::get_if<ImuSample>(&r)) out.push_back(*s);
  }
  return out;
}

inline std::map<GpsNanos, GroundTruth> truthOf(const SimulatedLog& log) {
  std::map<GpsNanos, GroundTruth> out;
  for (const LogRecord& r : log.records) {
    if (const auto* t = std::get_if<GroundTruth>(&r)) out[t->time] = *t;
  }
  return out;
}

// The drive simulate() builds for these options (same streams, same planner).
inline sim::Drive driveOf(const ScenarioOptions& o) {
  std::mt19937_64 rng = sim::makeStream(o.seed, sim::RandomStream::Drive);
  return sim::Drive(o.drive, o.city, sim::StreetGrid(o.city.grid_bearing_deg * M_PI / 180, o.city.block_length_m),
                    rng);
}

// The true attitude R_EB (body -> ECEF) t seconds after the start of the drive.
inline Mat3 trueAttitudeEcef(const SimulatedLog& log, const sim::Drive& drive, double t) {
  return enuToEcefRotation(log.origin_ecef) * drive.at(t).attitude.toRotationMatrix();
}

}  // namespace canyon::test

#pragma once
// What the INS tests share: a simulated drive with a raw IMU (no AHRS attitude) and the true
// navigation state at a time of it.
#include "sim_imu_support.h"
#include "solver/ins/nav_state.h"

namespace canyon::test {

// A raw IMU (specific force and angular rate only); noise-free unless the test adds noise.
inline ScenarioOptions rawImu(double duration_s) {
  ScenarioOptions o = perfectImu(duration_s);
  o.imu.orientation = false;
  return o;
}

struct SimulatedRun {
  ScenarioOptions options;
  SimulatedLog log;
  sim::Drive drive;
  std::vector<ImuSample> imu;
  std::map<GpsNanos, GroundTruth> truth;
  GpsNanos start = 0;  // the first sample's time

  explicit SimulatedRun(const ScenarioOptions& o)
      : options(o), log(simulate(o)), drive(driveOf(o)), imu(imuOf(log)), truth(truthOf(log)),
        start(imu.front().time) {}

  GpsNanos at(double t) const { return start + fromSeconds(t); }
  // The true state at a truth time (a whole GNSS epoch).
  ins::NavState state(double t) const {
    const GroundTruth& g = truth.at(at(t));
    return {trueAttitudeEcef(log, drive, t), g.velocity, g.position};
  }
};

}  // namespace canyon::test

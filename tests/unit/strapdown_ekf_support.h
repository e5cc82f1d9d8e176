#pragma once
// What the strapdown estimator tests (ES-EKF and FGO) share: options for a strapdown estimator
// with the simulated IMU's noise, the simulated drive with that IMU, and the GNSS outage
// comparison with the constant-velocity model.
#include <gtest/gtest.h>

#include <iostream>
#include <vector>

#include "ins_test_support.h"
#include "solver/estimation/estimator.h"
#include "solver/evaluation/outage_run.h"
#include "solver/percentile.h"

namespace canyon::test {

// The strapdown INS with the simulator's default IMU noise in datasheet units (scenario.h:
// accelerometer 8e-4 m/s^2/sqrt(Hz) = 0.048 m/s/sqrt(h), gyro 0.03 deg/s/sqrt(Hz) = 1.8 deg/sqrt(h),
// bias random walks 2e-4 m/s^2/sqrt(s) and 1e-3 deg/s/sqrt(s), i.e. 0.35 mg and 62 deg/h over 300 s).
inline EstimatorOptions strapdownOptions() {
  EstimatorOptions o;
  o.imu.mechanisation = ImuMechanisation::Strapdown;
  o.imu_noise.velocity_random_walk = 0.048;
  o.imu_noise.angle_random_walk = 1.8;
  o.imu_noise.accel_bias_instability = 0.36;
  o.imu_noise.gyro_bias_instability = 63;
  o.imu_noise.bias_correlation_s = 300;
  return o;
}

// A drive of `duration_s` with the default simulated IMU (noise, turn-on biases, bias random
// walks; the noise strapdownOptions() assumes), SPP position fixes, under open sky.
inline ScenarioOptions noisyRawImu(double duration_s) {
  ScenarioOptions o = rawImu(duration_s);
  ImuOptions& i = o.imu;
  i.accel_noise_density = 8e-4;
  i.accel_bias_sigma_mps2 = 0.03;
  i.accel_bias_random_walk = 2e-4;
  i.gyro_noise_density_dps = 0.03;
  i.gyro_bias_sigma_dps = 0.1;
  i.gyro_bias_random_walk_dps = 1e-3;
  o.position_fixes = true;
  o.city.buildings = false;  // open sky: an outage is the test's, not the city's
  return o;
}

struct OutageErrors {
  std::vector<double> ins, constant_velocity;
};

inline double median(const std::vector<double>& v) { return nearestRankPercentile(v, 50); }

// Ten outages of 10 s, 25 s apart: the strapdown estimator's prediction at each outage's end
// against the truth, and the constant-velocity model's (the same estimator without the IMU) on
// the same outages.
inline OutageErrors outageErrors(EstimatorKind kind, EstimatorOptions options) {
  const SimulatedLog log = simulate(noisyRawImu(300));
  const std::vector<Outage> windows = outageSchedule(log.records, 10, 40, 25);
  options.gnss.use_fix_covariance = true;  // the SPP fix's own covariance, for both models
  EstimatorOptions without_imu = options;
  without_imu.use_imu = false;
  const OutageRun ins = runWithOutages(kind, options, log.records, windows);
  const OutageRun cv = runWithOutages(kind, without_imu, log.records, windows);
  OutageErrors out;
  for (size_t k = 0; k < windows.size(); ++k) {
    const OutageResult &a = ins.outages[k], &b = cv.outages[k];
    EXPECT_TRUE(a.horizontal_error && b.horizontal_error) << "outage " << k << ": no prediction or no truth";
    if (!a.horizontal_error || !b.horizontal_error) continue;
    out.ins.push_back(*a.horizontal_error);
    out.constant_velocity.push_back(*b.horizontal_error);
    std::cout << estimatorName(kind) << " outage " << k << ": strapdown " << out.ins.back()
              << " m, constant velocity " << out.constant_velocity.back() << " m\n";
  }
  return out;
}

inline void expectInsBeatsConstantVelocity(EstimatorKind kind, const EstimatorOptions& options) {
  const OutageErrors e = outageErrors(kind, options);
  ASSERT_EQ(e.ins.size(), 10u);
  // The drive turns, brakes and stops every few blocks, so a 10 s constant-velocity guess is off
  // by tens of metres at many outages; an INS aligned and calibrated by the GNSS before is off by
  // its velocity error times 10 s plus the bias and tilt terms (0.5 (g dtheta + dba) t^2):
  // 0.1 m/s and 0.02 m/s^2 give about 2 m, hence a median under 4 m.
  EXPECT_LT(median(e.ins), 0.5 * median(e.constant_velocity));
  EXPECT_LT(median(e.ins), 4.0);
  int better = 0;
  for (size_t k = 0; k < e.ins.size(); ++k) better += e.ins[k] < e.constant_velocity[k];
  EXPECT_GE(better, 8) << estimatorName(kind) << ": the outage end was nearer the truth at only " << better
                       << " of 10 outages";
}

}  // namespace canyon::test

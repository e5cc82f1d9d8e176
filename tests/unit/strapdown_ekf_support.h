#pragma once
// What the error-state EKF tests share: options for a strapdown estimator with the simulated
// IMU's noise.
#include "ins_test_support.h"
#include "solver/estimation/estimator.h"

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

}  // namespace canyon::test

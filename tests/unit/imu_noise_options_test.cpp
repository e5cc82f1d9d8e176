// IMU noise in the estimator config: consumer MEMS defaults, datasheet units converted to SI, per
// vehicle overrides that inherit imu.noise, and every bad value refused naming its key.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/core/estimator_options.h"

namespace canyon {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseEstimatorOptions(yaml, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ImuNoiseOptions, DefaultsAreAConsumerMemsImuInSiUnits) {
  const ins::ImuNoise n = parseEstimatorOptions("", "empty").imu_noise;
  EXPECT_NEAR(n.gyroNoiseDensity(), 0.3 * M_PI / 180 / 60, 1e-15);  // 0.3 deg/sqrt(h) in rad/sqrt(s)
  EXPECT_NEAR(n.accelNoiseDensity(), 0.1 / 60, 1e-15);             // 0.1 m/s/sqrt(h) in m/s/sqrt(s)
  // Bias random walks reach the instability over the correlation time.
  EXPECT_NEAR(n.accelBiasRandomWalk() * std::sqrt(n.bias_correlation_s), 0.1 * 9.80665e-3, 1e-12);
  EXPECT_NEAR(n.gyroBiasRandomWalk() * std::sqrt(n.bias_correlation_s), 10 * M_PI / 180 / 3600, 1e-15);
  EXPECT_NO_THROW(n.validate());
}

TEST(ImuNoiseOptions, TheBundledConfigHoldsTheDefaults) {
  const EstimatorOptions o = loadEstimatorOptions(std::string(CANYON_CONFIG_DIR) + "/canyon.yaml");
  const ins::ImuNoise defaults;
  EXPECT_EQ(o.imu_noise.velocity_random_walk, defaults.velocity_random_walk);
  EXPECT_EQ(o.imu_noise.angle_random_walk, defaults.angle_random_walk);
  EXPECT_EQ(o.imu_noise.accel_bias_instability, defaults.accel_bias_instability);
  EXPECT_EQ(o.imu_noise.gyro_bias_instability, defaults.gyro_bias_instability);
  EXPECT_EQ(o.imu_noise.bias_correlation_s, defaults.bias_correlation_s);
  EXPECT_TRUE(o.vehicle_imu_noise.empty());
}

TEST(ImuNoiseOptions, EachVehicleInheritsImuNoiseAndOverridesWhatItGives) {
  const EstimatorOptions o = parseEstimatorOptions(R"(
imu:
  noise: {velocity_random_walk: 0.05, angle_random_walk: 0.2, gyro_bias_instability: 5}
  vehicle_noise:
    car1: {angle_random_walk: 0.1}
    walker: {accel_bias_instability: 1.0, bias_correlation_s: 100}
)", "t");
  EXPECT_EQ(o.imu_noise.velocity_random_walk, 0.05);
  EXPECT_EQ(o.imuNoiseFor("car1").angle_random_walk, 0.1);
  EXPECT_EQ(o.imuNoiseFor("car1").velocity_random_walk, 0.05);   // inherited
  EXPECT_EQ(o.imuNoiseFor("car1").gyro_bias_instability, 5);
  EXPECT_EQ(o.imuNoiseFor("walker").accel_bias_instability, 1.0);
  EXPECT_EQ(o.imuNoiseFor("walker").bias_correlation_s, 100);
  EXPECT_EQ(o.imuNoiseFor("walker").angle_random_walk, 0.2);
  EXPECT_EQ(o.imuNoiseFor("unknown").angle_random_walk, 0.2);    // a vehicle not listed: imu.noise
}

TEST(ImuNoiseOptions, BadValuesAreRefusedNamingTheKey) {
  EXPECT_NE(errorOf("imu: {noise: {angle_random_walk: -1}}").find("imu.noise.angle_random_walk: must be positive"),
            std::string::npos);
  EXPECT_NE(errorOf("imu: {noise: {velocity_random_walk: 0}}").find("imu.noise.velocity_random_walk"), std::string::npos);
  EXPECT_NE(errorOf("imu: {noise: {arw: 0.3}}").find("imu.noise.arw: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("imu: {noise: {gyro_bias_instability: fast}}").find("must be a number"), std::string::npos);
  EXPECT_NE(errorOf("imu: {vehicle_noise: {car1: {bias_correlation_s: -5}}}")
                .find("imu.vehicle_noise.car1.bias_correlation_s: must be positive"),
            std::string::npos);
  EXPECT_NE(errorOf("imu: {vehicle_noise: [car1]}").find("imu.vehicle_noise: must be a map"), std::string::npos);
  EXPECT_NE(errorOf("imu: {alignment: {heading_baseline_s: 0}}").find("imu.alignment.heading_baseline_s: must be positive"),
            std::string::npos);
  EXPECT_NE(errorOf("imu: {alignment: {baseline: 20}}").find("imu.alignment.baseline: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("imu: {noise: {angle_random_walk: -1}}").find("test.yaml"), std::string::npos);
  // Built in code, the struct checks itself.
  ins::ImuNoise bad;
  bad.gyro_bias_instability = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

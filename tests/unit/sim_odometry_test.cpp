// The simulated wheel odometry: the configured scale-factor error, biases, noise and quantisation,
// the variance it states, and its place in the log (off by default; on, at its rate, leaving the
// other records of the seed unchanged).
#include <gtest/gtest.h>

#include <cmath>

#include "clients/sim/odometry_model.h"
#include "clients/sim/random_streams.h"
#include "clients/sim/simulator.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(SimOdometry, MeasuresWithTheConfiguredScaleBiasNoiseAndQuantum) {
  WheelOdometryOptions o;
  o.enabled = true;
  o.speed_scale_error = 0.02;
  o.speed_bias_mps = 0.05;
  o.speed_noise_mps = 0.1;
  o.speed_quantum_mps = 0.02;
  o.yaw_rate_bias_dps = 0.2;
  o.yaw_rate_noise_dps = 0.3;
  o.yaw_rate_quantum_dps = 0.05;
  sim::OdometryModel model(o, sim::makeStream(3, sim::RandomStream::Odometry));
  constexpr int kSamples = 20000;
  double speed_sum = 0, speed_squares = 0, rate_sum = 0, rate_squares = 0;
  for (int i = 0; i < kSamples; ++i) {
    const OdometrySample s = model.measure(i, 10.0, 0.1);
    // Every reported value is a multiple of its quantum.
    EXPECT_NEAR(s.speed / 0.02, std::round(s.speed / 0.02), 1e-6);
    EXPECT_NEAR(s.yaw_rate / (0.05 * kDeg), std::round(s.yaw_rate / (0.05 * kDeg)), 1e-6);
    speed_sum += s.speed;
    speed_squares += s.speed * s.speed;
    rate_sum += s.yaw_rate;
    rate_squares += s.yaw_rate * s.yaw_rate;
    EXPECT_DOUBLE_EQ(s.speed_variance, 0.1 * 0.1 + 0.02 * 0.02 / 12);
    EXPECT_DOUBLE_EQ(s.yaw_rate_variance, std::pow(0.3 * kDeg, 2) + std::pow(0.05 * kDeg, 2) / 12);
  }
  const double speed_mean = speed_sum / kSamples, rate_mean = rate_sum / kSamples;
  EXPECT_NEAR(speed_mean, 1.02 * 10.0 + 0.05, 0.005);                 // 5 sigma of the mean
  EXPECT_NEAR(rate_mean, 0.1 + 0.2 * kDeg, 0.3 * kDeg / std::sqrt(kSamples) * 5);
  EXPECT_NEAR(std::sqrt(speed_squares / kSamples - speed_mean * speed_mean), 0.1, 0.005);
  EXPECT_NEAR(std::sqrt(rate_squares / kSamples - rate_mean * rate_mean), 0.3 * kDeg, 0.015 * kDeg);
}

TEST(SimOdometry, IsOffByDefaultAndWhenOnAddsOnlyOdometryAtItsRate) {
  ScenarioOptions o;
  o.drive.duration_s = 60;
  const SimulatedLog without = simulate(o);
  o.odometry.enabled = true;
  o.odometry.rate_hz = 20;
  const SimulatedLog with = simulate(o);
  std::vector<LogRecord> others;
  std::size_t odometry = 0;
  for (const LogRecord& r : with.records) {
    if (std::holds_alternative<OdometrySample>(r)) ++odometry;
    else others.push_back(r);
  }
  for (const LogRecord& r : without.records) EXPECT_FALSE(std::holds_alternative<OdometrySample>(r));
  EXPECT_EQ(odometry, 60u * 20 + 1);
  EXPECT_EQ(with.stats.odometry_samples, 60 * 20 + 1);
  // The other components draw from their own streams: the rest of the log is the same.
  ASSERT_EQ(others.size(), without.records.size());
  for (std::size_t i = 0; i < others.size(); ++i) {
    ASSERT_EQ(others[i].index(), without.records[i].index()) << i;
    ASSERT_EQ(recordTime(others[i]), recordTime(without.records[i])) << i;
  }
  // Records stay in time order with the odometry merged in.
  for (std::size_t i = 1; i < with.records.size(); ++i)
    ASSERT_LE(recordTime(with.records[i - 1]), recordTime(with.records[i])) << i;
}

TEST(SimOdometry, ScenarioRefusesAnOdometryWithoutStatedVariance) {
  ScenarioOptions o;
  o.odometry.speed_noise_mps = 0;
  o.odometry.speed_quantum_mps = 0;
  EXPECT_THROW(validateScenario(o), std::runtime_error);
  o = ScenarioOptions{};
  o.odometry.rate_hz = 0;
  EXPECT_THROW(validateScenario(o), std::runtime_error);
}

}  // namespace
}  // namespace canyon

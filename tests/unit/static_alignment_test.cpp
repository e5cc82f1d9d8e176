// Static coarse alignment on the simulator's standstill: roll and pitch from gravity, the gyro bias
// from the mean rate minus the Earth's rotation; refused when the samples are not a standstill.
#include <gtest/gtest.h>

#include <cmath>

#include "ins_test_support.h"
#include "solver/ins/so3.h"
#include "solver/ins/static_alignment.h"

namespace canyon {
namespace {

using test::SimulatedRun;

std::vector<ImuSample> between(const SimulatedRun& run, double t0, double t1) {
  std::vector<ImuSample> out;
  for (const ImuSample& s : run.imu)
    if (s.time >= run.at(t0) && s.time < run.at(t1)) out.push_back(s);
  return out;
}

double headingOf(const ins::NavState& s) {
  const Vec3 forward = enuToEcefRotation(s.position).transpose() * s.attitude.col(0);
  return std::atan2(forward.y(), forward.x());
}

TEST(StaticAlignment, RecoversTiltAndGyroBiasFromTheStandstill) {
  ScenarioOptions o = test::rawImu(20);
  o.imu.accel_noise_density = 8e-4;      // white noise on both, as the default simulated IMU
  o.imu.gyro_noise_density_dps = 0.03;
  o.imu.gyro_bias_sigma_dps = 0.1;       // a turn-on gyro bias to find
  const SimulatedRun run(o);
  const double rest = o.drive.initial_rest_s;
  const ins::NavState truth = run.state(0);
  const auto result = ins::alignStatic(between(run, 0, rest), truth.position, headingOf(truth));
  ASSERT_TRUE(result.alignment) << result.refusal->reason;
  const ins::StaticAlignment& a = *result.alignment;
  EXPECT_EQ(a.samples, 1000);
  // Tilt: the mean of 1000 samples of 0.008 m/s^2 noise is 2.5e-4 m/s^2, 2.6e-5 rad of gravity.
  EXPECT_LT(ins::logMap(truth.attitude.transpose() * a.attitude).norm(), 1.5e-4);
  // Gyro bias: 0.003 deg/s per sample over 1000 samples is 1.7e-4 rad/s of mean noise (one sigma).
  const Vec3 true_bias = run.log.epoch_truth.front().gyro_bias;
  EXPECT_GT(true_bias.norm(), 1e-4);
  EXPECT_LT((a.gyro_bias - true_bias).cwiseAbs().maxCoeff(), 7e-4);
}

TEST(StaticAlignment, WithoutNoiseTheGyroBiasIsExactOnceTheEarthRateIsTakenOut) {
  // The Earth's rate (7.3e-5 rad/s) is below the noise bound above; without noise nothing hides it.
  ScenarioOptions o = test::rawImu(20);
  o.imu.gyro_bias_sigma_dps = 0.1;
  const SimulatedRun run(o);
  const ins::NavState truth = run.state(0);
  const auto result = ins::alignStatic(between(run, 0, o.drive.initial_rest_s), truth.position, headingOf(truth));
  ASSERT_TRUE(result.alignment) << result.refusal->reason;
  EXPECT_LT((result.alignment->gyro_bias - run.log.epoch_truth.front().gyro_bias).norm(), 1e-9);
  // Tilt: normal gravity above the ellipsoid is not exactly along its normal (~1e-8 rad at 10 m).
  EXPECT_LT(ins::logMap(truth.attitude.transpose() * result.alignment->attitude).norm(), 1e-7);
}

TEST(StaticAlignment, RollAndPitchFollowTheirDefinition) {
  for (double roll : {-0.2, 0.0, 0.1}) {
    for (double pitch : {-0.15, 0.05}) {
      const Mat3 r_lb = ins::localAttitude(roll, pitch, 0.7);
      ImuSample s;
      s.specific_force = r_lb.transpose() * Vec3(0, 0, 9.79);
      std::vector<ImuSample> samples(200, s);
      for (std::size_t k = 0; k < samples.size(); ++k) samples[k].time = static_cast<GpsNanos>(k) * 10'000'000;
      const auto a = ins::alignStatic(samples, geodeticToEcef({0.39, 1.99, 10}), 0.7);
      ASSERT_TRUE(a.alignment) << a.refusal->reason;
      EXPECT_NEAR(a.alignment->roll, roll, 1e-12);
      EXPECT_NEAR(a.alignment->pitch, pitch, 1e-12);
    }
  }
}

TEST(StaticAlignment, RefusesWhatIsNotAStandstill) {
  const SimulatedRun run(test::rawImu(40));
  const ins::NavState truth = run.state(0);
  const auto moving = ins::alignStatic(between(run, 12, 30), truth.position, 0);
  ASSERT_TRUE(moving.refusal);
  EXPECT_NE(moving.refusal->reason.find("not at rest"), std::string::npos) << moving.refusal->reason;
  const auto few = ins::alignStatic(between(run, 0, 0.5), truth.position, 0);
  ASSERT_TRUE(few.refusal);
  EXPECT_NE(few.refusal->reason.find("at least 100"), std::string::npos) << few.refusal->reason;
  std::vector<ImuSample> falling = between(run, 0, 5);
  for (ImuSample& s : falling) s.specific_force *= 0.5;  // not gravity
  EXPECT_TRUE(ins::alignStatic(falling, truth.position, 0).refusal);
}

}  // namespace
}  // namespace canyon

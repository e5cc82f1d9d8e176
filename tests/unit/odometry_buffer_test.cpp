// OdometryBuffer: what an epoch takes from the odometry (speed at the epoch, turn since the
// previous one), and the samples it refuses.
#include "solver/estimation/odometry_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/estimation/estimator.h"

namespace canyon {
namespace {

constexpr GpsNanos kMs = 1'000'000;

OdometrySample sample(GpsNanos time, double speed, double yaw_rate) {
  OdometrySample s;
  s.time = time;
  s.speed = speed;
  s.yaw_rate = yaw_rate;
  s.speed_variance = 0.01;
  s.yaw_rate_variance = 1e-4;
  return s;
}

TEST(OdometryBuffer, IntegratesTheYawRateHeldFromEachSampleToTheNext) {
  OdometryBuffer b;
  // 10 Hz: 0.1 rad/s for the first half second, then 0.3 rad/s.
  for (int i = 0; i <= 10; ++i) ASSERT_TRUE(b.add(sample(i * 100 * kMs, 5, i < 5 ? 0.1 : 0.3), nullptr));
  const auto turn = b.turnBetween(0, 1000 * kMs, 500 * kMs);
  ASSERT_TRUE(turn);
  EXPECT_NEAR(turn->turn, 0.5 * 0.1 + 0.5 * 0.3, 1e-12);
  EXPECT_NEAR(turn->variance, 10 * 1e-4 * 0.01, 1e-15);  // ten holds of 0.1 s
  // An interval starting between samples takes the part of the hold inside it.
  const auto part = b.turnBetween(450 * kMs, 550 * kMs, 500 * kMs);
  ASSERT_TRUE(part);
  EXPECT_NEAR(part->turn, 0.05 * 0.1 + 0.05 * 0.3, 1e-12);
}

TEST(OdometryBuffer, AGapLongerThanAllowedDropsTheTurnAndAnOldSpeedIsNotUsed) {
  OdometryBuffer b;
  ASSERT_TRUE(b.add(sample(0, 5, 0.1), nullptr));
  ASSERT_TRUE(b.add(sample(100 * kMs, 5, 0.1), nullptr));
  ASSERT_TRUE(b.add(sample(900 * kMs, 5, 0.1), nullptr));  // 0.8 s without samples
  EXPECT_FALSE(b.turnBetween(0, 1000 * kMs, 500 * kMs));
  EXPECT_TRUE(b.turnBetween(0, 1000 * kMs, 900 * kMs));
  EXPECT_FALSE(b.turnBetween(-200 * kMs, 100 * kMs, 100 * kMs));  // nothing before the first sample
  ASSERT_TRUE(b.at(950 * kMs, 100 * kMs));
  EXPECT_EQ(b.at(950 * kMs, 100 * kMs)->time, 900 * kMs);
  EXPECT_FALSE(b.at(1100 * kMs, 100 * kMs));
  EXPECT_FALSE(b.at(-1, 100 * kMs));
}

TEST(OdometryBuffer, RefusesBadSamplesWithTheReason) {
  OdometryBuffer b;
  std::string why;
  OdometrySample s = sample(100, 5, 0.1);
  s.speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(b.add(s, &why));
  EXPECT_NE(why.find("speed is not finite"), std::string::npos) << why;
  s = sample(100, 5, 0.1);
  s.yaw_rate_variance = 0;
  EXPECT_FALSE(b.add(s, &why));
  EXPECT_NE(why.find("yaw-rate variance"), std::string::npos) << why;
  s = sample(100, 5, 0.1);
  s.body_velocity = Vec3(1, std::numeric_limits<double>::infinity(), 0);
  EXPECT_FALSE(b.add(s, &why));
  EXPECT_NE(why.find("body velocity"), std::string::npos) << why;
  ASSERT_TRUE(b.add(sample(100, 5, 0.1), &why));
  EXPECT_FALSE(b.add(sample(100, 5, 0.1), &why));
  EXPECT_NE(why.find("not after the previous"), std::string::npos) << why;
  EXPECT_TRUE(b.turnBetween(0, 100, 1000) == std::nullopt);
}

TEST(Estimator, RefusesBadOdometryWithTheReasonAndKeepsTheGoodSamples) {
  for (EstimatorKind k : kAllEstimators) {
    auto e = Estimator::create(k, EstimatorOptions{});
    std::string why;
    OdometrySample bad = sample(100, 5, 0.1);
    bad.speed_variance = -1;
    EXPECT_FALSE(e->addOdometry(bad, &why)) << estimatorName(k);
    EXPECT_NE(why.find("speed variance"), std::string::npos) << why;
    EXPECT_TRUE(e->addOdometry(sample(100, 5, 0.1), &why)) << why;
    EXPECT_FALSE(e->addOdometry(sample(50, 5, 0.1), &why));
  }
}

}  // namespace
}  // namespace canyon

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
  for (int i = 0; i <= 10; ++i) ASSERT_FALSE(b.add(sample(i * 100 * kMs, 5, i < 5 ? 0.1 : 0.3)));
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
  ASSERT_FALSE(b.add(sample(0, 5, 0.1)));
  ASSERT_FALSE(b.add(sample(100 * kMs, 5, 0.1)));
  ASSERT_FALSE(b.add(sample(900 * kMs, 5, 0.1)));  // 0.8 s without samples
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
  auto reason = [&](const OdometrySample& s) {
    const std::optional<Refusal> r = b.add(s);
    return r ? r->reason : std::string("(kept)");
  };
  OdometrySample s = sample(100, 5, 0.1);
  s.speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(reason(s).find("speed is not finite"), std::string::npos) << reason(s);
  s = sample(100, 5, 0.1);
  s.yaw_rate_variance = 0;
  EXPECT_NE(reason(s).find("yaw-rate variance"), std::string::npos) << reason(s);
  s = sample(100, 5, 0.1);
  s.body_velocity = Vec3(1, std::numeric_limits<double>::infinity(), 0);
  EXPECT_NE(reason(s).find("body velocity"), std::string::npos) << reason(s);
  ASSERT_FALSE(b.add(sample(100, 5, 0.1)));
  const std::optional<Refusal> again = b.add(sample(100, 5, 0.1));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->code, RefusalCode::OutOfOrder);
  EXPECT_NE(again->reason.find("not after the previous"), std::string::npos) << again->reason;
  EXPECT_TRUE(b.turnBetween(0, 100, 1000) == std::nullopt);
}

TEST(Estimator, RefusesBadOdometryWithTheReasonAndKeepsTheGoodSamples) {
  for (EstimatorKind k : kAllEstimators) {
    auto e = Estimator::create(k, EstimatorOptions{});
    OdometrySample bad = sample(100, 5, 0.1);
    bad.speed_variance = -1;
    const std::optional<Refusal> refused = e->addOdometry(bad);
    ASSERT_TRUE(refused) << estimatorName(k);
    EXPECT_NE(refused->reason.find("speed variance"), std::string::npos) << refused->reason;
    const std::optional<Refusal> kept = e->addOdometry(sample(100, 5, 0.1));
    EXPECT_FALSE(kept) << kept->reason;
    EXPECT_TRUE(e->addOdometry(sample(50, 5, 0.1)));
  }
}

}  // namespace
}  // namespace canyon

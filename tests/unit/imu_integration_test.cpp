#include "solver/core/imu_integration.h"

#include <gtest/gtest.h>

namespace canyon {
namespace {

std::vector<ImuSample> constantSamples(GpsNanos t0, double rate_hz, double seconds, const Vec3& f) {
  std::vector<ImuSample> out;
  const auto step = static_cast<GpsNanos>(kNanosPerSecond / rate_hz);
  for (GpsNanos t = t0; t <= t0 + fromSeconds(seconds); t += step) {
    ImuSample s;
    s.time = t;
    s.specific_force = f;
    s.orientation = Eigen::Quaterniond::Identity();
    out.push_back(s);
  }
  return out;
}

TEST(ImuIntegration, ConstantForceIntegratesExactly) {
  const Vec3 f(1.0, -2.0, 0.5);
  const auto samples = constantSamples(0, 100, 2.0, f);
  const ImuIncrement inc = integrateImu(samples, fromSeconds(0.5), fromSeconds(1.5));
  ASSERT_TRUE(inc.valid);
  EXPECT_EQ(inc.samples, 100);
  EXPECT_TRUE(inc.vel_force.isApprox(f * 1.0, 1e-12));
  EXPECT_TRUE(inc.pos_force.isApprox(f * 0.5, 1e-12));  // f t^2 / 2
  EXPECT_TRUE(inc.vel_rotation.isApprox(Mat3::Identity(), 1e-12));
  EXPECT_TRUE(inc.pos_rotation.isApprox(Mat3::Identity() * 0.5, 1e-12));
}

TEST(ImuIntegration, RotationIsAppliedPerSample) {
  auto samples = constantSamples(0, 100, 1.0, Vec3(1, 0, 0));
  for (auto& s : samples) s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const ImuIncrement inc = integrateImu(samples, 0, fromSeconds(1.0));
  ASSERT_TRUE(inc.valid);
  EXPECT_TRUE(inc.vel_force.isApprox(Vec3(0, 1, 0), 1e-12));
}

TEST(ImuIntegration, GapOrMissingAttitudeMakesIntervalUnusable) {
  auto samples = constantSamples(0, 100, 2.0, Vec3(0, 0, 9.8));
  samples.erase(samples.begin() + 50, samples.begin() + 80);  // 0.3 s hole
  EXPECT_FALSE(integrateImu(samples, 0, fromSeconds(1.0)).valid);
  auto no_attitude = constantSamples(0, 100, 2.0, Vec3(0, 0, 9.8));
  no_attitude[10].orientation.reset();
  EXPECT_FALSE(integrateImu(no_attitude, 0, fromSeconds(1.0)).valid);
  EXPECT_FALSE(integrateImu({}, 0, fromSeconds(1.0)).valid);
  // A stream that stops before the end of the interval is unusable too.
  EXPECT_FALSE(integrateImu(constantSamples(0, 100, 0.5, Vec3::Zero()), 0, fromSeconds(1.0)).valid);
}

}  // namespace
}  // namespace canyon

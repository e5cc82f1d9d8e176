// Strapdown mechanisation in ECEF on the simulator's raw IMU: noise-free, free-inertial (no aiding
// at all) over 60 s of driving with turns, it follows the true trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "ins_test_support.h"
#include "solver/ins/so3.h"
#include "solver/ins/strapdown.h"

namespace canyon {
namespace {

using test::SimulatedRun;

TEST(Strapdown, AtRestTheMechanisationStaysPut) {
  const SimulatedRun run(test::rawImu(12));
  ins::NavState s = run.state(0);
  const auto imu = ins::intervalsBetween(run.imu, run.at(0), run.at(10));
  ASSERT_FALSE(imu.refusal);
  s = ins::mechanise(s, imu.intervals);
  const ins::NavState truth = run.state(10);
  // Gravity, Coriolis and Earth rate cancel the IMU's at rest: anything left is a model error.
  EXPECT_LT((s.position - truth.position).norm(), 1e-4);
  EXPECT_LT((s.velocity - truth.velocity).norm(), 1e-5);
  // The simulator's rates carry ~1e-9 rad/s of central-difference error (docs/simulator.md).
  EXPECT_LT(ins::logMap(truth.attitude.transpose() * s.attitude).norm(), 1e-8);
}

double headingOf(const ins::NavState& s) {
  const Vec3 forward = enuToEcefRotation(s.position).transpose() * s.attitude.col(0);
  return std::atan2(forward.y(), forward.x());
}

// Heading turned (either way, rad) over [t0, t0 + duration], from the truth at whole seconds.
double turnedBetween(const SimulatedRun& run, double t0, double duration) {
  double turned = 0;
  for (double t = t0 + 1; t <= t0 + duration; t += 1)
    turned += std::abs(std::remainder(headingOf(run.state(t)) - headingOf(run.state(t - 1)), 2 * M_PI));
  return turned;
}

TEST(Strapdown, FreeInertialFollowsSixtySecondsOfDrivingWithTurns) {
  const SimulatedRun run(test::rawImu(300));
  const double duration = 60;
  // The first minute of driving that holds at least two 90-degree turns.
  double t0 = run.options.drive.initial_rest_s;
  while (turnedBetween(run, t0, duration) < 0.9 * M_PI && t0 + duration < 299) t0 += 1;
  const double turned = turnedBetween(run, t0, duration);
  ASSERT_GT(turned, 0.9 * M_PI) << "no minute of this drive holds two turns";
  ins::NavState s = run.state(t0);
  double worst_position = 0, worst_velocity = 0, worst_attitude = 0;
  for (int k = 0; k <= duration; ++k) {
    const double t = t0 + k;
    const ins::NavState truth = run.state(t);
    worst_position = std::max(worst_position, (s.position - truth.position).norm());
    worst_velocity = std::max(worst_velocity, (s.velocity - truth.velocity).norm());
    worst_attitude = std::max(worst_attitude, ins::logMap(truth.attitude.transpose() * s.attitude).norm());
    if (k == duration) break;
    const auto imu = ins::intervalsBetween(run.imu, run.at(t), run.at(t + 1));
    ASSERT_FALSE(imu.refusal) << imu.refusal->reason;
    s = ins::mechanise(s, imu.intervals);
  }
  EXPECT_GT((run.state(t0 + duration).position - run.state(t0).position).norm(), 200);
  // Bounds. The mechanisation integrates the attitude exactly for each interval's mean rate, and
  // the trapezoid mean of a smooth rate is off by w'' dt^2 / 12 (~1e-7 rad/s at this drive's yaw
  // accelerations), so the attitude stays within 1e-5 rad over the minute. A tilt error dtheta puts
  // g dtheta into the horizontal and grows the position as g dtheta t^2 / 2: 1e-6 rad of tilt held
  // for 60 s is 1.8 cm, hence 5 cm and, for its rate, 2e-3 m/s. An error in the Earth-rotation
  // terms does not fit inside them: an ignored Coriolis term (2e-3 m/s^2 at 15 m/s) alone is
  // metres after 60 s, an ignored Earth rate in the attitude 7e-5 rad/s.
  EXPECT_LT(worst_attitude, 1e-5);    // rad
  EXPECT_LT(worst_velocity, 2e-3);    // m/s
  EXPECT_LT(worst_position, 0.05);    // m
  std::cout << "free inertial over " << duration << " s: position " << worst_position << " m, velocity "
            << worst_velocity << " m/s, attitude " << worst_attitude << " rad, turned " << turned << " rad from t = "
            << t0 << " s\n";
}

TEST(Strapdown, IntervalsRefuseWhatCannotBeIntegrated) {
  const SimulatedRun run(test::rawImu(3));
  EXPECT_EQ(ins::intervalsBetween(run.imu, run.at(1), run.at(1)).refusal->code, RefusalCode::OutOfOrder);
  EXPECT_EQ(ins::intervalsBetween(run.imu, run.at(1), run.at(5)).refusal->code, RefusalCode::BadCount);
  std::vector<ImuSample> gap = run.imu;
  gap.erase(gap.begin() + 100, gap.begin() + 120);  // 0.21 s without samples
  const auto refused = ins::intervalsBetween(gap, run.at(0.5), run.at(2));
  ASSERT_TRUE(refused.refusal);
  EXPECT_NE(refused.refusal->reason.find("gap"), std::string::npos) << refused.refusal->reason;
  std::vector<ImuSample> twice = run.imu;
  twice[150].time = twice[149].time;
  EXPECT_EQ(ins::intervalsBetween(twice, run.at(0.5), run.at(2)).refusal->code, RefusalCode::OutOfOrder);
}

TEST(Strapdown, IntervalsBetweenSamplesInterpolateAndCoverTheSpan) {
  const SimulatedRun run(test::rawImu(3));
  const GpsNanos t0 = run.at(0.503), t1 = run.at(1.7071);
  const auto imu = ins::intervalsBetween(run.imu, t0, t1);
  ASSERT_FALSE(imu.refusal);
  double total = 0;
  for (const auto& m : imu.intervals) total += m.dt;
  EXPECT_NEAR(total, secondsBetween(t0, t1), 1e-12);
  EXPECT_NEAR(imu.intervals.front().dt, 0.007, 1e-12);
}

}  // namespace
}  // namespace canyon

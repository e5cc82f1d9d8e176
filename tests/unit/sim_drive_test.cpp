// The simulated drive: smooth, on the streets, within its limits, and with a truth whose velocity
// integrates to its position.
#include <gtest/gtest.h>

#include <cmath>

#include "clients/sim/city_model.h"
#include "clients/sim/drive.h"
#include "clients/sim/random_streams.h"
#include "clients/sim/simulator.h"
#include "clients/sim/speed_profile.h"
#include "clients/sim/street_route.h"
#include "sim_imu_support.h"

namespace canyon {
namespace {


using test::driveOf;

TEST(SimSpeedProfile, ASpeedChangeReachesItsTargetWithThePeakAccelerationAndCoversItsDistance) {
  sim::SpeedProfile p;
  p.hold(2);
  p.change(10, 1.5);
  EXPECT_DOUBLE_EQ(p.endSpeed(), 10);
  EXPECT_NEAR(p.endDistance(), sim::SpeedProfile::changeDistance(0, 10, 1.5), 1e-9);
  EXPECT_NEAR(p.endTime(), 2 + 2 * 10 / 1.5, 1e-12);
  double peak = 0;
  for (double t = 0; t <= p.endTime(); t += 0.001) peak = std::max(peak, p.at(t).a);
  EXPECT_NEAR(peak, 1.5, 1e-6);
  p.cruise(100);
  EXPECT_NEAR(p.endTime(), 2 + 20 / 1.5 + 10, 1e-9);
  EXPECT_DOUBLE_EQ(p.at(p.endTime() + 5).v, 10);  // keeps the last speed after the end
}

TEST(SimSpeedProfile, DistanceIsTheIntegralOfSpeedAndSpeedOfAcceleration) {
  sim::SpeedProfile p;
  p.hold(1);
  p.change(12, 1.5);
  p.cruise(50);
  p.change(4, 2.0);
  p.changeOver(0, 10);
  p.hold(3);
  const double h = 1e-3;
  double s = 0, v = 0;
  for (double t = 0; t + h <= p.endTime(); t += h) {
    // Simpson on each step.
    s += h / 6 * (p.at(t).v + 4 * p.at(t + h / 2).v + p.at(t + h).v);
    v += h / 6 * (p.at(t).a + 4 * p.at(t + h / 2).a + p.at(t + h).a);
    ASSERT_NEAR(s, p.at(t + h).s, 1e-6) << t;
    ASSERT_NEAR(v, p.at(t + h).v, 1e-6) << t;
  }
  EXPECT_DOUBLE_EQ(p.endSpeed(), 0);
}

TEST(SimStreetRoute, ATurnChangesTheHeadingByNinetyDegreesWithContinuousCurvature) {
  sim::StreetRoute route(Eigen::Vector2d::Zero(), 0);
  route.addStraight(50);
  route.addTurn(true, 25);
  route.addStraight(50);
  const double d = sim::StreetRoute::turnExtent(25);
  const sim::PathPoint end_of_turn = route.at(75);
  EXPECT_NEAR(end_of_turn.heading, M_PI / 2, 1e-12);
  EXPECT_NEAR(end_of_turn.position.x(), 50 + d, 1e-9);
  EXPECT_NEAR(end_of_turn.position.y(), d, 1e-9);
  EXPECT_NEAR(route.at(50).curvature, 0, 1e-12);
  EXPECT_NEAR(route.at(62.5).curvature, M_PI / 25, 1e-12);  // the peak, at mid-turn
  EXPECT_NEAR(route.at(75).curvature, 0, 1e-12);
  // Arc length is distance travelled: neighbouring points are about ds apart.
  for (double s = 0; s < 125; s += 0.5) {
    EXPECT_NEAR((route.at(s + 0.01).position - route.at(s).position).norm(), 0.01, 1e-6) << s;
  }
  // A right turn mirrors it.
  sim::StreetRoute right(Eigen::Vector2d::Zero(), 0);
  right.addTurn(false, 25);
  EXPECT_NEAR(right.at(25).position.y(), -d, 1e-9);
  EXPECT_NEAR(right.at(25).heading, -M_PI / 2, 1e-12);
}

TEST(SimDrive, StartsAtRestAndStaysWithinTheSpeedLimit) {
  ScenarioOptions o;
  o.drive.duration_s = 1800;
  const sim::Drive drive = driveOf(o);
  EXPECT_GE(drive.plannedDuration(), o.drive.duration_s);
  for (double t = 0; t < o.drive.initial_rest_s; t += 0.5) EXPECT_EQ(drive.at(t).speed, 0);
  double top = 0;
  for (double t = 0; t <= o.drive.duration_s; t += 0.05) {
    const sim::VehicleState s = drive.at(t);
    ASSERT_GE(s.speed, -1e-9) << t;
    ASSERT_LE(s.speed, o.drive.max_speed_mps + 1e-9) << t;
    ASSERT_LE(std::abs(s.along_track_acceleration), std::max(o.drive.acceleration_mps2, o.drive.braking_mps2) + 1e-9);
    top = std::max(top, s.speed);
  }
  EXPECT_GT(top, o.drive.cruise_speed_min_mps);
}

TEST(SimDrive, AccelerationAndYawRateChangeSmoothly) {
  ScenarioOptions o;
  o.drive.duration_s = 600;
  const sim::Drive drive = driveOf(o);
  const double h = 1e-3;
  sim::VehicleState previous = drive.at(0);
  double worst = 0;
  for (double t = h; t <= o.drive.duration_s; t += h) {
    const sim::VehicleState s = drive.at(t);
    worst = std::max(worst, (s.acceleration - previous.acceleration).norm());
    previous = s;
  }
  // Jerk stays below about 7 m/s^3: the acceleration never jumps.
  EXPECT_LT(worst, 7 * h);
  double worst_rate = 0;
  Eigen::Vector3d previous_rate = drive.angularRate(0);
  for (double t = 0.01; t <= o.drive.duration_s; t += 0.01) {
    const Eigen::Vector3d rate = drive.angularRate(t);
    worst_rate = std::max(worst_rate, (rate - previous_rate).norm());
    previous_rate = rate;
  }
  EXPECT_LT(worst_rate, 0.01);  // rad/s per 10 ms
}

TEST(SimDrive, StaysOnTheStreetsAndOutOfTheBuildings) {
  ScenarioOptions o;
  o.drive.duration_s = 1800;
  const sim::Drive drive = driveOf(o);
  const double L = o.city.block_length_m;
  const double extent = sim::StreetRoute::turnExtent(o.drive.turn_length_m);
  const double reach = o.drive.area_half_size_m + (o.drive.blocks_per_leg_max + 1) * L;
  std::mt19937_64 rng = sim::makeStream(o.seed, sim::RandomStream::City);
  const sim::CityModel city(o.city, reach, rng);
  int turning = 0;
  for (double t = 0; t <= o.drive.duration_s; t += 0.25) {
    const sim::VehicleState s = drive.at(t);
    const Eigen::Vector2d p = s.grid_position;
    const double off_u = std::abs(p.x() - L * std::round(p.x() / L));
    const double off_v = std::abs(p.y() - L * std::round(p.y() / L));
    if (s.curvature == 0) {
      ASSERT_LT(std::min(off_u, off_v), 1e-6) << "off the street centre line at t = " << t;
    } else {
      ++turning;
      ASSERT_LT(std::max(off_u, off_v), extent + 1e-6) << "turning away from an intersection at t = " << t;
    }
    ASSERT_EQ(city.heightAt(p), 0) << "inside a building at t = " << t;
    ASSERT_LE(p.cwiseAbs().maxCoeff(), reach) << t;
  }
  EXPECT_GT(turning, 0);
}

TEST(SimDrive, RedLightsStopTheCar) {
  ScenarioOptions o;
  o.drive.duration_s = 600;
  o.drive.stop_probability = 1;
  o.drive.blocks_per_leg_min = 2;
  const sim::Drive drive = driveOf(o);
  int stops = 0;
  bool stopped = true;  // the initial rest does not count
  for (double t = 0; t <= o.drive.duration_s; t += 0.1) {
    const bool now = drive.at(t).speed == 0;
    if (now && !stopped) ++stops;
    stopped = now;
  }
  EXPECT_GE(stops, 3);
}

TEST(SimDrive, TruthVelocityIntegratesToTruthPosition) {
  ScenarioOptions o;
  o.gnss_rate_hz = 10;
  o.imu.enabled = false;
  o.position_fixes = false;
  const SimulatedLog log = simulate(o);
  std::vector<GroundTruth> truth;
  for (const LogRecord& r : log.records) {
    if (const auto* t = std::get_if<GroundTruth>(&r)) truth.push_back(*t);
  }
  ASSERT_EQ(truth.size(), 3001u);
  Vec3 integrated = truth.front().position;
  double worst_step = 0;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double dt = secondsBetween(truth[i - 1].time, truth[i].time);
    const Vec3 step = 0.5 * (truth[i - 1].velocity + truth[i].velocity) * dt;
    worst_step = std::max(worst_step, (truth[i].position - truth[i - 1].position - step).norm());
    integrated += step;
  }
  EXPECT_LT(worst_step, 0.01);  // the trapezoid rule's own error at 10 Hz
  EXPECT_LT((integrated - truth.back().position).norm(), 0.05);
  EXPECT_GT((truth.back().position - truth.front().position).norm(), 100);  // it did go somewhere
}

}  // namespace
}  // namespace canyon

// The error-state EKF on the simulator's raw IMU: alignment (heading from the GNSS track, epochs
// refused before), the lever arm's Jacobians, and GNSS outages: at the end of 10 s without GNSS
// its prediction is nearer the truth than the constant-velocity model's, loosely and tightly coupled.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "solver/core/state_manifold.h"
#include "solver/estimation/strapdown_alignment.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/ins/so3.h"
#include "strapdown_ekf_support.h"

namespace canyon {
namespace {

using test::SimulatedRun;

double headingOf(const Mat3& attitude, const Vec3& position) {
  const Vec3 forward = enuToEcefRotation(position).transpose() * attitude.col(0);
  return std::atan2(forward.y(), forward.x());
}

TEST(LeverArm, FixAndPseudorangeJacobiansMatchNumericalOnTheAttitudeTangent) {
  const Coupling c = Coupling::Tight;
  VecX x = VecX::Zero(StateLayout::strapdownDimension(c));
  x.segment<3>(StateLayout::kPosition) = geodeticToEcef({0.39, 1.99, 30});
  x.segment<3>(StateLayout::attitudeIndex(c)) = Vec3(0.3, -0.2, 2.1);
  x(StateLayout::clockIndex(GnssSystem::GPS)) = 1234;
  const AntennaOffset offset{StateLayout::attitudeIndex(c), Vec3(0.8, -0.3, 1.2)};
  const StateManifold manifold = StateManifold::withRotationsAt({offset.attitude_index});

  const PositionFixFactor fix(0, x.head<3>() + Vec3(1, 2, 3), Mat3::Identity() * 4, offset);
  SatelliteObservation obs;
  obs.system = GnssSystem::GPS;
  obs.prn = 5;
  obs.sat_position = x.head<3>() + Vec3(1.2e7, -8e6, 1.6e7);
  obs.pseudorange = (obs.sat_position - x.head<3>()).norm() + 1240;
  const PseudorangeFactor range(0, obs, 9, offset);
  for (const Factor* f : {static_cast<const Factor*>(&fix), static_cast<const Factor*>(&range)}) {
    VecX error;
    std::vector<MatX> analytic;
    f->evaluate({&x}, error, &analytic);
    const MatX numerical = numericalJacobians(*f, {&x}, {manifold}).front();
    const MatX attitude = analytic[0].middleCols<3>(offset.attitude_index);
    // The lever arm's 1.5 m turns the antenna by ~1.5 m per rad (a wrong sign or axis is off by
    // that much). Central differences at 1e-4 rad leave (1e-4)^2 / 6 of it, and rounding of the
    // errors (a range of 2e7 m carries 4e-9 m) over 2e-4 rad adds up to 2e-5.
    EXPECT_LT((attitude - numerical.middleCols<3>(offset.attitude_index)).cwiseAbs().maxCoeff(), 1e-4) << f->type();
    EXPECT_GT(attitude.cwiseAbs().maxCoeff(), 0.1) << f->type();  // the lever arm is seen at all
    // Position and clock columns: the unit line of sight and 1, differenced over 6.4 m steps (the
    // floor of numericalJacobians at ECEF size): the range's curvature h^2 / r is ~2e-6 of it.
    EXPECT_LT((analytic[0] - numerical).cwiseAbs().maxCoeff(), 1e-4) << f->type();
  }
}

TEST(StrapdownAlignment, TakesTheHeadingFromTheGnssTrackOnceMoving) {
  ScenarioOptions o = test::rawImu(60);
  o.imu.accel_noise_density = 8e-4;  // the default simulated IMU's noise and turn-on gyro bias
  o.imu.gyro_noise_density_dps = 0.03;
  o.imu.gyro_bias_sigma_dps = 0.1;
  const SimulatedRun run(o);
  StrapdownAlignment alignment;
  std::optional<AlignedStart> start;
  GpsNanos aligned_at = 0;
  size_t next_imu = 0;
  for (const auto& [time, truth] : run.truth) {
    while (next_imu < run.imu.size() && run.imu[next_imu].time <= time) alignment.addImu(run.imu[next_imu++]);
    // Truth positions with 0.5 m of noise-like offset each epoch: the track a degraded RTK gives.
    const Vec3 wobble = 0.5 * Vec3(std::sin(time * 1e-9), std::cos(time * 1.3e-9), 0);
    start = alignment.addPosition(time, truth.position + wobble, 0.5);
    if (start) {
      aligned_at = time;
      break;
    }
    EXPECT_FALSE(alignment.waitingFor().empty());
  }
  ASSERT_TRUE(start) << alignment.waitingFor();
  const double t = secondsBetween(run.start, aligned_at);
  // Not while standing: the drive starts after its rest.
  EXPECT_GT(t, o.drive.initial_rest_s);
  EXPECT_LT(t, o.drive.initial_rest_s + 15);
  EXPECT_TRUE(start->from_standstill);
  const ins::NavState truth = run.state(t);
  // Heading: 0.7 m of position noise over the 5 m or more of track is 0.14 rad at worst; the
  // track's mean over the baseline lags the body by the turn the gyro carried (corrected).
  const double heading_error =
      std::remainder(headingOf(start->attitude, truth.position) - headingOf(truth.attitude, truth.position), 2 * M_PI);
  EXPECT_LT(std::abs(heading_error), 0.15);
  EXPECT_LE(std::abs(heading_error), 3 * start->attitude_sigmas.z());
  // Tilt: from the standstill's gravity (2.6e-5 rad of noise), carried over seconds by the gyro
  // less its bias (7e-4 rad/s of error at most, test static_alignment), and the body's own roll
  // and pitch since (the simulator's 0.5 deg per m/s^2 of cornering, 0.2 deg per m/s^2 braking).
  const Mat3 tilt = truth.attitude.transpose() * start->attitude;
  const Vec3 up_in_body = truth.attitude.transpose() * enuToEcefRotation(truth.position).col(2);
  EXPECT_LT(std::acos(std::min(1.0, (tilt * up_in_body).dot(up_in_body))), 0.01);
  // Gyro bias from the standstill (test static_alignment's bound).
  EXPECT_LT((start->gyro_bias - run.log.epoch_truth.front().gyro_bias).cwiseAbs().maxCoeff(), 7e-4);
  // Velocity: the track's mean over at most 5 s, while accelerating at up to 1.5 m/s^2.
  EXPECT_LT((start->velocity - truth.velocity).norm(), 4.0);
}

TEST(StrapdownAlignment, SaysInEnglishWhatItWaitsFor) {
  StrapdownAlignment alignment;
  EXPECT_EQ("waiting for " + alignment.waitingFor(), "waiting for the first GNSS position");
  // A GNSS position before any IMU sample.
  EXPECT_FALSE(alignment.addPosition(1'000'000'000, geodeticToEcef({0.39, 1.99, 30}), 1.0));
  EXPECT_EQ("waiting for " + alignment.waitingFor(), "waiting for the first IMU sample");
}

TEST(StrapdownEkf, RefusesEpochsBeforeAlignmentAndSaysWhenAligned) {
  ScenarioOptions o = test::rawImu(40);
  o.position_fixes = true;
  o.city.buildings = false;
  const SimulatedLog log = simulate(o);
  const OutageRun run = runWithOutages(EstimatorKind::EkfLc, test::strapdownOptions(), log.records, {});
  ASSERT_FALSE(run.refused.empty());
  ASSERT_FALSE(run.accepted.empty());
  const GpsNanos first = run.accepted.front().time;
  for (const EpochResult& r : run.refused) {
    EXPECT_LT(r.time, first);
    EXPECT_FALSE(r.aligned);
    EXPECT_EQ(r.refusal->code, RefusalCode::RejectedByModel);
    EXPECT_NE(r.refusal->reason.find("strapdown INS not aligned yet"), std::string::npos) << r.refusal->reason;
  }
  // The rest (10 s) cannot give a heading: every epoch in it is refused.
  EXPECT_GE(static_cast<int>(run.refused.size()), static_cast<int>(o.drive.initial_rest_s));
  for (const EpochResult& r : run.accepted) {
    EXPECT_TRUE(r.aligned);
    EXPECT_TRUE(r.used_imu || r.time == first);
    EXPECT_EQ(r.newest.state.size(), StateLayout::strapdownDimension(Coupling::Loose));
  }
  // The paper's AHRS mode never says aligned and keeps the GNSS state.
  const OutageRun ahrs = runWithOutages(EstimatorKind::EkfLc, EstimatorOptions{}, log.records, {});
  ASSERT_FALSE(ahrs.accepted.empty());
  EXPECT_FALSE(ahrs.accepted.front().aligned);
  EXPECT_EQ(ahrs.accepted.front().newest.state.size(), StateLayout::dimension(Coupling::Loose));
}

void expectInsBeatsConstantVelocity(EstimatorKind kind) {
  test::expectInsBeatsConstantVelocity(kind, test::strapdownOptions());
}

TEST(StrapdownEkf, LooselyCoupledOutageEndsNearerTheTruthThanConstantVelocity) {
  expectInsBeatsConstantVelocity(EstimatorKind::EkfLc);
}

TEST(StrapdownEkf, TightlyCoupledOutageEndsNearerTheTruthThanConstantVelocity) {
  expectInsBeatsConstantVelocity(EstimatorKind::EkfTc);
}

}  // namespace
}  // namespace canyon

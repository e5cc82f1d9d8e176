// The simulated IMU: specific force and angular rate are consistent with the truth trajectory
// (integrating them reproduces it), and the error model has the configured size.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "solver/geodesy.h"
#include "sim_imu_support.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;

using test::driveOf;
using test::imuOf;
using test::perfectImu;
using test::truthOf;

TEST(SimImu, AtRestTheAccelerometerMeasuresMinusGravity) {
  const SimulatedLog log = simulate(perfectImu(20));
  const Vec3 start = truthOf(log).begin()->second.position;
  const Vec3 g = normalGravityEcef(start);
  int at_rest = 0;
  for (const ImuSample& s : imuOf(log)) {
    if (secondsBetween(recordTime(log.records.front()), s.time) >= log.scenario.drive.initial_rest_s) break;
    ++at_rest;
    EXPECT_NEAR(s.specific_force.norm(), g.norm(), 1e-9);
    // In the local level frame it points straight up with the size of gravity (about 9.79 m/s^2).
    const Vec3 local = *s.orientation * s.specific_force;
    EXPECT_NEAR(local.z(), 9.7877, 1e-3);
    EXPECT_LT(local.head<2>().norm(), 1e-6);
  }
  EXPECT_EQ(at_rest, 1000);  // 10 s at 100 Hz
}

TEST(SimImu, AtRestTheNoisyAccelerometerAveragesToGravityWithinItsBias) {
  ScenarioOptions o;
  o.drive.duration_s = 20;
  const SimulatedLog log = simulate(o);
  double sum = 0;
  int n = 0;
  for (const ImuSample& s : imuOf(log)) {
    if (n == 1000) break;
    sum += s.specific_force.norm();
    ++n;
  }
  EXPECT_NEAR(sum / n, 9.7877, 0.2);  // 0.2 m/s^2 is more than four turn-on bias sigmas
}

TEST(SimImu, OnAStraightStreetAtConstantSpeedTheHorizontalSpecificForceVanishes) {
  ScenarioOptions o = perfectImu(200);
  o.drive.terrain_amplitude_m = 0;  // flat: no grade changes
  const SimulatedLog log = simulate(o);
  const sim::Drive drive = driveOf(o);
  const GpsNanos start = recordTime(log.records.front());
  int cruising = 0;
  for (const ImuSample& s : imuOf(log)) {
    const sim::VehicleState v = drive.at(secondsBetween(start, s.time));
    if (v.curvature != 0 || v.along_track_acceleration != 0 || v.speed < 3) continue;
    ++cruising;
    // Without acceleration only gravity and the Coriolis term 2 w_ie x v remain (up to 2.2e-3
    // m/s^2 at 15 m/s): the local frame is within 1e-4 rad of the origin's, far below 1e-5 here.
    const Vec3 earth_rate = enuToEcefRotation(log.origin_ecef).transpose() * Vec3(0, 0, kEarthRotationRate);
    const Vec3 coriolis = 2 * earth_rate.cross(v.velocity);
    const Vec3 local = *s.orientation * s.specific_force;
    EXPECT_LT((local.head<2>() - coriolis.head<2>()).norm(), 1e-5);
    EXPECT_NEAR(local.z() - coriolis.z(), 9.7877, 2e-3);
  }
  EXPECT_GT(cruising, 500);
}

TEST(SimImu, InATurnTheAccelerometerFeelsTheCentripetalForceTowardsTheTurn) {
  ScenarioOptions o = perfectImu(200);
  o.drive.terrain_amplitude_m = 0;
  const SimulatedLog log = simulate(o);
  const sim::Drive drive = driveOf(o);
  const GpsNanos start = recordTime(log.records.front());
  int turning = 0;
  for (const ImuSample& s : imuOf(log)) {
    const sim::VehicleState v = drive.at(secondsBetween(start, s.time));
    const double lateral = v.speed * v.speed * v.curvature;  // positive to the left
    if (std::abs(lateral) < 0.5) continue;
    ++turning;
    // Body y points left; the small body roll tilts a bit of gravity in as well.
    EXPECT_GT(s.specific_force.y() * lateral, 0);
    EXPECT_NEAR(s.specific_force.y(), lateral, 0.3 * std::abs(lateral));
    EXPECT_GT(s.angular_rate.z() * lateral, 0);  // yaw rate into the turn
  }
  EXPECT_GT(turning, 100);
}

TEST(SimImu, IntegratingSpecificForceWithOrientationAndGravityReproducesTheTruth) {
  const SimulatedLog log = simulate(perfectImu(300));
  const auto imu = imuOf(log);
  const auto truth = truthOf(log);
  Vec3 p = truth.begin()->second.position;
  Vec3 v = truth.begin()->second.velocity;
  // Relative to the Earth: a = f - 2 w_ie x v + g.
  const Vec3 earth_rate(0, 0, kEarthRotationRate);
  auto acceleration = [&](const ImuSample& s, const Vec3& at, const Vec3& velocity) -> Vec3 {
    return enuToEcefRotation(at) * (*s.orientation * s.specific_force) + normalGravityEcef(at) -
           2 * earth_rate.cross(velocity);
  };
  Vec3 a = acceleration(imu.front(), p, v);
  double worst_velocity = 0, worst_position = 0;
  for (std::size_t i = 1; i < imu.size(); ++i) {
    const double dt = secondsBetween(imu[i - 1].time, imu[i].time);
    // Predict the position for the new sample's gravity and frame, then integrate (trapezoid).
    const Vec3 p_guess = p + v * dt;
    const Vec3 a_next = acceleration(imu[i], p_guess, v + a * dt);
    const Vec3 v_next = v + 0.5 * (a + a_next) * dt;
    p += 0.5 * (v + v_next) * dt;
    v = v_next;
    a = a_next;
    if (auto it = truth.find(imu[i].time); it != truth.end()) {
      worst_velocity = std::max(worst_velocity, (v - it->second.velocity).norm());
      worst_position = std::max(worst_position, (p - it->second.position).norm());
    }
  }
  EXPECT_LT(worst_velocity, 1e-3);  // m/s after 300 s of driving (measured: 1e-5)
  EXPECT_LT(worst_position, 0.01);  // m (measured: 3e-5)
  EXPECT_GT(log.stats.distance_m, 1000);
}

TEST(SimImu, AtRestTheGyroMeasuresTheEarthRotation) {
  const SimulatedLog log = simulate(perfectImu(5));
  const double latitude = log.scenario.origin_latitude_deg * kDeg;
  for (const ImuSample& s : imuOf(log)) {
    const Vec3 local = *s.orientation * s.angular_rate;
    EXPECT_NEAR(local.x(), 0, 1e-10);
    EXPECT_NEAR(local.y(), kEarthRotationRate * std::cos(latitude), 1e-10);
    EXPECT_NEAR(local.z(), kEarthRotationRate * std::sin(latitude), 1e-10);
  }
}

TEST(SimImu, IntegratedYawRateFollowsTheReportedHeading) {
  const SimulatedLog log = simulate(perfectImu(300));
  const auto imu = imuOf(log);
  auto yaw = [](const ImuSample& s) {
    const Vec3 forward = *s.orientation * Vec3::UnitX();
    return std::atan2(forward.y(), forward.x());
  };
  double integrated = 0, turned = 0, turned_either_way = 0;
  for (std::size_t i = 1; i < imu.size(); ++i) {
    const double dt = secondsBetween(imu[i - 1].time, imu[i].time);
    const Vec3 earth_local(0, kEarthRotationRate * std::cos(22.3 * kDeg), kEarthRotationRate * std::sin(22.3 * kDeg));
    auto relative_rate = [&](const ImuSample& s) { return (*s.orientation * s.angular_rate - earth_local).z(); };
    integrated += 0.5 * (relative_rate(imu[i - 1]) + relative_rate(imu[i])) * dt;
    const double step = std::remainder(yaw(imu[i]) - yaw(imu[i - 1]), 2 * M_PI);
    turned += step;
    turned_either_way += std::abs(step);
  }
  EXPECT_GT(turned_either_way, M_PI);  // at least two 90-degree turns
  EXPECT_NEAR(integrated, turned, 0.02);
}

TEST(SimImu, EpochTruthCarriesTheBiasOfTheSampleAtThatTime) {
  ScenarioOptions noisy = perfectImu(30);
  noisy.imu.accel_bias_sigma_mps2 = 0.03;
  noisy.imu.accel_bias_random_walk = 2e-3;
  noisy.imu.gyro_bias_sigma_dps = 0.1;
  const SimulatedLog clean_log = simulate(perfectImu(30));
  const SimulatedLog noisy_log = simulate(noisy);
  const auto clean = imuOf(clean_log), measured = imuOf(noisy_log);
  ASSERT_EQ(clean.size(), measured.size());
  std::map<GpsNanos, std::size_t> at;
  for (std::size_t i = 0; i < measured.size(); ++i) at[measured[i].time] = i;
  for (const EpochTruth& e : noisy_log.epoch_truth) {
    const std::size_t i = at.at(e.time);
    EXPECT_LT((measured[i].specific_force - clean[i].specific_force - e.accel_bias).norm(), 1e-12);
    EXPECT_LT((measured[i].angular_rate - clean[i].angular_rate - e.gyro_bias).norm(), 1e-12);
  }
  // The accelerometer bias walks: it is not the same at the first and the last epoch.
  EXPECT_NE(noisy_log.epoch_truth.front().accel_bias, noisy_log.epoch_truth.back().accel_bias);
}

TEST(SimImu, ScaleFactorErrorsScaleTheTrueValuesAndLeaveTheOtherDrawsAlone) {
  ScenarioOptions scaled = perfectImu(30);
  scaled.imu.accel_scale_factor_sigma_ppm = 1000;
  scaled.imu.gyro_scale_factor_sigma_ppm = 2000;
  scaled.imu.accel_noise_density = 8e-4;  // noise on: its draws must be the same with and without scale
  ScenarioOptions unscaled = scaled;
  unscaled.imu.accel_scale_factor_sigma_ppm = unscaled.imu.gyro_scale_factor_sigma_ppm = 0;
  ScenarioOptions clean = perfectImu(30);
  const auto truth = imuOf(simulate(clean)), with_scale = imuOf(simulate(scaled)), without = imuOf(simulate(unscaled));
  ASSERT_EQ(truth.size(), with_scale.size());
  // s per axis from one sample with a large true value, then every sample must follow it.
  const std::size_t probe = truth.size() / 2;
  Vec3 accel_scale, gyro_scale;
  for (int k = 0; k < 3; ++k) {
    accel_scale[k] = (with_scale[probe].specific_force[k] - without[probe].specific_force[k]) / truth[probe].specific_force[k];
  }
  const Vec3 rate = truth[probe].angular_rate;
  for (int k = 0; k < 3; ++k) gyro_scale[k] = (with_scale[probe].angular_rate[k] - without[probe].angular_rate[k]) / rate[k];
  EXPECT_GT(accel_scale.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(accel_scale.cwiseAbs().maxCoeff(), 5e-3);  // five sigmas
  EXPECT_GT(gyro_scale.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(gyro_scale.cwiseAbs().maxCoeff(), 1e-2);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Vec3 expected_force = without[i].specific_force + accel_scale.cwiseProduct(truth[i].specific_force);
    const Vec3 expected_rate = without[i].angular_rate + gyro_scale.cwiseProduct(truth[i].angular_rate);
    EXPECT_LT((with_scale[i].specific_force - expected_force).norm(), 1e-9);
    EXPECT_LT((with_scale[i].angular_rate - expected_rate).norm(), 1e-12);
  }
}

TEST(SimImu, NoiseHasTheConfiguredDensity) {
  ScenarioOptions noisy = perfectImu(60);
  noisy.imu.accel_noise_density = 8e-4;
  noisy.imu.gyro_noise_density_dps = 0.03;
  const auto clean = imuOf(simulate(perfectImu(60)));
  const auto measured = imuOf(simulate(noisy));
  double accel = 0, gyro = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    accel += (measured[i].specific_force - clean[i].specific_force).squaredNorm();
    gyro += (measured[i].angular_rate - clean[i].angular_rate).squaredNorm();
  }
  const double n = 3.0 * clean.size();  // 18003 values: the sample deviation is within 1 %
  EXPECT_NEAR(std::sqrt(accel / n), 8e-4 * std::sqrt(100.0), 0.05 * 8e-3);
  EXPECT_NEAR(std::sqrt(gyro / n), 0.03 * kDeg * std::sqrt(100.0), 0.05 * 0.3 * kDeg);
}

TEST(SimImu, AttitudeErrorsHaveTheConfiguredSize) {
  ScenarioOptions base = perfectImu(3600);
  base.imu.rate_hz = 10;  // enough to sample a 60 s Gauss-Markov process, and cheaper
  base.position_fixes = false;
  ScenarioOptions noisy = base;
  noisy.imu.attitude_roll_pitch_sigma_deg = 0.2;
  noisy.imu.attitude_yaw_sigma_deg = 1.0;
  const auto truth = imuOf(simulate(base));
  const auto reported = imuOf(simulate(noisy));
  double yaw = 0, tilt = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Vec3 f_true = *truth[i].orientation * Vec3::UnitX(), f_rep = *reported[i].orientation * Vec3::UnitX();
    const double dy = std::remainder(std::atan2(f_rep.y(), f_rep.x()) - std::atan2(f_true.y(), f_true.x()), 2 * M_PI);
    yaw += dy * dy;
    const Vec3 up_true = *truth[i].orientation * Vec3::UnitZ(), up_rep = *reported[i].orientation * Vec3::UnitZ();
    const double t = std::acos(std::clamp(up_true.dot(up_rep), -1.0, 1.0));
    tilt += t * t;
  }
  const double n = truth.size();
  // A 60 s process over an hour gives about 30 independent values: bounds of +-40 % are 3 sigma.
  EXPECT_NEAR(std::sqrt(yaw / n) / kDeg, 1.0, 0.4);
  EXPECT_NEAR(std::sqrt(tilt / n) / kDeg, 0.2 * std::sqrt(2.0), 0.4 * 0.2 * std::sqrt(2.0));
}

}  // namespace
}  // namespace canyon

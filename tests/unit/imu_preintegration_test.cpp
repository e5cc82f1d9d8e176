// IMU preintegration on the simulator's raw IMU: the preintegrated deltas predict what the
// step-by-step ECEF mechanisation gives, their bias Jacobians are the numerical ones, the
// first-order bias correction is accurate to second order, and the covariance has the size of
// integrated white noise.
#include <gtest/gtest.h>

#include <cmath>

#include "ins_test_support.h"
#include "solver/ins/imu_preintegration.h"
#include "solver/ins/so3.h"
#include "solver/ins/strapdown.h"

namespace canyon {
namespace {

using test::SimulatedRun;

// The noise defaults (ins/imu_noise.h) do not enter the deltas, only the covariance.
ins::ImuPreintegration integrate(const std::vector<ins::ImuInterval>& imu, const ins::ImuBias& bias) {
  ins::ImuPreintegration pim(bias, ins::ImuNoise{});
  pim.add(imu);
  return pim;
}

std::vector<ins::ImuInterval> intervals(const SimulatedRun& run, double t0, double t1) {
  const auto imu = ins::intervalsBetween(run.imu, run.at(t0), run.at(t1));
  if (imu.refusal) throw std::runtime_error(imu.refusal->reason);
  return imu.intervals;
}

// Deltas as one vector [Log(dR), dv, dp] relative to reference deltas (rotation on the right).
Eigen::Matrix<double, 9, 1> difference(const ins::PreintegratedDeltas& a, const ins::PreintegratedDeltas& ref) {
  Eigen::Matrix<double, 9, 1> d;
  d << ins::logMap(ref.rotation.transpose() * a.rotation), a.velocity - ref.velocity, a.position - ref.position;
  return d;
}

TEST(ImuPreintegration, PredictsWhatTheStepByStepMechanisationGives) {
  const SimulatedRun run(test::rawImu(60));
  const ins::ImuBias bias{Vec3(0.02, -0.03, 0.01), Vec3(1e-3, -2e-3, 5e-4)};  // applied to both
  double worst_p = 0, worst_v = 0, worst_r = 0;
  for (double t = run.options.drive.initial_rest_s; t < 59; t += 1) {
    const ins::NavState i = run.state(t);
    const auto imu = intervals(run, t, t + 1);
    const ins::NavState stepped = ins::mechanise(i, imu, bias);
    const ins::NavState predicted = ins::predict(i, integrate(imu, bias), bias, ins::gravitationEcef(i.position));
    worst_p = std::max(worst_p, (predicted.position - stepped.position).norm());
    worst_v = std::max(worst_v, (predicted.velocity - stepped.velocity).norm());
    worst_r = std::max(worst_r, ins::logMap(stepped.attitude.transpose() * predicted.attitude).norm());
  }
  // Both integrate the same intervals; what differs is gravity: the preintegration holds the
  // gravitation of p_i over the second, the mechanisation takes it at each step. Its gradient
  // (~3e-6 s^-2 vertically, half that horizontally) over the <= 15 m driven in a second is
  // <= 3e-5 m/s^2, i.e. <= 3e-5 m/s and 1.5e-5 m. The Earth terms are exact in both (series
  // remainders ~1e-8). Attitude: identical up to rounding.
  EXPECT_LT(worst_v, 1e-4);
  EXPECT_LT(worst_p, 5e-5);
  EXPECT_LT(worst_r, 1e-10);
}

TEST(ImuPreintegration, BiasJacobiansAreTheNumericalOnes) {
  const SimulatedRun run(test::rawImu(40));
  const auto imu = intervals(run, 25, 26);  // driving
  const ins::ImuBias b0{Vec3(0.01, 0.02, -0.01), Vec3(2e-3, -1e-3, 1e-3)};
  const ins::ImuPreintegration pim = integrate(imu, b0);
  const double h = 1e-5;
  Eigen::Matrix<double, 9, 6> numeric;
  for (int k = 0; k < 6; ++k) {
    ins::ImuBias plus = b0, minus = b0;
    (k < 3 ? plus.accel[k] : plus.gyro[k - 3]) += h;
    (k < 3 ? minus.accel[k] : minus.gyro[k - 3]) -= h;
    numeric.col(k) = (difference(integrate(imu, plus).deltas(), pim.deltas()) -
                      difference(integrate(imu, minus).deltas(), pim.deltas())) /
                     (2 * h);
  }
  Eigen::Matrix<double, 9, 6> analytic = Eigen::Matrix<double, 9, 6>::Zero();
  analytic.block<3, 3>(0, 3) = pim.rotationByGyro();
  analytic.block<3, 3>(3, 0) = pim.velocityByAccel();
  analytic.block<3, 3>(3, 3) = pim.velocityByGyro();
  analytic.block<3, 3>(6, 0) = pim.positionByAccel();
  analytic.block<3, 3>(6, 3) = pim.positionByGyro();
  // Central differences at h = 1e-5 are good to ~1e-9 relative here; 1e-6 of the largest entry
  // (dp/dbg ~ g dt^3 / 6 ~ 2) leaves room for rounding and nothing for a wrong term.
  EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-6 * numeric.cwiseAbs().maxCoeff())
      << "analytic\n" << analytic << "\nnumeric\n" << numeric;
  EXPECT_GT(numeric.cwiseAbs().maxCoeff(), 0.1);
}

TEST(ImuPreintegration, BiasCorrectionIsAccurateToFirstOrder) {
  const SimulatedRun run(test::rawImu(40));
  const auto imu = intervals(run, 25, 26);
  const ins::ImuBias b0;
  const ins::ImuPreintegration pim = integrate(imu, b0);
  // A realistic bias change: 0.05 m/s^2 and 0.5 deg/s, then half and a quarter of it.
  const ins::ImuBias change{Vec3(0.05, -0.03, 0.04), Vec3(0.5, -0.3, 0.4) * M_PI / 180};
  double previous = 0;
  for (double scale : {1.0, 0.5, 0.25}) {
    const ins::ImuBias b{b0.accel + scale * change.accel, b0.gyro + scale * change.gyro};
    const auto exact = integrate(imu, b).deltas();
    const auto first_order = pim.corrected(b);
    const double residual = difference(first_order, exact).norm();
    const double moved = difference(exact, pim.deltas()).norm();
    // The correction takes the deltas most of the way: what is left is second order, a small
    // fraction of the change, and shrinks four-fold when the bias change halves.
    EXPECT_LT(residual, 0.01 * moved) << "scale " << scale;
    if (previous > 0) {
      EXPECT_GT(previous / residual, 3.5) << "scale " << scale;
      EXPECT_LT(previous / residual, 4.5) << "scale " << scale;
    }
    previous = residual;
  }
}

TEST(ImuPreintegration, CovarianceIsThatOfIntegratedWhiteNoise) {
  // At rest with no rotation: the rotation error is a gyro random walk, sigma^2 = q_g^2 T; the
  // velocity error an accelerometer random walk q_a^2 T, the position its integral q_a^2 T^3 / 3.
  ins::ImuNoise noise;
  ins::ImuPreintegration pim(ins::ImuBias{}, noise);
  for (int k = 0; k < 400; ++k) pim.add(ins::ImuInterval{Vec3::Zero(), Vec3::Zero(), 0.0025});
  const double t = pim.dt(), qa = noise.accelNoiseDensity(), qg = noise.gyroNoiseDensity();
  const ins::Mat9& c = pim.covariance();
  EXPECT_NEAR(t, 1.0, 1e-12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(c(k, k), qg * qg * t, 1e-9 * qg * qg);
    EXPECT_NEAR(c(3 + k, 3 + k), qa * qa * t, 1e-9 * qa * qa);
    EXPECT_NEAR(c(6 + k, 6 + k), qa * qa * t * t * t / 3, 0.01 * qa * qa / 3);  // discretisation: 1/(4 n^2)
    EXPECT_NEAR(c(3 + k, 6 + k), qa * qa * t * t / 2, 1e-9 * qa * qa);
  }
  EXPECT_THROW(ins::ImuPreintegration(ins::ImuBias{}, ins::ImuNoise{-1}), std::invalid_argument);
}

TEST(ImuPreintegration, TiltCouplesGyroNoiseIntoVelocityUnderGravity) {
  // With the accelerometer sensing gravity, an attitude error tilts it: the velocity variance
  // gains g^2 q_g^2 T^3 / 3 on the horizontal axes and nothing on the vertical one.
  ins::ImuNoise noise;
  ins::ImuPreintegration pim(ins::ImuBias{}, noise);
  const double g = 9.8;
  for (int k = 0; k < 1000; ++k) pim.add(ins::ImuInterval{Vec3(0, 0, g), Vec3::Zero(), 0.001});
  const double t = pim.dt(), qa = noise.accelNoiseDensity(), qg = noise.gyroNoiseDensity();
  const ins::Mat9& c = pim.covariance();
  EXPECT_NEAR(c(3, 3), qa * qa * t + g * g * qg * qg * t * t * t / 3, 0.01 * g * g * qg * qg / 3);
  EXPECT_NEAR(c(5, 5), qa * qa * t, 1e-9 * qa * qa);
}

}  // namespace
}  // namespace canyon

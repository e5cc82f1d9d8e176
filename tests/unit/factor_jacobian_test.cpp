// Every factor's analytic Jacobians agree with central differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "solver/core/process_model.h"
#include "solver/factors/marginal_prior_factor.h"
#include "solver/factors/non_holonomic_factor.h"
#include "solver/factors/odometry_speed_factor.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/prior_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/factors/yaw_rate_factor.h"
#include "solver/geodesy.h"

namespace canyon {
namespace {

VecX randomState(Coupling c, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  VecX x(StateLayout::dimension(c));
  for (int i = 0; i < x.size(); ++i) x(i) = n(rng);
  x.segment<3>(StateLayout::kPosition) = geodeticToEcef({0.39, 1.99, 20.0}) + Vec3(n(rng), n(rng), n(rng)) * 50.0;
  x.segment<3>(StateLayout::kVelocity) *= 10.0;
  if (c == Coupling::Tight) x.segment<kNumSystems>(StateLayout::kClock) *= 1e4;
  return x;
}

void expectJacobiansMatch(const Factor& f, const std::vector<const VecX*>& states, double tol) {
  VecX error;
  std::vector<MatX> analytic;
  f.evaluate(states, error, &analytic);
  const std::vector<MatX> numeric = numericalJacobians(f, states);
  ASSERT_EQ(analytic.size(), numeric.size());
  for (size_t k = 0; k < analytic.size(); ++k) {
    ASSERT_EQ(analytic[k].rows(), numeric[k].rows());
    ASSERT_EQ(analytic[k].cols(), numeric[k].cols());
    EXPECT_LT((analytic[k] - numeric[k]).cwiseAbs().maxCoeff(), tol) << f.type() << " block " << k << "\nanalytic\n"
                                                                        << analytic[k] << "\nnumeric\n" << numeric[k];
  }
}

TEST(FactorJacobians, PseudorangeMatchesNumerical) {
  std::mt19937_64 rng(1);
  const VecX x = randomState(Coupling::Tight, rng);
  SatelliteObservation obs;
  obs.system = GnssSystem::BeiDou;
  obs.prn = 12;
  obs.sat_position = Vec3(-1.2e7, 2.1e7, 1.1e7);
  obs.pseudorange = 2.2e7;
  PseudorangeFactor f(0, obs, 4.0);
  expectJacobiansMatch(f, {&x}, 1e-5);
}

TEST(FactorJacobians, PositionFixMatchesNumerical) {
  std::mt19937_64 rng(2);
  const VecX x = randomState(Coupling::Loose, rng);
  PositionFixFactor f(0, x.head<3>() + Vec3(3, -2, 1), Mat3::Identity() * 25.0);
  expectJacobiansMatch(f, {&x}, 1e-6);
}

TEST(FactorJacobians, TransitionWithImuMatchesNumerical) {
  std::mt19937_64 rng(3);
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    const VecX a = randomState(c, rng), b = randomState(c, rng);
    ImuIncrement inc;
    inc.valid = true;
    inc.dt = 1.0;
    inc.vel_force = Vec3(0.3, -0.1, 9.8);
    inc.vel_rotation = Mat3::Identity();
    inc.pos_force = Vec3(0.15, -0.05, 4.9);
    inc.pos_rotation = Mat3::Identity() * 0.5;
    TransitionFactor f(0, 1, makeProcessModel(c, inc, a.head<3>(), ProcessNoise{}));
    expectJacobiansMatch(f, {&a, &b}, 1e-5);
  }
}

TEST(FactorJacobians, OdometrySpeedMatchesNumerical) {
  std::mt19937_64 rng(5);
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    const VecX x = randomState(c, rng);
    OdometrySpeedFactor f(0, 7.5, 0.01);
    expectJacobiansMatch(f, {&x}, 1e-6);
  }
}

TEST(FactorJacobians, YawRateMatchesNumericalBetweenStatesAndOnOne) {
  std::mt19937_64 rng(6);
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    const VecX a = randomState(c, rng), b = randomState(c, rng);
    YawRateFactor between(0, 1, a.head<3>(), 0.2, 1e-4, 1.0);
    expectJacobiansMatch(between, {&a, &b}, 1e-6);
    YawRateFactor on_one(1, a.segment<3>(StateLayout::kVelocity), Mat3::Identity() * 0.01, a.head<3>(), 0.2, 1e-4, 1.0);
    expectJacobiansMatch(on_one, {&b}, 1e-6);
  }
}

TEST(FactorJacobians, OdometryAtLowAndZeroSpeed) {
  // Checked when odometry's divergence was sought (it was not here). Between min_speed (1 m/s)
  // and standstill the yaw-rate row is the true one scaled by |v_h|^2 / min_speed^2: the same
  // direction, bounded instead of growing as 1 / |v_h|; at standstill both rows are zero.
  const Vec3 anchor = geodeticToEcef({0.39, 1.99, 20.0});
  const Mat3 enu_to_ecef = enuToEcefRotation(anchor);
  const VecX still = VecX::Zero(StateLayout::kTightDim);
  for (double speed : {2.0, 1.0, 0.5, 0.1}) {
    VecX a = still, b = still;
    a.head<3>() = b.head<3>() = anchor;
    a.segment<3>(StateLayout::kVelocity) = enu_to_ecef * Vec3(speed, 0.1 * speed, 0.0);
    b.segment<3>(StateLayout::kVelocity) = enu_to_ecef * Vec3(0.2 * speed, speed, 0.05);
    const YawRateFactor f(0, 1, anchor, 1.0, 1e-4, 1.0);
    VecX error;
    std::vector<MatX> analytic;
    f.evaluate({&a, &b}, error, &analytic);
    const std::vector<MatX> numerical = numericalJacobians(f, {&a, &b});
    for (int k = 0; k < 2; ++k) {
      const VecX& v = (k == 0 ? a : b);
      const Vec3 enu = enu_to_ecef.transpose() * v.segment<3>(StateLayout::kVelocity);
      const double scale = std::min(1.0, enu.head<2>().squaredNorm());  // min_speed 1 m/s
      EXPECT_LT((analytic[k] - scale * numerical[k]).cwiseAbs().maxCoeff(), 1e-5 * numerical[k].cwiseAbs().maxCoeff())
          << "speed " << speed << " state " << k;
    }
    const OdometrySpeedFactor speed_factor(0, 3.0, 0.01);
    expectJacobiansMatch(speed_factor, {&b}, 1e-6);
  }
  VecX error;
  std::vector<MatX> jacobians;
  YawRateFactor(0, 1, anchor, 1.0, 1e-4, 1.0).evaluate({&still, &still}, error, &jacobians);
  EXPECT_TRUE(error.allFinite());
  EXPECT_EQ(jacobians[0].cwiseAbs().maxCoeff(), 0.0);
  OdometrySpeedFactor(0, 3.0, 0.01).evaluate({&still}, error, &jacobians);
  EXPECT_DOUBLE_EQ(error(0), -3.0);
  EXPECT_EQ(jacobians[0].cwiseAbs().maxCoeff(), 0.0);
}

TEST(FactorJacobians, NonHolonomicMatchesNumerical) {
  std::mt19937_64 rng(7);
  const VecX x = randomState(Coupling::Tight, rng);
  const Mat3 r = enuToEcefRotation(x.head<3>());
  NonHolonomicFactor f(0, r.rightCols<2>().transpose(), Eigen::Vector2d(0.1, 0.0), 0.1);
  expectJacobiansMatch(f, {&x}, 1e-9);
}

// The models themselves: zero error on a consistent motion, the turn's sign and wrap-around.
TEST(OdometryFactors, YawRateErrorIsTheTurnOfTheHorizontalVelocity) {
  const Vec3 anchor = geodeticToEcef({0.39, 1.99, 20.0});
  const Mat3 r_gl = enuToEcefRotation(anchor);
  auto stateMoving = [&](double course, double up) {
    VecX x = VecX::Zero(StateLayout::kLooseDim);
    x.head<3>() = anchor;
    x.segment<3>(StateLayout::kVelocity) = r_gl * Vec3(10 * std::cos(course), 10 * std::sin(course), up);
    return x;
  };
  VecX error;
  // Left turn by 0.3 rad (counter-clockwise from above), climbing does not change the course.
  const VecX a = stateMoving(0.1, 0.0), b = stateMoving(0.4, 2.0);
  YawRateFactor turn_left(0, 1, anchor, 0.3, 1e-4, 1.0);
  turn_left.evaluate({&a, &b}, error, nullptr);
  EXPECT_NEAR(error(0), 0.0, 1e-12);
  YawRateFactor turn_right(0, 1, anchor, -0.3, 1e-4, 1.0);
  turn_right.evaluate({&a, &b}, error, nullptr);
  EXPECT_NEAR(error(0), 0.6, 1e-12);
  // Across the +-pi cut the error stays the small angle between the directions.
  const VecX c = stateMoving(M_PI - 0.05, 0.0), d = stateMoving(-M_PI + 0.05, 0.0);
  YawRateFactor across(0, 1, anchor, 0.1, 1e-4, 1.0);
  across.evaluate({&c, &d}, error, nullptr);
  EXPECT_NEAR(error(0), 0.0, 1e-12);
}

TEST(OdometryFactors, FilterYawRateAddsThePreviousVelocityUncertaintyOnTheCourse) {
  const Vec3 anchor = geodeticToEcef({0.39, 1.99, 20.0});
  const Mat3 r_gl = enuToEcefRotation(anchor);
  const Vec3 previous = r_gl * Vec3(10, 0, 0);  // east at 10 m/s: the course moves with the north velocity
  const Mat3 covariance = r_gl * Vec3(0.0, 4.0, 9.0).asDiagonal() * r_gl.transpose();  // 2 m/s north sigma
  const YawRateFactor f(1, previous, covariance, anchor, 0.0, 1e-4, 1.0);
  // d course / d v_north = 1 / 10 rad per m/s: variance 1e-4 + (2 / 10)^2.
  EXPECT_NEAR(f.sqrtInformation()(0, 0), 1.0 / std::sqrt(1e-4 + 0.04), 1e-9);
  const YawRateFactor certain(1, previous, Mat3::Zero(), anchor, 0.0, 1e-4, 1.0);
  EXPECT_NEAR(certain.sqrtInformation()(0, 0), 100.0, 1e-9);
}

TEST(OdometryFactors, SpeedErrorIsTheNormOfTheVelocityAndIgnoresReversing) {
  VecX x = VecX::Zero(StateLayout::kLooseDim);
  x.segment<3>(StateLayout::kVelocity) = Vec3(3, 4, 0);
  VecX error;
  std::vector<MatX> jacobians;
  OdometrySpeedFactor(0, -5.0, 0.01).evaluate({&x}, error, &jacobians);
  EXPECT_NEAR(error(0), 0.0, 1e-12);
  OdometrySpeedFactor(0, 4.0, 0.01).evaluate({&x}, error, nullptr);
  EXPECT_NEAR(error(0), 1.0, 1e-12);
  // At standstill the norm has no direction: a zero Jacobian, not a division by zero.
  x.segment<3>(StateLayout::kVelocity).setZero();
  OdometrySpeedFactor(0, 4.0, 0.01).evaluate({&x}, error, &jacobians);
  EXPECT_TRUE(jacobians[0].allFinite());
  EXPECT_EQ(jacobians[0].norm(), 0.0);
}

TEST(FactorJacobians, PriorAndMarginalPriorMatchNumerical) {
  std::mt19937_64 rng(4);
  const VecX a = randomState(Coupling::Loose, rng), b = randomState(Coupling::Loose, rng);
  PriorFactor p(0, b, MatX::Identity(9, 9) * 2.0);
  expectJacobiansMatch(p, {&a}, 1e-6);
  MatX m = MatX::Random(18, 18);
  const MatX h = m.transpose() * m + MatX::Identity(18, 18);
  MarginalPriorFactor mp({0, 1}, {b, a}, h, VecX::Random(18));
  expectJacobiansMatch(mp, {&a, &b}, 1e-5);
}

TEST(MarginalPrior, CostEqualsQuadraticModelUpToConstant) {
  // cost(x) - cost(x0) = g^T dx + dx^T H dx / 2 for the information H and gradient g it was made from.
  MatX m = MatX::Random(9, 9);
  const MatX h = m.transpose() * m + MatX::Identity(9, 9);
  const VecX g = VecX::Random(9), x0 = VecX::Random(9), x = x0 + VecX::Random(9);
  MarginalPriorFactor f({0}, {x0}, h, g);
  const VecX dx = x - x0;
  EXPECT_NEAR(f.cost({&x}) - f.cost({&x0}), g.dot(dx) + 0.5 * dx.dot(h * dx), 1e-9);
  EXPECT_EQ(f.regularization(), 0.0);
}

TEST(ProcessModel, ImuAtRestKeepsVelocityZero) {
  // An accelerometer at rest measures the reaction to gravity; with gravity added back, a state at
  // rest stays at rest.
  const Vec3 p = geodeticToEcef({0.39, 1.99, 0.0});
  const Vec3 g = normalGravityEcef(p);
  const Vec3 f_enu = -(enuToEcefRotation(p).transpose() * g);
  ImuIncrement inc;
  inc.valid = true;
  inc.dt = 1.0;
  inc.vel_force = f_enu;
  inc.vel_rotation = Mat3::Identity();
  inc.pos_force = f_enu * 0.5;
  inc.pos_rotation = Mat3::Identity() * 0.5;
  const ProcessModel m = makeProcessModel(Coupling::Loose, inc, p, ProcessNoise{});
  VecX x = VecX::Zero(9);
  x.head<3>() = p;
  const VecX next = m.F * x + m.u;
  EXPECT_LT((next.head<3>() - p).norm(), 1e-9);
  EXPECT_LT(next.segment<3>(3).norm(), 1e-12);
}

}  // namespace
}  // namespace canyon

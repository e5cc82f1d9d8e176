// SO(3) utilities and the state manifold: Exp and Log invert each other (near 0 and near pi too),
// the right Jacobian and its inverse are the first-order maps they claim, and a retraction on a
// rotation block moves only that block on the manifold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/core/state_manifold.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

using ins::expMap;
using ins::logMap;

Vec3 randomVector(std::mt19937_64& rng, double size) {
  std::uniform_real_distribution<double> u(-1, 1);
  return Vec3(u(rng), u(rng), u(rng)).normalized() * size;
}

TEST(So3, ExpIsARotationAndLogInvertsIt) {
  std::mt19937_64 rng(3);
  for (double angle : {0.0, 1e-9, 1e-6, 1e-3, 0.5, 2.0, 3.0, M_PI - 1e-4, M_PI - 1e-8}) {
    for (int k = 0; k < 20; ++k) {
      const Vec3 phi = randomVector(rng, angle);
      const Mat3 r = expMap(phi);
      EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-14);
      EXPECT_NEAR(r.determinant(), 1, 1e-14);
      EXPECT_LT((logMap(r) - phi).norm(), angle > 3 ? 1e-7 : 1e-12) << "angle " << angle;
    }
  }
}

TEST(So3, ExpAgreesWithEigenAngleAxis) {
  std::mt19937_64 rng(4);
  for (int k = 0; k < 50; ++k) {
    const Vec3 phi = randomVector(rng, std::fmod(0.1 * k, 3.1));
    const double angle = phi.norm();
    const Mat3 expected = angle > 0 ? Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix() : Mat3::Identity();
    EXPECT_LT((expMap(phi) - expected).norm(), 1e-14);
  }
}

TEST(So3, RightJacobianIsTheFirstOrderMapOfExp) {
  std::mt19937_64 rng(5);
  for (double angle : {0.0, 1e-7, 0.3, 1.5, 2.8}) {
    const Vec3 phi = randomVector(rng, angle);
    const Vec3 d = randomVector(rng, 1e-6);
    // Exp(phi + d) = Exp(phi) Exp(Jr(phi) d) + O(d^2)
    const Mat3 lhs = expMap(phi + d), rhs = expMap(phi) * expMap(ins::rightJacobian(phi) * d);
    EXPECT_LT((lhs - rhs).norm(), 1e-11) << "angle " << angle;
    // Log(Exp(phi) Exp(d)) = phi + Jr^-1(phi) d + O(d^2)
    EXPECT_LT((logMap(expMap(phi) * expMap(d)) - phi - ins::rightJacobianInverse(phi) * d).norm(), 1e-11);
    EXPECT_LT((ins::rightJacobian(phi) * ins::rightJacobianInverse(phi) - Mat3::Identity()).norm(), 1e-12);
  }
}

TEST(So3, RetractionStaysOnTheGroupOverLongChains) {
  std::mt19937_64 rng(6);
  Mat3 r = Mat3::Identity();
  for (int k = 0; k < 100000; ++k) r = ins::retract(r, randomVector(rng, 0.01));
  EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1, 1e-14);
}

TEST(StateManifold, EuclideanRetractionIsAddition) {
  const VecX x = VecX::LinSpaced(15, 1, 15), dx = VecX::Constant(15, 0.25);
  VecX y = x;
  StateManifold().retract(y, dx);
  EXPECT_EQ(y, x + dx);
  EXPECT_EQ(StateManifold().localCoordinates(x, y), dx);
}

TEST(StateManifold, ARotationBlockMovesOnTheManifoldAndTheRestAdds) {
  const StateManifold m = StateManifold::withRotationsAt({9});
  VecX x = VecX::Zero(15), dx = VecX::Zero(15);
  x.segment<3>(9) = Vec3(0.3, -1.2, 2.0);
  x.head<3>() = Vec3(1, 2, 3);
  dx.segment<3>(9) = Vec3(0.01, 0.02, -0.03);
  dx.head<3>() = Vec3(0.5, 0.5, 0.5);
  VecX y = x;
  m.retract(y, dx);
  EXPECT_LT((expMap(y.segment<3>(9)) - expMap(x.segment<3>(9)) * expMap(dx.segment<3>(9))).norm(), 1e-14);
  EXPECT_EQ(y.head<3>(), Vec3(1.5, 2.5, 3.5));
  EXPECT_LT((m.localCoordinates(x, y) - dx).norm(), 1e-13);
  // Not the Euclidean sum on the rotation block (the guard that the manifold is used at all).
  EXPECT_GT((y.segment<3>(9) - x.segment<3>(9) - dx.segment<3>(9)).norm(), 1e-3);
}

TEST(StateManifold, RotationBlocksThatDoNotFitAreRefused) {
  EXPECT_THROW(StateManifold::withRotationsAt({0, 2}), std::invalid_argument);
  EXPECT_THROW(StateManifold::withRotationsAt({-1}), std::invalid_argument);
  VecX x = VecX::Zero(9);
  EXPECT_THROW(StateManifold::withRotationsAt({9}).retract(x, VecX::Zero(9)), std::invalid_argument);
  EXPECT_THROW(StateManifold().retract(x, VecX::Zero(8)), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

// Factor::linearize, which every estimator shares: whitening by the square-root information W
// (upper triangular, W^T W = Sigma^-1) and the robust weight w, r = sqrt(w) W e and
// J = sqrt(w) W de/dx, against values derived by hand for a linear factor e = A x - b with a
// correlated covariance (so that W, W^T and Sigma^-1/2 all differ).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "solver/core/factor.h"

namespace canyon {
namespace {

// e = A x - b over one 3-dimensional state.
class LinearFactor : public Factor {
 public:
  LinearFactor(MatX a, VecX b, MatX sqrt_information)
      : Factor({1}, std::move(sqrt_information)), a_(std::move(a)), b_(std::move(b)) {}
  std::string_view type() const override { return "linear"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override {
    error = a_ * *states[0] - b_;
    if (jacobians) *jacobians = {a_};
  }

 private:
  MatX a_;
  VecX b_;
};

// Sigma = [[4, 2], [2, 3]]: Sigma^-1 = [[3/8, -1/4], [-1/4, 1/2]], so W = [[sqrt(3/8), -1/sqrt(6)],
// [0, 1/sqrt(3)]]. At x = (1, 1, 1): e = (2, 1), W e = (sqrt(2/3), sqrt(1/3)), |W e| = 1.
struct Example {
  MatX covariance = (MatX(2, 2) << 4, 2, 2, 3).finished();
  MatX a = (MatX(2, 3) << 1, 2, 0, 0, 1, -1).finished();
  VecX b = (VecX(2) << 1, -1).finished();
  VecX x = VecX::Ones(3);
  MatX w = (MatX(2, 2) << std::sqrt(3.0 / 8), -1 / std::sqrt(6.0), 0, 1 / std::sqrt(3.0)).finished();
};

TEST(FactorWhitening, SquareRootInformationOfACorrelatedCovariance) {
  const Example ex;
  EXPECT_TRUE(sqrtInformationFromCovariance(ex.covariance).isApprox(ex.w, 1e-14)) << sqrtInformationFromCovariance(ex.covariance);
  EXPECT_TRUE(sqrtInformationFromSigmas((VecX(2) << 2, 0.5).finished()).isApprox((MatX(2, 2) << 0.5, 0, 0, 2).finished()));
}

TEST(FactorWhitening, WithoutALossTheResidualAndJacobianAreWhitened) {
  const Example ex;
  const LinearFactor f(ex.a, ex.b, sqrtInformationFromCovariance(ex.covariance));
  const Linearization l = f.linearize({&ex.x});
  EXPECT_DOUBLE_EQ(l.weight, 1.0);
  EXPECT_NEAR(l.whitened_norm, 1.0, 1e-15);
  ASSERT_EQ(l.residual.size(), 2);
  EXPECT_NEAR(l.residual(0), std::sqrt(2.0 / 3), 1e-15);
  EXPECT_NEAR(l.residual(1), std::sqrt(1.0 / 3), 1e-15);
  // W A = [[sqrt(3/8), 2 sqrt(3/8) - 1/sqrt(6), 1/sqrt(6)], [0, 1/sqrt(3), -1/sqrt(3)]].
  const MatX want = (MatX(2, 3) << std::sqrt(3.0 / 8), std::sqrt(2.0 / 3), 1 / std::sqrt(6.0),  //
                     0, 1 / std::sqrt(3.0), -1 / std::sqrt(3.0)).finished();
  ASSERT_EQ(l.jacobians.size(), 1u);
  EXPECT_TRUE(l.jacobians[0].isApprox(want, 1e-14)) << l.jacobians[0];
  // The normal equations are the Mahalanobis ones, whatever square root is used.
  EXPECT_TRUE((l.jacobians[0].transpose() * l.jacobians[0]).isApprox(ex.a.transpose() * ex.covariance.inverse() * ex.a, 1e-14));
  EXPECT_DOUBLE_EQ(f.cost({&ex.x}), 0.5);
}

TEST(FactorWhitening, TheRobustWeightScalesResidualAndJacobianBySquareRoot) {
  const Example ex;
  LinearFactor f(ex.a, ex.b, sqrtInformationFromCovariance(ex.covariance));
  RobustLoss huber;
  huber.kind = LossKind::Huber;
  huber.scale = 0.5;  // |W e| = 1 is beyond it: w = 0.5 / 1
  f.setLoss(huber);
  const Linearization l = f.linearize({&ex.x});
  EXPECT_NEAR(l.weight, 0.5, 1e-15);
  EXPECT_NEAR(l.whitened_norm, 1.0, 1e-15) << "the norm is taken before weighting";
  EXPECT_NEAR(l.residual(0), std::sqrt(0.5) * std::sqrt(2.0 / 3), 1e-15);
  EXPECT_NEAR(l.residual(1), std::sqrt(0.5) * std::sqrt(1.0 / 3), 1e-15);
  const MatX unweighted = sqrtInformationFromCovariance(ex.covariance) * ex.a;
  EXPECT_TRUE(l.jacobians[0].isApprox(std::sqrt(0.5) * unweighted, 1e-14)) << l.jacobians[0];
  EXPECT_DOUBLE_EQ(f.cost({&ex.x}), 0.5 * (1 - 0.5 / 2));  // k (s - k/2) = 0.375
  // With the scale beyond |W e| the weight is 1 again.
  huber.scale = 2.0;
  f.setLoss(huber);
  EXPECT_DOUBLE_EQ(f.linearize({&ex.x}).weight, 1.0);
}

}  // namespace
}  // namespace canyon

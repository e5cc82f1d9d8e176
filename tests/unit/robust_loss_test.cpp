// The robust losses every estimator shares, against values derived by hand: Huber's weight is 1
// up to the scale k and k/s beyond, Cauchy's 1/(1 + (s/c)^2); each weight is the IRLS weight of
// its cost, w(s) = cost'(s) / s, and Huber's cost is continuous at k.
#include "solver/core/robust_loss.h"

#include <gtest/gtest.h>

#include <cmath>

namespace canyon {
namespace {

RobustLoss loss(LossKind kind, double scale) {
  RobustLoss l;
  l.kind = kind;
  l.scale = scale;
  return l;
}

TEST(RobustLoss, NoLossWeighsEveryResidualOneAndCostsHalfItsSquare) {
  const RobustLoss none;
  for (double s : {0.0, 0.5, 3.0, 100.0}) {
    EXPECT_EQ(none.weight(s), 1.0) << s;
    EXPECT_DOUBLE_EQ(none.cost(s), 0.5 * s * s) << s;
  }
}

TEST(RobustLoss, HuberIsQuadraticUpToItsScaleAndLinearBeyond) {
  const RobustLoss huber = loss(LossKind::Huber, 1.345);
  EXPECT_EQ(huber.weight(0.0), 1.0);
  EXPECT_EQ(huber.weight(1.0), 1.0);
  EXPECT_EQ(huber.weight(1.345), 1.0);
  EXPECT_DOUBLE_EQ(huber.weight(2.69), 0.5);
  EXPECT_DOUBLE_EQ(huber.weight(13.45), 0.1);
  EXPECT_DOUBLE_EQ(huber.cost(1.0), 0.5);
  EXPECT_DOUBLE_EQ(huber.cost(2.69), 1.345 * (2.69 - 0.6725));  // k (s - k/2) = 2.7135375
  EXPECT_DOUBLE_EQ(huber.cost(1.345), 0.5 * 1.345 * 1.345);     // both branches meet at k
  EXPECT_NEAR(huber.cost(1.345 + 1e-9), huber.cost(1.345), 2e-9);
}

TEST(RobustLoss, CauchyHalvesTheWeightAtItsScale) {
  const RobustLoss cauchy = loss(LossKind::Cauchy, 2.0);
  EXPECT_EQ(cauchy.weight(0.0), 1.0);
  EXPECT_DOUBLE_EQ(cauchy.weight(2.0), 0.5);
  EXPECT_DOUBLE_EQ(cauchy.weight(6.0), 0.1);
  EXPECT_DOUBLE_EQ(cauchy.cost(2.0), 2.0 * std::log(2.0));  // c^2/2 ln(1 + 1)
  EXPECT_DOUBLE_EQ(cauchy.cost(6.0), 2.0 * std::log(10.0));
}

TEST(RobustLoss, EachWeightIsTheIrlsWeightOfItsCost) {
  for (const RobustLoss& l : {loss(LossKind::Huber, 1.345), loss(LossKind::Cauchy, 2.0), loss(LossKind::None, 1.0)})
    for (double s : {0.3, 1.0, 1.9, 2.7, 5.0, 40.0}) {
      const double h = 1e-6 * s;
      const double derivative = (l.cost(s + h) - l.cost(s - h)) / (2 * h);
      EXPECT_NEAR(l.weight(s), derivative / s, 1e-6) << lossName(l.kind) << " at s = " << s;
    }
}

}  // namespace
}  // namespace canyon

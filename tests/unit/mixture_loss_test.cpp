// The max-mixture loss against values derived by hand: it takes the most likely component at the
// signed whitened error, subtracts that component's mean and weighs by 1/sigma^2; its cost is the
// mixture's negative log-likelihood, 0 at its best and continuous where the component changes;
// and a factor with it linearises to sqrt(w) (W e - mean).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "solver/core/robust_loss.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/prior_factor.h"

namespace canyon {
namespace {

// A LOS core N(0, 1) holding 70 % and a delay component N(-8, 4^2) (W e = -residual: a delay
// makes the predicted range short of the measured one).
RobustLoss twoComponents() {
  RobustLoss l;
  l.kind = LossKind::Mixture;
  l.mixture = std::make_shared<const std::vector<GaussianComponent>>(
      std::vector<GaussianComponent>{{0.7, 0.0, 1.0}, {0.3, -8.0, 4.0}});
  return l;
}

// 0.5 z^2 - log(w / sigma) of one component.
double componentCost(double e, double w, double mean, double sigma) {
  const double z = (e - mean) / sigma;
  return 0.5 * z * z - std::log(w / sigma);
}

TEST(MixtureLoss, TakesTheMostLikelyComponentItsMeanAndItsWeight) {
  const RobustLoss l = twoComponents();
  const RobustWeighting core = l.weighting(0.5);
  EXPECT_EQ(core.offset, 0.0);
  EXPECT_EQ(core.weight, 1.0);
  const RobustWeighting delayed = l.weighting(-9.0);
  EXPECT_EQ(delayed.offset, -8.0);
  EXPECT_DOUBLE_EQ(delayed.weight, 1.0 / 16);
  // Asymmetric: 3 sigma long is taken for a delay, 3 sigma short stays with the core.
  EXPECT_EQ(l.weighting(-3.0).offset, -8.0);
  EXPECT_EQ(l.weighting(3.0).offset, 0.0);
}

TEST(MixtureLoss, CostIsTheNegativeLogLikelihoodOfTheBestComponentZeroAtItsBest) {
  const RobustLoss l = twoComponents();
  const double floor = std::log(0.7 / 1.0);  // the best log(w / sigma)
  EXPECT_DOUBLE_EQ(l.cost(0.0), 0.0);
  for (double e : {-20.0, -9.0, -3.0, 0.4, 6.0}) {
    const double best = std::min(componentCost(e, 0.7, 0, 1), componentCost(e, 0.3, -8, 4));
    EXPECT_NEAR(l.cost(e), best + floor, 1e-12) << e;
    EXPECT_GE(l.cost(e), 0.0) << e;
  }
  // Continuous where the selected component changes: find the switch and look at both sides.
  double lo = -8.0, hi = 0.0;
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    (l.weighting(mid).offset == 0.0 ? hi : lo) = mid;
  }
  EXPECT_NEAR(l.cost(lo), l.cost(hi), 1e-8);
}

TEST(MixtureLoss, WidenedMultipliesEverySigma) {
  const RobustLoss wide = twoComponents().widened(4.0);
  ASSERT_EQ(wide.mixture->size(), 2u);
  EXPECT_EQ((*wide.mixture)[0].sigma, 4.0);
  EXPECT_EQ((*wide.mixture)[1].sigma, 16.0);
  EXPECT_EQ((*wide.mixture)[1].mean, -8.0);
  EXPECT_EQ((*twoComponents().mixture)[0].sigma, 1.0) << "the original is untouched";
}

TEST(MixtureLoss, AScalarFactorLinearisesToTheSelectedComponent) {
  // A prior on one number: e = x - 10, sigma 2, so W e = (x - 10) / 2.
  PriorFactor f(1, VecX::Constant(1, 10.0), sqrtInformationFromSigmas(VecX::Constant(1, 2.0)));
  f.setLoss(twoComponents());
  const VecX x = VecX::Constant(1, -8.0);  // W e = -9: the delay component
  const Linearization lin = f.linearize({&x});
  EXPECT_EQ(lin.offset, -8.0);
  EXPECT_DOUBLE_EQ(lin.weight, 1.0 / 16);
  EXPECT_NEAR(lin.residual(0), 0.25 * (-9.0 + 8.0), 1e-12);
  EXPECT_NEAR(lin.jacobians[0](0, 0), 0.25 * 0.5, 1e-12);
  EXPECT_NEAR(f.cost({&x}), twoComponents().cost(-9.0), 1e-12);
  // The same weighting given from outside reproduces it.
  const Linearization with = f.linearizeWith({&x}, f.robustWeighting({&x}));
  EXPECT_EQ(with.residual(0), lin.residual(0));
}

TEST(MixtureLoss, IsRefusedWithoutComponentsOrOnAVectorFactor) {
  PriorFactor scalar(1, VecX::Zero(1), MatX::Identity(1, 1));
  RobustLoss empty;
  empty.kind = LossKind::Mixture;
  EXPECT_THROW(scalar.setLoss(empty), std::invalid_argument);
  PositionFixFactor fix(1, Vec3::Zero(), Mat3::Identity());
  try {
    fix.setLoss(twoComponents());
    FAIL() << "a mixture on a 3-row factor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scalar residual"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace canyon

#include "solver/gnss/weighting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;
const ElevationCn0Weighting kTable1;  // T = 45, F = 10, A = 30, a = 32, sigma0 = 1

TEST(Weighting, UnitFactorAtZenithWithStrongSignal) {
  EXPECT_DOUBLE_EQ(elevationCn0Factor(M_PI / 2, 45.0, kTable1), 1.0);
  EXPECT_DOUBLE_EQ(elevationCn0Factor(M_PI / 2, 52.0, kTable1), 1.0);
  EXPECT_DOUBLE_EQ(pseudorangeVariance(M_PI / 2, 50.0, kTable1), 1.0);
}

TEST(Weighting, StrongSignalFollowsInverseSineSquared) {
  for (double el : {10.0, 30.0, 60.0}) {
    const double s = std::sin(el * kDeg);
    EXPECT_NEAR(elevationCn0Factor(el * kDeg, 48.0, kTable1), 1.0 / (s * s), 1e-12) << el;
  }
}

TEST(Weighting, FactorAtCn0EqualToFIsAOverSineSquared) {
  // At S = F the bracket of (17) is 10^(-(F-T)/a) * (A / 10^(-(F-T)/a) - 1 + 1) = A.
  for (double el : {15.0, 40.0, 90.0}) {
    const double s = std::sin(el * kDeg);
    EXPECT_NEAR(elevationCn0Factor(el * kDeg, kTable1.F, kTable1), kTable1.A / (s * s), 1e-9) << el;
  }
}

TEST(Weighting, ContinuousAtTheThreshold) {
  EXPECT_NEAR(elevationCn0Factor(0.7, 45.0 - 1e-9, kTable1), elevationCn0Factor(0.7, 45.0, kTable1), 1e-8);
}

TEST(Weighting, VarianceGrowsAsElevationFalls) {
  for (double cn0 : {0.0, 20.0, 35.0, 50.0}) {
    double previous = 0;
    for (double el = 90; el >= 5; el -= 5) {
      const double v = pseudorangeVariance(el * kDeg, cn0, kTable1);
      EXPECT_GT(v, previous) << "el " << el << " cn0 " << cn0;
      previous = v;
    }
  }
}

TEST(Weighting, VarianceGrowsAsCn0FallsBelowThreshold) {
  for (double el : {20.0, 70.0}) {
    double previous = pseudorangeVariance(el * kDeg, kTable1.threshold_T, kTable1);
    for (double cn0 = kTable1.threshold_T - 1; cn0 >= 1; cn0 -= 1) {
      const double v = pseudorangeVariance(el * kDeg, cn0, kTable1);
      EXPECT_GT(v, previous) << "el " << el << " cn0 " << cn0;
      previous = v;
    }
  }
}

TEST(Weighting, Sigma0ScalesTheVarianceQuadratically) {
  ElevationCn0Weighting w;
  w.sigma0 = 3.0;
  EXPECT_NEAR(pseudorangeVariance(0.5, 30.0, w), 9.0 * pseudorangeVariance(0.5, 30.0, kTable1), 1e-9);
}

TEST(Weighting, LowElevationsAreClampedToTheMinimum) {
  EXPECT_DOUBLE_EQ(elevationCn0Factor(1 * kDeg, 50, kTable1), elevationCn0Factor(5 * kDeg, 50, kTable1));
  EXPECT_DOUBLE_EQ(elevationCn0Factor(-3 * kDeg, 50, kTable1), elevationCn0Factor(5 * kDeg, 50, kTable1));
  EXPECT_TRUE(std::isfinite(elevationCn0Factor(0.0, 20, kTable1)));
}

TEST(Weighting, UnknownCn0LeavesTheElevationTerm) {
  const double s = std::sin(25 * kDeg);
  EXPECT_NEAR(elevationCn0Factor(25 * kDeg, 0.0, kTable1), 1.0 / (s * s), 1e-12);
}

TEST(Weighting, DisabledWeightingGivesSigma0Squared) {
  ElevationCn0Weighting w;
  w.enabled = false;
  w.sigma0 = 2.0;
  EXPECT_DOUBLE_EQ(pseudorangeVariance(10 * kDeg, 15.0, w), 4.0);
}

TEST(Weighting, BadInputsAndParametersAreRejectedWithAReason) {
  EXPECT_FALSE(weightingProblem(kTable1));
  EXPECT_THROW(pseudorangeVariance(std::nan(""), 40, kTable1), std::invalid_argument);
  EXPECT_THROW(pseudorangeVariance(0.5, -3, kTable1), std::invalid_argument);
  EXPECT_THROW(pseudorangeVariance(0.5, std::numeric_limits<double>::infinity(), kTable1), std::invalid_argument);

  ElevationCn0Weighting bad;
  bad.sigma0 = 0;
  ASSERT_TRUE(weightingProblem(bad));
  EXPECT_NE(weightingProblem(bad)->find("sigma0"), std::string::npos);
  bad = kTable1;
  bad.F = 50;  // above T
  EXPECT_TRUE(weightingProblem(bad));
  bad = kTable1;
  bad.A = 5;  // below 10^(35/32) = 12.4: weak signals would gain weight
  ASSERT_TRUE(weightingProblem(bad));
  EXPECT_THROW(pseudorangeVariance(0.5, 20, bad), std::invalid_argument);
  bad = kTable1;
  bad.min_elevation = 0;
  EXPECT_TRUE(weightingProblem(bad));
}

}  // namespace
}  // namespace canyon

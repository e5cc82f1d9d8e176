// What must hold for the EM fit of a one-dimensional Gaussian mixture (Figs. 10-12) and for the
// histogram it is drawn over.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "solver/core/gaussian_mixture.h"
#include "solver/evaluation/histogram.h"

namespace canyon {
namespace {

// The simulator's kind of error: LOS noise, a small multipath bias, a far NLOS tail.
const std::vector<GaussianComponent> kTruth = {{0.45, 0.0, 1.5}, {0.25, 6.0, 3.0}, {0.30, 38.0, 10.0}};

std::vector<double> sample(const std::vector<GaussianComponent>& mixture, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> weights;
  for (const auto& c : mixture) weights.push_back(c.weight);
  std::discrete_distribution<int> pick(weights.begin(), weights.end());
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    const GaussianComponent& c = mixture[pick(rng)];
    out.push_back(std::normal_distribution<double>(c.mean, c.sigma)(rng));
  }
  return out;
}

void expectNoNan(const GaussianMixtureFit& fit) {
  EXPECT_FALSE(std::isnan(fit.mean_log_likelihood));
  for (const auto& c : fit.components) {
    EXPECT_TRUE(std::isfinite(c.weight) && std::isfinite(c.mean) && std::isfinite(c.sigma));
    EXPECT_GT(c.sigma, 0);
  }
}

TEST(GaussianMixture, RecoversAKnownThreeComponentMixtureFromALargeSeededSample) {
  constexpr int kSamples = 40000;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const GaussianMixtureFit fit = fitGaussianMixture(sample(kTruth, kSamples, seed));
    ASSERT_EQ(fit.components.size(), 3u);
    EXPECT_TRUE(fit.converged) << fit.note;
    for (std::size_t j = 0; j < 3; ++j) {
      const GaussianComponent& want = kTruth[j];
      const GaussianComponent& got = fit.components[j];
      // Tolerance: 6 standard errors of the maximum-likelihood estimate, sigma / sqrt(n_j) for a
      // mean and sigma / sqrt(2 n_j) for a sigma with n_j = N w_j samples, doubled because the
      // LOS and multipath components overlap (their means are 1.8 combined sigmas apart), which
      // inflates the estimator's variance. Weights: 6 x 2 x sqrt(w (1 - w) / N).
      const double nj = kSamples * want.weight;
      EXPECT_NEAR(got.mean, want.mean, 12 * want.sigma / std::sqrt(nj)) << "component " << j << " seed " << seed;
      EXPECT_NEAR(got.sigma, want.sigma, 12 * want.sigma / std::sqrt(2 * nj)) << "component " << j;
      EXPECT_NEAR(got.weight, want.weight, 12 * std::sqrt(want.weight * (1 - want.weight) / kSamples))
          << "component " << j;
    }
  }
}

TEST(GaussianMixture, ComponentsAreSortedByMeanAndWeightsSumToOne) {
  const GaussianMixtureFit fit = fitGaussianMixture(sample(kTruth, 3000, 7));
  ASSERT_EQ(fit.components.size(), 3u);
  double sum = 0;
  for (std::size_t j = 0; j < 3; ++j) {
    sum += fit.components[j].weight;
    if (j > 0) {
      EXPECT_LT(fit.components[j - 1].mean, fit.components[j].mean);
    }
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(GaussianMixture, TheSameSampleGivesTheSameFitBitForBit) {
  const std::vector<double> x = sample(kTruth, 2000, 11);
  const GaussianMixtureFit a = fitGaussianMixture(x), b = fitGaussianMixture(x);
  ASSERT_EQ(a.components.size(), b.components.size());
  EXPECT_EQ(a.iterations, b.iterations);
  for (std::size_t j = 0; j < a.components.size(); ++j) {
    EXPECT_EQ(a.components[j].mean, b.components[j].mean);
    EXPECT_EQ(a.components[j].sigma, b.components[j].sigma);
    EXPECT_EQ(a.components[j].weight, b.components[j].weight);
  }
}

TEST(GaussianMixture, StopsAtTheIterationCapAndSaysItDidNotConverge) {
  GaussianMixtureOptions o;
  o.max_iterations = 2;
  o.tolerance = 1e-15;
  const GaussianMixtureFit fit = fitGaussianMixture(sample(kTruth, 2000, 5), o);
  EXPECT_EQ(fit.iterations, 2);
  EXPECT_FALSE(fit.converged);
  EXPECT_NE(fit.note.find("not converged"), std::string::npos);
  expectNoNan(fit);
}

TEST(GaussianMixture, MoreIterationsNeverLowerTheLikelihood) {
  const std::vector<double> x = sample(kTruth, 3000, 9);
  double previous = -INFINITY;
  for (int cap : {1, 2, 5, 20, 100}) {
    GaussianMixtureOptions o;
    o.max_iterations = cap;
    const double ll = fitGaussianMixture(x, o).mean_log_likelihood;
    EXPECT_GE(ll, previous - 1e-12) << cap << " iterations";
    previous = ll;
  }
}

TEST(GaussianMixture, AllEqualValuesGiveOneFiniteComponentAtThatValue) {
  const GaussianMixtureFit fit = fitGaussianMixture(std::vector<double>(50, 4.25));
  expectNoNan(fit);
  ASSERT_EQ(fit.components.size(), 1u);
  EXPECT_EQ(fit.components[0].mean, 4.25);
  EXPECT_EQ(fit.components[0].weight, 1.0);
  EXPECT_EQ(fit.components[0].sigma, GaussianMixtureOptions{}.min_sigma);
  EXPECT_FALSE(fit.note.empty());
}

TEST(GaussianMixture, FewerPointsThanComponentsGiveOneComponentPerPoint) {
  const GaussianMixtureFit fit = fitGaussianMixture({12.0, -3.0});
  expectNoNan(fit);
  ASSERT_EQ(fit.components.size(), 2u);
  EXPECT_EQ(fit.components[0].mean, -3.0);
  EXPECT_EQ(fit.components[1].mean, 12.0);
  EXPECT_DOUBLE_EQ(fit.components[0].weight, 0.5);
}

TEST(GaussianMixture, TwoClustersOfIdenticalValuesStayFinite) {
  std::vector<double> x(30, 1.0);
  x.insert(x.end(), 10, 50.0);
  x.push_back(20.0);
  x.push_back(20.5);
  const GaussianMixtureFit fit = fitGaussianMixture(x);
  expectNoNan(fit);
  EXPECT_EQ(fit.components.size(), 3u);
}

TEST(GaussianMixture, NoSamplesGiveNoComponents) {
  const GaussianMixtureFit fit = fitGaussianMixture({});
  EXPECT_TRUE(fit.components.empty());
  EXPECT_EQ(fit.samples, 0);
  expectNoNan(fit);
}

TEST(GaussianMixture, RejectsNonFiniteSamplesAndBadOptions) {
  EXPECT_THROW(fitGaussianMixture({1.0, NAN, 2.0}), std::invalid_argument);
  EXPECT_THROW(fitGaussianMixture({1.0, INFINITY}), std::invalid_argument);
  GaussianMixtureOptions o;
  o.components = 0;
  EXPECT_THROW(fitGaussianMixture({1.0, 2.0}, o), std::invalid_argument);
  o = {};
  o.min_sigma = 0;
  EXPECT_THROW(fitGaussianMixture({1.0, 2.0}, o), std::invalid_argument);
}

TEST(GaussianMixture, DensityIntegratesToOne) {
  double integral = 0;
  const double dx = 0.01;
  for (double x = -60; x < 150; x += dx) integral += mixtureDensity(kTruth, x) * dx;
  EXPECT_NEAR(integral, 1.0, 1e-6);
}

TEST(Histogram, CountsEveryValueOnceWithTheMaximumInTheLastBin) {
  const Histogram h = makeHistogram({0.0, 1.0, 2.5, 9.99, 10.0}, 10);
  ASSERT_EQ(h.counts.size(), 10u);
  EXPECT_EQ(h.total(), 5);
  EXPECT_EQ(h.counts[0], 1);
  EXPECT_EQ(h.counts[1], 1);
  EXPECT_EQ(h.counts[2], 1);
  EXPECT_EQ(h.counts[9], 2);
  EXPECT_DOUBLE_EQ(h.binUpper(9), 10.0);
}

TEST(Histogram, AllEqualValuesGiveOneBinAroundThem) {
  const Histogram h = makeHistogram({3.0, 3.0, 3.0}, 20);
  ASSERT_EQ(h.counts.size(), 1u);
  EXPECT_EQ(h.counts[0], 3);
  EXPECT_LT(h.binLower(0), 3.0);
  EXPECT_GT(h.binUpper(0), 3.0);
}

TEST(Histogram, MixtureCurveMatchesTheCountsOfALargeSample) {
  const std::vector<double> x = sample(kTruth, 50000, 3);
  const Histogram h = makeHistogram(x, 60);
  // The curve is in counts per bin: its mean over a bin (trapezoids between the curve points) is
  // the bin's expected count, which every bin's count must match within sampling noise.
  const auto curve = mixtureCurve(kTruth, h, 6001);
  ASSERT_EQ(curve.size(), 6001u);
  EXPECT_DOUBLE_EQ(curve.front().x, h.lower);
  EXPECT_DOUBLE_EQ(curve.back().x, h.binUpper(59));
  std::vector<double> expected(h.counts.size(), 0.0);
  for (std::size_t i = 1; i < curve.size(); ++i) {
    const double mid = 0.5 * (curve[i].x + curve[i - 1].x);
    const int bin = std::min(static_cast<int>((mid - h.lower) / h.bin_width), 59);
    expected[bin] += 0.5 * (curve[i].count + curve[i - 1].count) * (curve[i].x - curve[i - 1].x) / h.bin_width;
  }
  double area = 0;
  for (std::size_t b = 0; b < expected.size(); ++b) {
    area += expected[b];
    // Poisson noise: 5 standard deviations, and one count for the emptiest bins.
    EXPECT_NEAR(h.counts[b], expected[b], 5 * std::sqrt(expected[b]) + 1) << "bin " << b << " from " << h.binLower(b);
  }
  EXPECT_NEAR(area, h.total(), 0.01 * h.total());
}

TEST(GaussianMixture, RefiningWithTheFirstMeanHeldKeepsItAndFitsTheRest) {
  // A core at 0 and a delay at 6: started off, with the core's mean held at 0, EM moves only the rest.
  const std::vector<GaussianComponent> truth = {{0.6, 0.0, 1.0}, {0.4, 6.0, 2.0}};
  const std::vector<double> x = sample(truth, 20000, 5);
  GaussianMixtureOptions o;
  const GaussianMixtureFit fit = refineGaussianMixture(x, {{0.5, 0.0, 3.0}, {0.5, 3.0, 3.0}}, o, true);
  ASSERT_EQ(fit.components.size(), 2u);
  EXPECT_TRUE(fit.converged) << fit.note;
  EXPECT_EQ(fit.components[0].mean, 0.0);
  EXPECT_NEAR(fit.components[0].sigma, 1.0, 0.05);
  EXPECT_NEAR(fit.components[1].mean, 6.0, 0.1);
  EXPECT_NEAR(fit.components[1].weight, 0.4, 0.02);
  // Not held, the same start lets the first mean go where the data put it (here it stays near 0,
  // so shift the data to see it move).
  std::vector<double> shifted = x;
  for (double& v : shifted) v += 2.0;
  EXPECT_EQ(refineGaussianMixture(shifted, {{0.5, 0.0, 3.0}, {0.5, 3.0, 3.0}}, o, true).components[0].mean, 0.0);
  EXPECT_NEAR(refineGaussianMixture(shifted, {{0.5, 0.0, 3.0}, {0.5, 3.0, 3.0}}, o, false).components[0].mean, 2.0, 0.1);
  EXPECT_THROW(refineGaussianMixture(x, {}, o, true), std::invalid_argument);
  EXPECT_THROW(refineGaussianMixture(x, {{0.0, 0.0, 1.0}}, o, true), std::invalid_argument);
}

TEST(GaussianMixture, BicPrefersOneComponentForOneGaussianAndTwoForTwo) {
  auto bestCount = [](const std::vector<double>& x) {
    GaussianMixtureOptions o;
    int best = 0;
    double best_bic = 1e300;
    for (int k = 1; k <= 3; ++k) {
      o.components = k;
      const double bic = bayesianInformationCriterion(fitGaussianMixture(x, o), false);
      if (bic < best_bic) { best_bic = bic; best = k; }
    }
    return best;
  };
  EXPECT_EQ(bestCount(sample({{1.0, 0.0, 1.0}}, 400, 7)), 1);
  EXPECT_EQ(bestCount(sample({{0.6, 0.0, 1.0}, {0.4, 8.0, 3.0}}, 400, 7)), 2);
  // Its value by hand: -2 n mean log L + (3k - 1) log n, one parameter fewer with a held mean.
  GaussianMixtureFit f;
  f.samples = 100;
  f.mean_log_likelihood = -1.5;
  f.components = {{0.5, 0, 1}, {0.5, 1, 1}};
  EXPECT_DOUBLE_EQ(bayesianInformationCriterion(f, false), 300 + 5 * std::log(100.0));
  EXPECT_DOUBLE_EQ(bayesianInformationCriterion(f, true), 300 + 4 * std::log(100.0));
}

}  // namespace
}  // namespace canyon

// The adaptive window on the bundled urban-canyon scenario (NLOS on): FGO-TC with the window
// chosen online within [5 s, 30 s] against every fixed window the policy can choose (5, 10, ...,
// 30 s), under the paper's Gaussian weights and under the self-tuning mixture. The adaptive run
// must be no worse than the best of those fixed windows (an oracle, chosen after the fact) by more
// than the stated margin, nor worse than its longest window (what a fixed choice of the bound
// would give) by more than 1 %, in real time and smoothed (docs/results.md, "Adaptive window");
// and its window must have moved within its bounds, or the comparison would not test it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/evaluation/comparison.h"
#include "solver/evaluation/offline_run.h"
#include "solver/estimation/window_config.h"

namespace canyon {
namespace {

const std::string kConfig = CANYON_CONFIG_DIR;
// Relative: adaptive mean <= (1 + margin) x the best fixed window's mean. Measured: Gaussian 0 %
// (the real-time estimate does not depend on the window; smoothed 11.64 m as 20 and 30 s);
// mixture 15 % real-time (11.63 m against 10 s's 10.12 m), 19.5 % smoothed (8.09 m against 15 s's
// 6.77 m).
constexpr double kGaussianMargin = 0.02, kMixtureMargin = 0.25;

struct Means {
  double realtime = 0, smoothed = 0;
};

Means means(const OfflineRun& r) {
  const EstimatorRun& run = *r.find(EstimatorKind::FgoTc);
  return {evaluateRun(run, r.truth, EstimateKind::RealTime).stats.mean,
          evaluateRun(run, r.truth, EstimateKind::Smoothed).stats.mean};
}

void expectNoWorseThanTheBestFixedWindow(const EstimatorOptions& options, const char* model, double margin) {
  static const std::vector<LogRecord> records =
      simulate(loadScenario(kConfig + "/scenarios/urban_canyon.yaml")).records;
  const AdaptiveWindowOptions bounds = loadEstimatorConfig(kConfig + "/canyon.yaml").window.adaptive_window;
  OfflineRunOptions o;
  o.estimators = {EstimatorKind::FgoTc};
  Means best{1e9, 1e9}, longest_fixed;
  for (double w = bounds.max_s; w >= bounds.min_s; w -= bounds.step_s) {
    o.window = Window::ofSeconds(w);
    const Means m = means(runOffline(records, options, o));
    std::printf("%s fgo-tc %g s: real-time %.2f m, smoothed %.2f m\n", model, w, m.realtime, m.smoothed);
    if (w == bounds.max_s) longest_fixed = m;
    best.realtime = std::min(best.realtime, m.realtime);
    best.smoothed = std::min(best.smoothed, m.smoothed);
  }
  o.window.reset();
  o.adaptive_window = bounds;
  const OfflineRun adaptive = runOffline(records, options, o);
  const Means m = means(adaptive);
  const std::vector<Window>& windows = adaptive.find(EstimatorKind::FgoTc)->windows;
  const auto [shortest, longest] = std::minmax_element(
      windows.begin(), windows.end(), [](Window a, Window b) { return a.seconds() < b.seconds(); });
  std::printf("%s fgo-tc adaptive %g-%g s: real-time %.2f m, smoothed %.2f m (best fixed %.2f m, %.2f m); "
              "window %g-%g s\n",
              model, bounds.min_s, bounds.max_s, m.realtime, m.smoothed, best.realtime, best.smoothed,
              shortest->seconds(), longest->seconds());
  EXPECT_GE(shortest->seconds(), bounds.min_s);
  EXPECT_LE(longest->seconds(), bounds.max_s);
  EXPECT_LT(shortest->seconds(), longest->seconds()) << "the adaptive window never moved";
  // States that left a shrinking window and came back when it grew are counted once, at their
  // last departure: one smoothed value per state.
  const EstimatorRun& run = *adaptive.find(EstimatorKind::FgoTc);
  EXPECT_EQ(run.smoothed.size(), run.realtime.size());
  EXPECT_LE(m.realtime, (1 + margin) * best.realtime) << model << " real-time against the best fixed window";
  EXPECT_LE(m.smoothed, (1 + margin) * best.smoothed) << model << " smoothed against the best fixed window";
  EXPECT_LE(m.realtime, 1.01 * longest_fixed.realtime) << model << " real-time against " << bounds.max_s << " s";
  EXPECT_LE(m.smoothed, 1.01 * longest_fixed.smoothed) << model << " smoothed against " << bounds.max_s << " s";
}

TEST(AdaptiveWindowScenario, GaussianIsNoWorseThanTheBestFixedWindowOfItsBounds) {
  expectNoWorseThanTheBestFixedWindow(loadEstimatorConfig(kConfig + "/canyon.yaml").estimator, "gaussian",
                                      kGaussianMargin);
}

TEST(AdaptiveWindowScenario, MixtureIsNoWorseThanTheBestFixedWindowOfItsBounds) {
  EstimatorOptions options = loadEstimatorConfig(kConfig + "/canyon.yaml").estimator;
  options.gnss.pseudorange_loss.kind = LossKind::Mixture;
  expectNoWorseThanTheBestFixedWindow(options, "mixture", kMixtureMargin);
}

}  // namespace
}  // namespace canyon

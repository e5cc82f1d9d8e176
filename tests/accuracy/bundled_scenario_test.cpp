// What must hold on the bundled urban-canyon scenario (config/scenarios/urban_canyon.yaml) with
// the paper's defaults (config/canyon.yaml). The simulator's error model was fixed before any
// estimator ran; the figures these tests print are the ones docs/results.md reports. The
// simulator is seeded and byte-identical per seed, so each documented figure is held to a band
// of a few per cent: an estimator that got markedly worse (or better: then the documentation is
// stale) fails, where orderings with slack would let it through.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/core/estimator_options.h"
#include "solver/evaluation/comparison.h"
#include "solver/evaluation/offline_run.h"

namespace canyon {
namespace {

const std::string kConfig = CANYON_CONFIG_DIR;

const SimulatedLog& bundled() {
  static const SimulatedLog log = simulate(loadScenario(kConfig + "/scenarios/urban_canyon.yaml"));
  return log;
}

const EstimatorOptions& defaults() {
  static const EstimatorOptions o = loadEstimatorOptions(kConfig + "/canyon.yaml");
  return o;
}

double meanError(const OfflineRun& run, EstimatorKind k, EstimateKind which) {
  const ComparisonColumn c = evaluateRun(*run.find(k), run.truth, which);
  EXPECT_GT(c.stats.count, 250) << estimatorName(k);
  return c.stats.mean;
}

// A figure docs/results.md reports, within 3 % of it.
void expectDocumented(double value, double documented, const std::string& what) {
  char text[64];
  std::snprintf(text, sizeof text, " (docs/results.md: %g)", documented);
  EXPECT_NEAR(value, documented, 0.03 * documented) << what << text;
}

// Mean 2D real-time error of each run over the epochs both have (by time).
std::pair<double, double> meansOnCommonEpochs(const OfflineRun& run, EstimatorKind a, EstimatorKind b, int* common) {
  std::map<GpsNanos, double> of_a;
  for (const EpochError& e : horizontalErrors(positionsOf(run.find(a)->realtime), run.truth)) of_a[e.time] = e.horizontal;
  double sum_a = 0, sum_b = 0;
  *common = 0;
  for (const EpochError& e : horizontalErrors(positionsOf(run.find(b)->realtime), run.truth)) {
    const auto it = of_a.find(e.time);
    if (it == of_a.end()) continue;
    sum_a += it->second;
    sum_b += e.horizontal;
    ++*common;
  }
  return {sum_a / std::max(*common, 1), sum_b / std::max(*common, 1)};
}

TEST(BundledScenario, BatchSmoothedFgoTcIsMoreAccurateThanEkfTc) {
  OfflineRunOptions o;
  o.estimators = {EstimatorKind::EkfLc, EstimatorKind::EkfTc, EstimatorKind::FgoTc};
  o.window = Window::batch();
  const OfflineRun run = runOffline(bundled().records, defaults(), o);
  const double ekf_lc = meanError(run, EstimatorKind::EkfLc, EstimateKind::RealTime);
  const double ekf_tc = meanError(run, EstimatorKind::EkfTc, EstimateKind::RealTime);
  const double fgo_tc = meanError(run, EstimatorKind::FgoTc, EstimateKind::Smoothed);
  std::printf("bundled scenario 2D mean: ekf-lc %.2f m, ekf-tc %.2f m, fgo-tc batch smoothed %.2f m "
              "(fgo-tc / ekf-tc = %.2f)\n", ekf_lc, ekf_tc, fgo_tc, fgo_tc / ekf_tc);
  expectDocumented(ekf_lc, 17.35, "ekf-lc real-time mean");
  expectDocumented(ekf_tc, 17.50, "ekf-tc real-time mean");
  expectDocumented(fgo_tc, 11.64, "fgo-tc batch smoothed mean");
  expectDocumented(fgo_tc / ekf_tc, 0.665, "fgo-tc batch smoothed / ekf-tc");
}

TEST(BundledScenario, FgoTcWindowSweepDoesNotGetWorseFromOneSecondToBatch) {
  const Window windows[] = {Window::ofSeconds(1), Window::ofSeconds(5), Window::ofSeconds(10), Window::ofSeconds(30),
                            Window::batch()};
  std::vector<double> smoothed;
  for (const Window& w : windows) {
    OfflineRunOptions o;
    o.estimators = {EstimatorKind::FgoTc};
    o.window = w;
    const OfflineRun run = runOffline(bundled().records, defaults(), o);
    smoothed.push_back(meanError(run, EstimatorKind::FgoTc, EstimateKind::Smoothed));
    std::printf("fgo-tc window %s: smoothed 2D mean %.2f m\n", w.label().c_str(), smoothed.back());
  }
  const double documented[] = {15.78, 12.48, 11.89, 11.64, 11.64};
  for (size_t i = 0; i < smoothed.size(); ++i)
    expectDocumented(smoothed[i], documented[i], "fgo-tc smoothed mean, window " + windows[i].label());
  for (size_t i = 1; i < smoothed.size(); ++i)
    EXPECT_LE(smoothed[i], smoothed[i - 1]) << "window " << windows[i].label();
  // 30 s holds nearly all the smoothing gain of the batch.
  EXPECT_NEAR(smoothed[3], smoothed[4], 0.005 * smoothed[4]) << "30 s against batch";
}

// The bundled drive with the simulator's wheel odometry (odometry.enabled; nothing else changes).
const SimulatedLog& withOdometry() {
  static const SimulatedLog log = [] {
    ScenarioOptions s = loadScenario(kConfig + "/scenarios/urban_canyon.yaml");
    s.odometry.enabled = true;
    return simulate(s);
  }();
  return log;
}

TEST(BundledScenarioWithOdometry, OdometryLowersTheRealTimeFgoTcError) {
  constexpr double kGaussianEkfTc = 17.50;  // without odometry, documented above
  for (bool non_holonomic : {false, true}) {
    EstimatorOptions options = defaults();
    options.odometry.non_holonomic = non_holonomic;
    OfflineRunOptions o;
    o.estimators = {EstimatorKind::EkfTc, EstimatorKind::FgoTc};
    o.window = Window::ofSeconds(10);
    const OfflineRun run = runOffline(withOdometry().records, options, o);
    const double ekf = meanError(run, EstimatorKind::EkfTc, EstimateKind::RealTime);
    const double fgo = meanError(run, EstimatorKind::FgoTc, EstimateKind::RealTime);
    const double smoothed = meanError(run, EstimatorKind::FgoTc, EstimateKind::Smoothed);
    const std::string with = non_holonomic ? "odometry + non-holonomic" : "odometry";
    std::printf("bundled scenario with %s, 10 s window, 2D mean: ekf-tc %.2f m, fgo-tc real-time %.2f m "
                "(%.2f x the Gaussian ekf-tc without odometry), smoothed %.2f m\n",
                with.c_str(), ekf, fgo, fgo / kGaussianEkfTc, smoothed);
    expectDocumented(ekf, non_holonomic ? 11.22 : 17.58, "ekf-tc with " + with);
    expectDocumented(fgo, non_holonomic ? 11.18 : 12.13, "fgo-tc real-time with " + with);
    expectDocumented(smoothed, non_holonomic ? 9.49 : 9.87, "fgo-tc smoothed with " + with);
    // What holds (the 0.4 does not): the real-time smoother gains from odometry, and
    // without the non-holonomic constraint it is well ahead of the filter with the same odometry.
    EXPECT_LT(fgo, 0.75 * kGaussianEkfTc) << with;
    if (!non_holonomic) EXPECT_LT(fgo, 0.75 * ekf) << with;
  }
}

TEST(BundledScenarioWithOdometry, LevenbergMarquardtAtAFiveSecondWindowStaysWithGaussNewton) {
  // The case that overflowed: at a 5 s window the odometry's nonlinearity makes Levenberg-Marquardt
  // damp, and downdating the damping rows left rounding in the factor that swamped the Galileo
  // clock (no Galileo satellite then, known only through its 1000 m prior): the window walked
  // along it until the positions overflowed and the next prediction was not finite (an exception
  // out of the run). Gauss-Newton never damps, so it is the yardstick.
  std::map<bool, double> mean;
  for (bool lm : {true, false}) {
    EstimatorOptions options = defaults();
    options.smoother.levenberg_marquardt = lm;
    OfflineRunOptions o;
    o.estimators = {EstimatorKind::FgoTc};
    o.window = Window::ofSeconds(5);
    const OfflineRun run = runOffline(withOdometry().records, options, o);
    const ComparisonColumn c = evaluateRun(*run.find(EstimatorKind::FgoTc), run.truth, EstimateKind::RealTime);
    EXPECT_EQ(c.stats.count, 301) << (lm ? "LM" : "GN");
    mean[lm] = c.stats.mean;
  }
  std::printf("bundled scenario with odometry, 5 s window, fgo-tc real-time 2D mean: LM %.2f m, GN %.2f m\n",
              mean[true], mean[false]);
  expectDocumented(mean[true], 11.96, "fgo-tc real-time with odometry at 5 s, Levenberg-Marquardt");
  EXPECT_NEAR(mean[true], mean[false], 0.03 * mean[false]);
}

TEST(ScenarioWithoutNlos, TightCouplingIsMoreAccurateThanLooseCoupling) {
  // The same drive and city with blocked signals never received: multipath and LOS noise only.
  ScenarioOptions s = loadScenario(kConfig + "/scenarios/urban_canyon.yaml");
  s.signal.nlos = false;
  OfflineRunOptions o;
  o.estimators = {EstimatorKind::EkfLc, EstimatorKind::EkfTc};
  const OfflineRun run = runOffline(simulate(s).records, defaults(), o);
  const ComparisonColumn lc = evaluateRun(*run.find(EstimatorKind::EkfLc), run.truth, EstimateKind::RealTime);
  const ComparisonColumn tc = evaluateRun(*run.find(EstimatorKind::EkfTc), run.truth, EstimateKind::RealTime);
  int common = 0;
  const auto [lc_common, tc_common] = meansOnCommonEpochs(run, EstimatorKind::EkfLc, EstimatorKind::EkfTc, &common);
  std::printf("without NLOS: ekf-lc %.2f m over %d epochs, ekf-tc %.2f m over %d epochs; on the %d epochs both "
              "have: ekf-lc %.2f m, ekf-tc %.2f m\n",
              lc.stats.mean, lc.stats.count, tc.stats.mean, tc.stats.count, common, lc_common, tc_common);
  expectDocumented(lc.stats.mean, 5.50, "ekf-lc mean without NLOS");
  expectDocumented(tc.stats.mean, 3.77, "ekf-tc mean without NLOS");
  EXPECT_EQ(lc.stats.count, 182);
  EXPECT_EQ(tc.stats.count, 301);  // TC keeps estimating where SPP has too few satellites
  ASSERT_EQ(common, lc.stats.count) << "every epoch of LC has a TC estimate";
  // Like for like: on the same epochs, TC is clearly below LC.
  expectDocumented(tc_common, 3.50, "ekf-tc mean without NLOS on the epochs ekf-lc has");
  EXPECT_LT(tc_common, 0.9 * lc_common);
}

}  // namespace
}  // namespace canyon

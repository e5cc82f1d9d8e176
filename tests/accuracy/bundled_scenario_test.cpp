// What must hold on the bundled urban-canyon scenario (config/scenarios/urban_canyon.yaml) with
// the paper's defaults (config/canyon.yaml). The simulator's error model was fixed before any
// estimator ran; the figures these tests print are the ones docs/results.md reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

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

TEST(BundledScenario, BatchSmoothedFgoTcIsMoreAccurateThanEkfTc) {
  OfflineRunOptions o;
  o.estimators = {EstimatorKind::EkfLc, EstimatorKind::EkfTc, EstimatorKind::FgoTc};
  o.window_s = std::numeric_limits<double>::infinity();
  const OfflineRun run = runOffline(bundled().records, defaults(), o);
  const double ekf_lc = meanError(run, EstimatorKind::EkfLc, EstimateKind::RealTime);
  const double ekf_tc = meanError(run, EstimatorKind::EkfTc, EstimateKind::RealTime);
  const double fgo_tc = meanError(run, EstimatorKind::FgoTc, EstimateKind::Smoothed);
  std::printf("bundled scenario 2D mean: ekf-lc %.2f m, ekf-tc %.2f m, fgo-tc batch smoothed %.2f m "
              "(fgo-tc / ekf-tc = %.2f)\n", ekf_lc, ekf_tc, fgo_tc, fgo_tc / ekf_tc);
  EXPECT_LT(fgo_tc, ekf_tc);
}

TEST(BundledScenario, FgoTcWindowSweepDoesNotGetWorseFromOneSecondToBatch) {
  const double windows[] = {1, 5, 10, 30, std::numeric_limits<double>::infinity()};
  std::vector<double> smoothed;
  for (double w : windows) {
    OfflineRunOptions o;
    o.estimators = {EstimatorKind::FgoTc};
    o.window_s = w;
    const OfflineRun run = runOffline(bundled().records, defaults(), o);
    smoothed.push_back(meanError(run, EstimatorKind::FgoTc, EstimateKind::Smoothed));
    std::printf("fgo-tc window %s: smoothed 2D mean %.2f m\n", windowLabel(w).c_str(), smoothed.back());
  }
  for (size_t i = 1; i < smoothed.size(); ++i)
    EXPECT_LE(smoothed[i], smoothed[i - 1] * 1.01) << "window " << windowLabel(windows[i]);
  EXPECT_LT(smoothed.back(), smoothed.front());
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
  std::printf("without NLOS: ekf-lc %.2f m over %d epochs, ekf-tc %.2f m over %d epochs\n", lc.stats.mean,
              lc.stats.count, tc.stats.mean, tc.stats.count);
  EXPECT_LT(tc.stats.mean, lc.stats.mean);
  EXPECT_GT(tc.stats.count, lc.stats.count);  // TC keeps estimating where SPP has too few satellites
}

}  // namespace
}  // namespace canyon

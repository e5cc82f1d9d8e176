// The paper's "EKF like estimator": FGO with a 1 s window (the current and the previous state,
// the previous one carrying the marginal prior) and one Gauss-Newton iteration started from the
// EKF's prediction is the EKF, epoch by epoch. This pins EKF and FGO to one model.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cstdio>
#include <limits>

#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/evaluation/offline_run.h"

namespace canyon {
namespace {

const SimulatedLog& shortCanyonDrive() {
  static const SimulatedLog log = [] {
    ScenarioOptions s = loadScenario(std::string(CANYON_CONFIG_DIR) + "/scenarios/urban_canyon.yaml");
    s.drive.duration_s = 120;
    return simulate(s);
  }();
  return log;
}

void expectFgoEqualsEkf(EstimatorKind ekf, EstimatorKind fgo) {
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(1.0);
  options.smoother.max_iterations = 1;
  options.smoother.levenberg_marquardt = false;
  // Each factor stays linearised where it was first linearised, as the EKF's measurements are at
  // their prediction; the reference's default relinearises the previous epoch's pseudoranges at
  // its updated estimate, which moves the result by about 1e-5 m.
  options.smoother.relinearize_every_iteration = false;
  options.smoother.relinearize_threshold = std::numeric_limits<double>::infinity();
  OfflineRunOptions run_options;
  run_options.estimators = {ekf, fgo};
  const OfflineRun run = runOffline(shortCanyonDrive().records, options, run_options);
  const EstimatorRun& a = *run.find(ekf);
  const EstimatorRun& b = *run.find(fgo);
  ASSERT_GT(a.realtime.size(), 100u);
  ASSERT_EQ(a.realtime.size(), b.realtime.size());
  // Absolute tolerances: a relative one on ECEF coordinates (6.4e6 m) would allow metres. The
  // observed differences are below 1e-7 (LC: 3e-9 m; TC: 5e-8, in a clock bias).
  constexpr double kTolerance = 1e-6;
  double worst = 0;
  int worst_component = -1;
  for (size_t k = 0; k < a.realtime.size(); ++k) {
    ASSERT_EQ(a.realtime[k].time, b.realtime[k].time);
    const VecX& x = a.realtime[k].state;
    const VecX& y = b.realtime[k].state;
    ASSERT_EQ(x.size(), y.size());
    for (int i = 0; i < x.size(); ++i) {
      ASSERT_NEAR(x(i), y(i), kTolerance) << estimatorName(ekf) << " epoch " << k << " component " << i;
      if (std::abs(x(i) - y(i)) > worst) {
        worst = std::abs(x(i) - y(i));
        worst_component = i;
      }
    }
    const Mat3& pa = a.realtime[k].position_covariance;
    const Mat3& pb = b.realtime[k].position_covariance;
    // The FGO's covariance is evaluated at its updated estimate, the EKF's at the prediction: the
    // pseudorange Jacobians differ by (update / range), a few 1e-6 in the first epochs.
    ASSERT_LT((pa - pb).norm(), 1e-4 * pa.norm()) << "position covariance, epoch " << k;
  }
  std::printf("%s = %s: largest difference %g (component %d) of the %g allowed, over %zu epochs\n",
              std::string(estimatorName(fgo)).c_str(), std::string(estimatorName(ekf)).c_str(), worst,
              worst_component, kTolerance, a.realtime.size());
  char text[32];
  std::snprintf(text, sizeof text, "%g", worst);
  ::testing::Test::RecordProperty("worst_difference", text);
}

TEST(EkfLikeEstimator, FgoLcWithOneSecondWindowAndOneIterationEqualsEkfLc) {
  expectFgoEqualsEkf(EstimatorKind::EkfLc, EstimatorKind::FgoLc);
}

TEST(EkfLikeEstimator, FgoTcWithOneSecondWindowAndOneIterationEqualsEkfTc) {
  expectFgoEqualsEkf(EstimatorKind::EkfTc, EstimatorKind::FgoTc);
}

TEST(EkfLikeEstimator, LinearLooselyCoupledFilterEstimateDoesNotDependOnWindow) {
  // LC is linear, and marginalisation is exact for linear factors: the newest state of any window
  // equals the batch solution's newest state, and the EKF.
  EstimatorOptions options;
  options.smoother.levenberg_marquardt = false;  // Gauss-Newton solves a linear problem in one step
  options.smoother.max_iterations = 2;
  OfflineRunOptions ekf;
  ekf.estimators = {EstimatorKind::EkfLc};
  const auto& records = shortCanyonDrive().records;
  const std::vector<StateEstimate> filter = runOffline(records, options, ekf).runs[0].realtime;
  ASSERT_GT(filter.size(), 100u);
  for (double window : {1.0, 5.0, 30.0, std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE("window " + std::to_string(window));
    OfflineRunOptions fgo;
    fgo.estimators = {EstimatorKind::FgoLc};
    fgo.window = Window::ofSeconds(window);
    const std::vector<StateEstimate> newest = runOffline(records, options, fgo).runs[0].realtime;
    ASSERT_EQ(newest.size(), filter.size());
    double worst = 0;
    for (size_t k = 0; k < newest.size(); ++k) {
      ASSERT_EQ(newest[k].time, filter[k].time);
      const double d = (newest[k].state.head<3>() - filter[k].state.head<3>()).norm();
      ASSERT_LT(d, 1e-6) << "epoch " << k;
      worst = std::max(worst, d);
    }
    std::printf("fgo-lc window %g s = ekf-lc: largest position difference %g m over %zu epochs\n", window, worst,
                newest.size());
  }
}

}  // namespace
}  // namespace canyon

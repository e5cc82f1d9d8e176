// The paper's "EKF like estimator": FGO with a 1 s window (the current and the previous state,
// the previous one carrying the marginal prior) and one Gauss-Newton iteration started from the
// EKF's prediction is the EKF, epoch by epoch. This pins EKF and FGO to one model.
#include <gtest/gtest.h>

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
  options.smoother.window_s = 1.0;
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
  double worst = 0;
  for (size_t k = 0; k < a.realtime.size(); ++k) {
    ASSERT_EQ(a.realtime[k].time, b.realtime[k].time);
    const VecX& x = a.realtime[k].state;
    const VecX& y = b.realtime[k].state;
    for (int i = 0; i < x.size(); ++i) {
      // 1e-6 relative, with an absolute floor of 1e-6 for components near zero (biases, drift).
      const double tol = 1e-6 * std::max(1.0, std::abs(x(i)));
      ASSERT_NEAR(x(i), y(i), tol) << estimatorName(ekf) << " epoch " << k << " component " << i;
      worst = std::max(worst, std::abs(x(i) - y(i)) / std::max(1.0, std::abs(x(i))));
    }
    const Mat3& pa = a.realtime[k].position_covariance;
    const Mat3& pb = b.realtime[k].position_covariance;
    // The FGO's covariance is evaluated at its updated estimate, the EKF's at the prediction: the
    // pseudorange Jacobians differ by (update / range), a few 1e-6 in the first epochs.
    ASSERT_LT((pa - pb).norm(), 1e-4 * pa.norm()) << "position covariance, epoch " << k;
  }
  ::testing::Test::RecordProperty("worst_relative_difference", std::to_string(worst));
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
  OfflineRunOptions w5;
  w5.estimators = {EstimatorKind::FgoLc};
  w5.window_s = 5.0;
  OfflineRunOptions ekf;
  ekf.estimators = {EstimatorKind::EkfLc};
  const auto& records = shortCanyonDrive().records;
  const OfflineRun a = runOffline(records, options, w5);
  const OfflineRun b = runOffline(records, options, ekf);
  ASSERT_EQ(a.runs[0].realtime.size(), b.runs[0].realtime.size());
  for (size_t k = 0; k < a.runs[0].realtime.size(); ++k)
    ASSERT_LT((a.runs[0].realtime[k].state.head<3>() - b.runs[0].realtime[k].state.head<3>()).norm(), 1e-6)
        << "epoch " << k;
}

}  // namespace
}  // namespace canyon

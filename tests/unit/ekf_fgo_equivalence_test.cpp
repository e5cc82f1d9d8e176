// The paper's "EKF like estimator": FGO with a 1 s window (the current and the previous state,
// the previous one carrying the marginal prior) and one Gauss-Newton iteration started from the
// EKF's prediction is the EKF, epoch by epoch. This pins EKF and FGO to one model.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/evaluation/offline_run.h"
#include "solver/ins/so3.h"
#include "strapdown_ekf_support.h"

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

// The EKF-like settings: a 1 s window, one Gauss-Newton step, every factor kept linearised where
// it was first linearised.
EstimatorOptions ekfLike(EstimatorOptions options) {
  options.smoother.window = Window::ofSeconds(1.0);
  options.smoother.max_iterations = 1;
  options.smoother.levenberg_marquardt = false;
  // Each factor stays linearised where it was first linearised, as the EKF's measurements are at
  // their prediction; the reference's default relinearises the previous epoch's pseudoranges at
  // its updated estimate, which moves the result by about 1e-5 m.
  options.smoother.relinearize_every_iteration = false;
  options.smoother.relinearize_threshold = std::numeric_limits<double>::infinity();
  return options;
}

void expectFgoEqualsEkf(EstimatorKind ekf, EstimatorKind fgo) {
  const EstimatorOptions options = ekfLike(EstimatorOptions{});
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

// With the strapdown INS: the ES-EKF predicts by mechanising each IMU interval with its error
// covariance (I + F dt + (F dt)^2 / 2 per interval, the bias noise entering every interval), the
// FGO joins the states by the preintegration factor (its own covariance over the same intervals,
// the biases held at state i's and random-walking to state j's) and starts the new state at the
// preintegrated prediction. After one prediction and update the two agree to rounding (observed
// 1.4e-7 m, 1.8e-6 m/s, 3e-9 rad). The discretisations then differ in the second order of the
// interval and in where the bias noise enters, and while the heading is weakly observable (the
// first 20 s of driving, sigma ~0.1 rad) that small difference in the information moves the
// heading by a fraction of its sigma: observed 3.1 cm, 2.9 cm/s and 0.033 rad at worst, hence
// 5 cm, 5 cm/s and 0.05 rad allowed, under the fixes' metre of noise and the heading's sigma.
void expectStrapdownFgoEqualsEsEkf(EstimatorKind ekf, EstimatorKind fgo) {
  static const SimulatedLog log = simulate(test::noisyRawImu(120));
  EstimatorOptions options = ekfLike(test::strapdownOptions());
  options.gnss.use_fix_covariance = true;
  // The reference smoother: the incremental one departs from it on this graph from the first
  // marginalisation on (7 mm at the third epoch, 0.26 m at worst), which is the incremental
  // smoother's to close, not the model's.
  options.smoother.backend = SmootherBackend::Reference;
  OfflineRunOptions run_options;
  run_options.estimators = {ekf, fgo};
  const OfflineRun run = runOffline(log.records, options, run_options);
  const EstimatorRun& a = *run.find(ekf);
  const EstimatorRun& b = *run.find(fgo);
  ASSERT_GT(a.realtime.size(), 80u);
  ASSERT_EQ(a.realtime.size(), b.realtime.size());
  const Coupling c = couplingOf(ekf);
  const int r = StateLayout::attitudeIndex(c);
  double position = 0, velocity = 0, attitude = 0;
  for (size_t k = 0; k < a.realtime.size(); ++k) {
    ASSERT_EQ(a.realtime[k].time, b.realtime[k].time);
    const VecX& x = a.realtime[k].state;
    const VecX& y = b.realtime[k].state;
    ASSERT_EQ(x.size(), StateLayout::strapdownDimension(c));
    ASSERT_EQ(y.size(), x.size());
    position = std::max(position, (x.head<3>() - y.head<3>()).norm());
    velocity = std::max(velocity, (x.segment<3>(StateLayout::kVelocity) - y.segment<3>(StateLayout::kVelocity)).norm());
    attitude = std::max(attitude, ins::logMap(ins::expMap(x.segment<3>(r)).transpose() * ins::expMap(y.segment<3>(r))).norm());
    if (k == 1) {
      // One prediction and one update, before any state left the window: the same linear system.
      EXPECT_LT(position, 1e-6);
      EXPECT_LT(velocity, 1e-5);
      EXPECT_LT(attitude, 1e-6);
    }
  }
  std::printf("%s = %s (strapdown): largest difference %.3g m, %.3g m/s, %.3g rad over %zu epochs\n",
              std::string(estimatorName(fgo)).c_str(), std::string(estimatorName(ekf)).c_str(), position, velocity,
              attitude, a.realtime.size());
  EXPECT_LT(position, 0.05);
  EXPECT_LT(velocity, 0.05);
  EXPECT_LT(attitude, 0.05);
}

TEST(EkfLikeEstimator, StrapdownFgoLcWithOneSecondWindowAndOneIterationEqualsEsEkfLc) {
  expectStrapdownFgoEqualsEsEkf(EstimatorKind::EkfLc, EstimatorKind::FgoLc);
}

TEST(EkfLikeEstimator, StrapdownFgoTcWithOneSecondWindowAndOneIterationEqualsEsEkfTc) {
  expectStrapdownFgoEqualsEsEkf(EstimatorKind::EkfTc, EstimatorKind::FgoTc);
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

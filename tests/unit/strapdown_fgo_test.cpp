// FGO-LC and FGO-TC with the strapdown INS on the simulator's raw IMU: the estimates follow the
// truth, at the end of 10 s GNSS outages the prediction is nearer the truth than the
// constant-velocity model's, and a window shrunk and grown back at runtime keeps the strapdown
// states as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/evaluation/offline_run.h"
#include "solver/ins/so3.h"
#include "strapdown_ekf_support.h"

namespace canyon {
namespace {

using test::SimulatedRun;

EstimatorOptions fgoOptions() {
  EstimatorOptions o = test::strapdownOptions();
  o.gnss.use_fix_covariance = true;  // the SPP fix's own covariance
  o.smoother.window = Window::ofSeconds(10);
  return o;
}

const SimulatedRun& drive() {
  static const SimulatedRun run(test::noisyRawImu(150));
  return run;
}

struct TruthGap {
  std::vector<double> horizontal;  // m, per epoch
  std::vector<double> velocity;    // m/s, per epoch
  std::vector<double> attitude;    // rad, per epoch
  std::vector<double> attitude_sigma;  // rad, per epoch: the largest axis sigma the estimate reports
  std::vector<double> attitude_z;      // per epoch: the largest axis error over its reported sigma
};

// Real-time estimates from 20 s after the first accepted epoch (the alignment's heading has
// converged by then) against the truth.
TruthGap truthGap(const std::vector<StateEstimate>& estimates, Coupling c) {
  const SimulatedRun& run = drive();
  TruthGap gap;
  if (estimates.empty()) return gap;
  const GpsNanos from = estimates.front().time + fromSeconds(20);
  for (const StateEstimate& e : estimates) {
    if (e.time < from) continue;
    const GroundTruth& truth = run.truth.at(e.time);
    const Vec3 d = enuToEcefRotation(truth.position).transpose() * (e.state.head<3>() - truth.position);
    gap.horizontal.push_back(d.head<2>().norm());
    gap.velocity.push_back((e.state.segment<3>(StateLayout::kVelocity) - truth.velocity).norm());
    const Mat3 attitude = test::trueAttitudeEcef(run.log, run.drive, secondsBetween(run.start, e.time));
    const Mat3 estimated = ins::expMap(e.state.segment<3>(StateLayout::attitudeIndex(c)));
    const Vec3 error = ins::logMap(attitude.transpose() * estimated);  // R_EB = R_true Exp(error)
    gap.attitude.push_back(error.norm());
    const Vec3 variance = e.attitude_covariance.diagonal();
    gap.attitude_sigma.push_back(variance.cwiseSqrt().maxCoeff());
    gap.attitude_z.push_back(error.cwiseAbs().cwiseQuotient(variance.cwiseSqrt()).maxCoeff());
  }
  return gap;
}

void expectFollowsTheTruth(EstimatorKind fgo, EstimatorKind ekf) {
  OfflineRunOptions o;
  o.estimators = {fgo, ekf};
  const OfflineRun run = runOffline(drive().log.records, fgoOptions(), o);
  const Coupling c = couplingOf(fgo);
  const TruthGap g = truthGap(run.find(fgo)->realtime, c), e = truthGap(run.find(ekf)->realtime, c);
  ASSERT_GT(g.horizontal.size(), 100u);
  for (const StateEstimate& s : run.find(fgo)->realtime) ASSERT_EQ(s.state.size(), StateLayout::strapdownDimension(c));
  const double worst_attitude = *std::max_element(g.attitude.begin(), g.attitude.end());
  std::printf("%s: median 2D error %.3f m (ES-EKF %.3f), median velocity error %.3f m/s (%.3f), attitude median "
              "%.4f rad (%.4f), largest %.4f rad\n",
              std::string(estimatorName(fgo)).c_str(), test::median(g.horizontal), test::median(e.horizontal),
              test::median(g.velocity), test::median(e.velocity), test::median(g.attitude), test::median(e.attitude),
              worst_attitude);
  std::printf("%s: attitude sigma median %.4f rad (ES-EKF %.4f), error/sigma median %.2f (%.2f)\n",
              std::string(estimatorName(fgo)).c_str(), test::median(g.attitude_sigma), test::median(e.attitude_sigma),
              test::median(g.attitude_z), test::median(e.attitude_z));
  // The fixes (SPP under open sky, a metre or two per axis) bound the position; the INS ties
  // them together, so the median is under their noise and near the ES-EKF's on the same data
  // (observed 0.67 / 0.58 m LC, 0.62 / 0.58 m TC). The velocity is held by the IMU between
  // fixes to a few cm/s. A GNSS state without the IMU keeps no attitude at all; the strapdown one
  // starts within the alignment's 0.15 rad of heading and, once turns make the heading
  // observable, stays within a few hundredths of a radian (the heading drifts while standing).
  EXPECT_LT(test::median(g.horizontal), 1.0);
  EXPECT_LT(test::median(g.horizontal), 1.25 * test::median(e.horizontal));
  EXPECT_LT(test::median(g.velocity), 0.2);
  EXPECT_LT(test::median(g.attitude), 0.02);
  EXPECT_LT(worst_attitude, 0.15);
  // Both report the attitude's own marginal variances (the outputs carry them): finite, and of
  // the size the other estimator of the same data reports.
  for (double sigma : g.attitude_sigma) ASSERT_TRUE(std::isfinite(sigma) && sigma > 0) << sigma;
  EXPECT_LT(test::median(g.attitude_sigma), 2 * test::median(e.attitude_sigma));
  EXPECT_GT(test::median(g.attitude_sigma), 0.5 * test::median(e.attitude_sigma));
}

TEST(StrapdownFgo, LooselyCoupledFollowsTheTruth) { expectFollowsTheTruth(EstimatorKind::FgoLc, EstimatorKind::EkfLc); }

TEST(StrapdownFgo, TightlyCoupledFollowsTheTruth) { expectFollowsTheTruth(EstimatorKind::FgoTc, EstimatorKind::EkfTc); }

TEST(StrapdownFgo, LooselyCoupledOutageEndsNearerTheTruthThanConstantVelocity) {
  test::expectInsBeatsConstantVelocity(EstimatorKind::FgoLc, fgoOptions());
}

TEST(StrapdownFgo, TightlyCoupledOutageEndsNearerTheTruthThanConstantVelocity) {
  test::expectInsBeatsConstantVelocity(EstimatorKind::FgoTc, fgoOptions());
}

TEST(StrapdownFgo, WindowShrunkAndGrownBackAtRuntimeKeepsTheStrapdownStates) {
  for (EstimatorKind kind : {EstimatorKind::FgoLc, EstimatorKind::FgoTc}) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    OfflineRunOptions steady, changed;
    steady.estimators = changed.estimators = {kind};
    // Shrunk to 2 s after epoch 60 (states marginalised), grown back to 10 s after epoch 90
    // (they return from the retained history, with their attitude on the manifold).
    changed.window_changes = {{60, Window::ofSeconds(2)}, {90, Window::ofSeconds(10)}};
    const EstimatorRun a = runOffline(drive().log.records, fgoOptions(), steady).runs[0];
    const EstimatorRun b = runOffline(drive().log.records, fgoOptions(), changed).runs[0];
    ASSERT_EQ(a.realtime.size(), b.realtime.size());
    ASSERT_EQ(b.refused.size(), a.refused.size());
    const Coupling c = couplingOf(kind);
    // The epochs refused before the alignment come first and count among those offered.
    const size_t change = 60 - a.refused.size();
    double before = 0, after = 0;
    for (size_t k = 0; k < a.realtime.size(); ++k) {
      ASSERT_EQ(a.realtime[k].time, b.realtime[k].time);
      const double d = (a.realtime[k].state.head<3>() - b.realtime[k].state.head<3>()).norm();
      double& gap = k < change ? before : after;
      gap = std::max(gap, d);
    }
    const TruthGap g = truthGap(b.realtime, c), steady_gap = truthGap(a.realtime, c);
    std::printf("%s: window change: before %.3g m, after %.3g m from the steady run; median 2D error %.3f m "
                "(steady %.3f)\n",
                std::string(estimatorName(kind)).c_str(), before, after, test::median(g.horizontal),
                test::median(steady_gap.horizontal));
    EXPECT_EQ(before, 0.0) << "the same epochs before the change";
    // A 2 s window forgets the INS history (marginalised onto a prior), so the estimates differ
    // while it holds (by up to a few metres, the fixes' noise at a turn); grown back, the run
    // stays on the truth as the steady one does.
    EXPECT_GT(after, 0.0) << "the window change did nothing";
    EXPECT_LT(test::median(g.horizontal), 1.05 * test::median(steady_gap.horizontal));
    EXPECT_LT(test::median(g.attitude), 0.02);
  }
}

}  // namespace
}  // namespace canyon

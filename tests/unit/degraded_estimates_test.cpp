// What the estimators flag as degraded (solver/estimation/degraded.h), fed simulated drives with
// faults injected: each fault sets its bit where the estimator can tell, a clean drive sets none,
// and a receiver clock jump is taken out so that the estimates after it are the clean run's.
#include <gtest/gtest.h>

#include <map>

#include "clients/sim/simulator.h"
#include "solver/estimation/clock_jump.h"
#include "solver/estimation/degraded.h"
#include "solver/log/log_faults.h"

namespace canyon {
namespace {

const std::vector<LogRecord>& drive() {
  static const std::vector<LogRecord> records = [] {
    ScenarioOptions o;
    o.drive.duration_s = 60;
    return simulate(o).records;
  }();
  return records;
}

GpsNanos first() { return recordTime(drive().front()); }
GpsNanos at(double s) { return first() + fromSeconds(s); }

// Every accepted epoch's result, by time.
std::map<GpsNanos, EpochResult> run(EstimatorKind kind, const std::vector<LogRecord>& records) {
  auto estimator = Estimator::create(kind, EstimatorOptions{});
  std::map<GpsNanos, EpochResult> out;
  for (const LogRecord& r : records) {
    EpochResult result;
    if (const auto* imu = std::get_if<ImuSample>(&r)) {
      estimator->addImu(*imu);
      continue;
    }
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) result = estimator->addPseudoranges(*e);
    else if (const auto* f = std::get_if<PositionFix>(&r)) result = estimator->addFix(*f);
    else continue;
    if (result.accepted()) out.emplace(result.time, std::move(result));
  }
  return out;
}

std::vector<LogRecord> with(FaultKind kind, double start, double duration) {
  return injectFaults(drive(), {LogFault{kind, start, duration}});
}

TEST(DegradedEstimates, ACleanDriveIsNotDegraded) {
  for (EstimatorKind kind : kAllEstimators)
    for (const auto& [t, r] : run(kind, drive()))
      EXPECT_EQ(r.degraded, 0u) << estimatorName(kind) << " at " << toSeconds(t - first()) << " s: "
                                << degradedLabel(r.degraded);
}

TEST(DegradedEstimates, AClockJumpIsTakenOutAndTheEstimatesAfterItAreTheCleanOnes) {
  const auto clean = run(EstimatorKind::EkfTc, drive());
  const auto jumped = run(EstimatorKind::EkfTc, with(FaultKind::ClockJump, 30, 0));
  ASSERT_EQ(jumped.size(), clean.size());
  int flagged = 0;
  for (const auto& [t, r] : jumped) {
    flagged += (r.degraded & degraded::kClockJump) != 0;
    EXPECT_EQ((r.degraded & degraded::kClockJump) != 0, t == clean.lower_bound(at(30))->first);
    const Vec3 d = r.newest.state.head<3>() - clean.at(t).newest.state.head<3>();
    EXPECT_LT(d.norm(), 1e-3) << "at " << toSeconds(t - first()) << " s";
  }
  EXPECT_EQ(flagged, 1);
}

TEST(DegradedEstimates, FewSatellitesAndTheGapAfterThemAreFlagged) {
  for (EstimatorKind kind : {EstimatorKind::EkfTc, EstimatorKind::FgoTc}) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    int in_span = 0;
    for (const auto& [t, r] : run(kind, with(FaultKind::FewSatellites, 20, 20))) {
      if (t < at(20) || t >= at(40)) continue;
      ++in_span;
      EXPECT_TRUE(r.degraded & degraded::kFewSatellites) << toSeconds(t - first()) << " s";
    }
    EXPECT_GT(in_span, 10);
  }
  // Loosely coupled: no fix in the span, so the first one after it follows a gap.
  const auto lc = run(EstimatorKind::EkfLc, with(FaultKind::FewSatellites, 20, 20));
  const auto after = lc.lower_bound(at(20));
  ASSERT_NE(after, lc.end());
  EXPECT_GE(after->first, at(40));
  EXPECT_TRUE(after->second.degraded & degraded::kGnssGap);
  EXPECT_FALSE(std::next(after)->second.degraded & degraded::kGnssGap);
}

TEST(DegradedEstimates, AStuckImuAxisIsFlaggedAfterASecond) {
  for (EstimatorKind kind : {EstimatorKind::EkfLc, EstimatorKind::FgoTc}) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    for (const auto& [t, r] : run(kind, with(FaultKind::StuckImuAxis, 20, 10))) {
      const bool expected = t >= at(21) && t < at(30);
      EXPECT_EQ((r.degraded & degraded::kImuStuck) != 0, expected) << toSeconds(t - first()) << " s";
    }
  }
}

TEST(DegradedEstimates, ASatelliteErrorIsFlaggedByTheConsistencyCheck) {
  EstimatorOptions options;
  options.ekf_consistency.enabled = true;
  auto estimator = Estimator::create(EstimatorKind::EkfTc, options);
  int in_span = 0, flagged = 0;
  for (const LogRecord& r : with(FaultKind::SatelliteError, 20, 20)) {
    if (const auto* imu = std::get_if<ImuSample>(&r)) estimator->addImu(*imu);
    const auto* e = std::get_if<PseudorangeEpoch>(&r);
    if (!e) continue;
    const EpochResult result = estimator->addPseudoranges(*e);
    if (!result.accepted() || e->time < at(20) || e->time >= at(40)) continue;
    ++in_span;
    flagged += (result.degraded & degraded::kMeasurementsRejected) != 0;
  }
  EXPECT_GT(in_span, 10);
  EXPECT_EQ(flagged, in_span);
}

TEST(DegradedEstimates, ClockJumpIsWholeMillisecondsOfTheMedianResidual) {
  EpochResiduals r;
  for (double v : {3.0, -2.0, 1.0}) r.satellites.push_back({GnssSystem::GPS, 1, v});
  EXPECT_EQ(receiverClockJump(r), 0);
  for (auto& s : r.satellites) s.residual += 2 * kClockJumpStepM;
  r.satellites.push_back({GnssSystem::GPS, 2, 500.0});  // one satellite not moved: the median is
  EXPECT_EQ(receiverClockJump(r), 2 * kClockJumpStepM);
  EXPECT_EQ(receiverClockJump(EpochResiduals{}), 0);
}

}  // namespace
}  // namespace canyon

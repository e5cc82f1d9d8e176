// Late GNSS epochs (older than the newest state): the factor graph inserts one that lies inside
// its window where it belongs, and from then on agrees with the offline runner that had the epoch
// in its right place; the EKF refuses it as late and stays exactly what it was without it; an
// epoch older than the window tail is refused; a smoother that cannot insert says so.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "solver/estimation/estimator.h"
#include "solver/estimation/window_smoother.h"
#include "solver/evaluation/offline_run.h"
#include "solver/factors/prior_factor.h"
#include "support/simulated_drive.h"
#include "tests/unit/strapdown_ekf_support.h"

namespace canyon {
namespace {

constexpr double kBatch = std::numeric_limits<double>::infinity();

struct Delayed {
  std::vector<LogRecord> records;  // the GNSS and FIX records of one epoch moved later
  GpsNanos late_time = 0;
  GpsNanos arrives_after = 0;       // the epoch processed just before the late one arrives
};

// Moves the GNSS/FIX records of the `epoch`-th epoch to just after those of epoch `epoch + delay`.
Delayed delayEpoch(const std::vector<LogRecord>& records, int epoch, int delay) {
  std::vector<GpsNanos> times;
  for (const LogRecord& r : records)
    if (recordKind(r) == RecordKind::Gnss) times.push_back(recordTime(r));
  Delayed d;
  d.late_time = times.at(epoch);
  d.arrives_after = times.at(epoch + delay);
  std::vector<LogRecord> moved;
  for (const LogRecord& r : records) {
    const bool epoch_record = recordKind(r) == RecordKind::Gnss || recordKind(r) == RecordKind::Fix;
    if (epoch_record && recordTime(r) == d.late_time) {
      moved.push_back(r);
      continue;
    }
    d.records.push_back(r);
    if (epoch_record && recordTime(r) == d.arrives_after && recordKind(r) == RecordKind::Fix)
      d.records.insert(d.records.end(), moved.begin(), moved.end());
  }
  return d;
}

std::vector<EpochResult> feed(Estimator& e, const std::vector<LogRecord>& records) {
  std::vector<EpochResult> out;
  for (const LogRecord& r : records) {
    if (const auto* imu = std::get_if<ImuSample>(&r)) e.addImu(*imu);
    if (const auto* pr = std::get_if<PseudorangeEpoch>(&r); pr && e.coupling() == Coupling::Tight)
      out.push_back(e.addPseudoranges(*pr));
    if (const auto* fix = std::get_if<PositionFix>(&r); fix && e.coupling() == Coupling::Loose)
      out.push_back(e.addFix(*fix));
  }
  return out;
}

// The reference smoother (WindowSmoother), whose insertion these tests hold to the offline runner.
EstimatorOptions withWindow(double window_s) {
  EstimatorOptions o;
  o.smoother.window = Window::ofSeconds(window_s);
  o.smoother.backend = SmootherBackend::Reference;
  return o;
}

// Gauss-Newton converges on these windows in two iterations to within 1e-8 m of the optimum.
// Levenberg-Marquardt (the default) stops when its damped step falls below step_tolerance, up to
// about 1e-4 m short of the optimum along a path that depends on the history; two runs that
// build the same graph in a different order then differ by that much, which would hide what the
// insertion itself does.
EstimatorOptions gaussNewton(double window_s) {
  EstimatorOptions o = withWindow(window_s);
  o.smoother.levenberg_marquardt = false;
  return o;
}

const StateEstimate* atTime(const std::vector<StateEstimate>& v, GpsNanos t) {
  for (const StateEstimate& s : v)
    if (s.time == t) return &s;
  return nullptr;
}

// Largest position difference, over the estimates published from the insertion on, between the
// late run and the offline runner with the epoch in place.
double insertionGap(EstimatorKind kind, const EstimatorOptions& options, const std::vector<LogRecord>& records) {
  const Delayed d = delayEpoch(records, 60, 3);
  auto estimator = Estimator::create(kind, options);
  const std::vector<EpochResult> results = feed(*estimator, d.records);
  OfflineRunOptions run;
  run.estimators = {kind};
  const OfflineRun offline = runOffline(records, options, run);

  bool inserted = false;
  double gap = 0;
  int compared = 0;
  for (const EpochResult& r : results) {
    if (r.late) {
      EXPECT_TRUE(r.accepted() && r.inserted) << r.refusal->reason;
      EXPECT_EQ(r.time, d.late_time);
      EXPECT_TRUE(atTime(r.window, d.late_time)) << "the window holds the inserted state";
      EXPECT_EQ(r.newest.time, d.arrives_after) << "the newest state is re-estimated with it";
      inserted = true;
    }
    if (!inserted) continue;
    const StateEstimate* ref = atTime(offline.runs[0].realtime, r.newest.time);
    if (!ref) { ADD_FAILURE() << "no offline estimate at " << r.newest.time; continue; }
    gap = std::max(gap, (r.newest.state.head<3>() - ref->state.head<3>()).norm());
    ++compared;
  }
  EXPECT_TRUE(inserted);
  EXPECT_GT(compared, 50);
  return gap;
}

double insertionGap(EstimatorKind kind, const EstimatorOptions& options) {
  return insertionGap(kind, options, test::streamedRecords(test::simulatedDrive()));
}

TEST(LateEpochInsertion, FgoTcWithTheEpochInsertedAgreesWithTheOfflineRunWithinAMicrometre) {
  const double gap = insertionGap(EstimatorKind::FgoTc, gaussNewton(kBatch));
  RecordProperty("max_position_gap_m", fmt::format("{:.3g}", gap));
  EXPECT_LT(gap, 1e-6);
}

TEST(LateEpochInsertion, FgoLcWithTheFixInsertedAgreesWithTheOfflineRunWithinAMicrometre) {
  const double gap = insertionGap(EstimatorKind::FgoLc, gaussNewton(kBatch));
  RecordProperty("max_position_gap_m", fmt::format("{:.3g}", gap));
  EXPECT_LT(gap, 1e-6);
}

TEST(LateEpochInsertion, WithDefaultLevenbergMarquardtTheGapStaysWithinItsStoppingTolerance) {
  const double tc = insertionGap(EstimatorKind::FgoTc, withWindow(kBatch));
  const double lc = insertionGap(EstimatorKind::FgoLc, withWindow(kBatch));
  RecordProperty("fgo_tc_max_gap_m", fmt::format("{:.3g}", tc));
  RecordProperty("fgo_lc_max_gap_m", fmt::format("{:.3g}", lc));
  EXPECT_LT(tc, 1e-3);
  EXPECT_LT(lc, 1e-3);
}

// With the strapdown INS the late state splits the strapdown interval (preintegration, bias and
// clock random walks) in two, and the intervals after it are re-preintegrated at the rebuilt
// filtered estimates. Those come from the ES-EKF's prediction of the filtered covariance where the
// in-order run had the smoother's marginal, so the anchors (biases, gravitation) differ slightly;
// the preintegration's first-order bias correction leaves that well under a millimetre.
TEST(LateEpochInsertion, StrapdownFgoLcAndTcWithTheEpochInsertedAgreeWithTheOfflineRunWithinAMillimetre) {
  static const SimulatedLog log = simulate(test::noisyRawImu(150));
  for (EstimatorKind kind : {EstimatorKind::FgoLc, EstimatorKind::FgoTc}) {
    EstimatorOptions options = test::strapdownOptions();
    options.gnss.use_fix_covariance = true;
    options.smoother.window = Window::ofSeconds(10);
    options.smoother.backend = SmootherBackend::Reference;
    options.smoother.levenberg_marquardt = false;
    const double gap = insertionGap(kind, options, log.records);
    std::printf("%s strapdown: late insertion gap %.3g m\n", std::string(estimatorName(kind)).c_str(), gap);
    RecordProperty(std::string(estimatorName(kind)) + "_max_position_gap_m", fmt::format("{:.3g}", gap));
    EXPECT_LT(gap, 1e-3) << estimatorName(kind);
  }
}

TEST(LateEpochInsertion, EkfRefusesTheLateEpochAndStaysWhatItWasWithoutIt) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  const Delayed d = delayEpoch(records, 60, 3);
  auto ekf = Estimator::create(EstimatorKind::EkfTc, withWindow(kBatch));
  const std::vector<EpochResult> results = feed(*ekf, d.records);
  std::vector<LogRecord> without;
  for (const LogRecord& r : records)
    if (!(recordKind(r) == RecordKind::Gnss && recordTime(r) == d.late_time)) without.push_back(r);
  OfflineRunOptions run;
  run.estimators = {EstimatorKind::EkfTc};
  const OfflineRun offline = runOffline(without, withWindow(kBatch), run);
  std::vector<StateEstimate> accepted;
  int late = 0;
  for (const EpochResult& r : results) {
    if (r.late) {
      ++late;
      ASSERT_TRUE(r.refusal);
      EXPECT_EQ(r.refusal->code, RefusalCode::OutOfOrder);
      EXPECT_NE(r.refusal->reason.find("late"), std::string::npos) << r.refusal->reason;
    }
    if (r.accepted()) accepted.push_back(r.newest);
  }
  EXPECT_EQ(late, 1);
  ASSERT_EQ(accepted.size(), offline.runs[0].realtime.size());
  for (std::size_t i = 0; i < accepted.size(); ++i)
    ASSERT_EQ(std::memcmp(accepted[i].state.data(), offline.runs[0].realtime[i].state.data(),
                          sizeof(double) * accepted[i].state.size()), 0) << "epoch " << i;
}

// Epoch 60 arrives 10 s late into a 5 s window: refused, as late, once.
void expectRefusedAsOlderThanTheTail(const EstimatorOptions& options) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  const Delayed d = delayEpoch(records, 60, 10);
  auto fgo = Estimator::create(EstimatorKind::FgoTc, options);
  int late = 0;
  for (const EpochResult& r : feed(*fgo, d.records)) {
    if (!r.late) continue;
    ++late;
    ASSERT_TRUE(r.refusal);
    EXPECT_EQ(r.refusal->code, RefusalCode::OutOfOrder);
    EXPECT_NE(r.refusal->reason.find("older than the window's oldest state"), std::string::npos) << r.refusal->reason;
  }
  EXPECT_EQ(late, 1);
}

TEST(LateEpochInsertion, EpochOlderThanTheWindowTailIsRefusedAsLate) { expectRefusedAsOlderThanTheTail(withWindow(5)); }

// The incremental smoother (the default backend) inserts too; from then on its estimates stay
// within its own approximation (relinearisation threshold, partial back-substitution) of the
// in-order run with the same backend.
EstimatorOptions incremental(double window_s) {
  EstimatorOptions o;
  o.smoother.window = Window::ofSeconds(window_s);
  o.smoother.backend = SmootherBackend::Incremental;
  return o;
}

TEST(LateEpochInsertion, IncrementalSmootherInsertsAndStaysCloseToItsOwnInOrderRun) {
  ASSERT_EQ(EstimatorOptions{}.smoother.backend, SmootherBackend::Incremental) << "the default backend";
  for (EstimatorKind kind : {EstimatorKind::FgoTc, EstimatorKind::FgoLc}) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    for (double window : {kBatch, 30.0}) {
      const double gap = insertionGap(kind, incremental(window));
      RecordProperty(fmt::format("{}_window_{}_max_gap_m", estimatorName(kind), window), fmt::format("{:.3g}", gap));
      EXPECT_LT(gap, 1e-5) << "window " << window;
    }
  }
}

TEST(LateEpochInsertion, IncrementalSmootherRefusesAnEpochOlderThanTheWindowTail) {
  expectRefusedAsOlderThanTheTail(incremental(5));
}

TEST(WindowSmootherInsertion, StateOutsideTheWindowOrAtAnExistingKeyIsRefused) {
  WindowSmoother s(SmootherOptions{});
  const VecX x = VecX::Zero(9);
  s.addState(10, 10, x);
  s.addState(30, 30, x);
  EXPECT_THROW(s.insertState(5, 5, x), std::invalid_argument);
  EXPECT_THROW(s.insertState(40, 40, x), std::invalid_argument);
  EXPECT_THROW(s.insertState(30, 30, x), std::invalid_argument);
  EXPECT_THROW(s.insertState(20, 35, x), std::invalid_argument) << "its time must lie between its neighbours'";
  s.insertState(20, 20, x);
  EXPECT_EQ(s.activeKeys(), (std::vector<StateKey>{10, 20, 30}));
}

TEST(WindowSmootherInsertion, RemovingAFactorThatIsNotActiveIsRefused) {
  WindowSmoother s(SmootherOptions{});
  s.addState(10, 10, VecX::Zero(9));
  auto prior = std::make_shared<PriorFactor>(10, VecX::Zero(9), MatX::Identity(9, 9));
  s.addFactor(prior);
  EXPECT_EQ(s.activeFactorCount(), 1u);
  s.removeFactor(prior);
  EXPECT_EQ(s.activeFactorCount(), 0u);
  EXPECT_THROW(s.removeFactor(prior), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

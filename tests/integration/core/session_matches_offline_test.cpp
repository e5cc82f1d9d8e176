// VehicleSession fed a simulated log gives, for every estimator and epoch, bit for bit the offline
// runner's estimates: it hands the estimators the same calls in the same order (all IMU at or
// before t, then the epoch at t), whatever order the samples arrived in. Also: a window change
// applied between epochs equals the offline runner's window_changes at the same epoch, in the
// real-time estimates and in the final state of every epoch.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cstdio>
#include <map>
#include <random>

#include "server/vehicle_session.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"
#include "support/smoothed_states.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;

using test::sameBits;

// One sample as it reaches the session: which record, with which seq.
struct Arrival {
  const LogRecord* record;
  std::uint64_t seq;
};

using PerEstimator = std::map<EstimatorKind, std::vector<StateEstimate>>;

struct SessionRun {
  PerEstimator realtime;  // newest state of every accepted epoch
  PerEstimator final;     // factor graphs: states as they left the window, then those held at the end
};

// Feeds the arrivals, one per simulated millisecond of wall time, flushes at the end and finishes.
SessionRun runSession(VehicleSession& session, const std::vector<Arrival>& arrivals,
                      const std::function<void(std::size_t)>& before = {}) {
  SessionRun out;
  auto collect = [&](const SessionStep& step) {
    for (const EpochOutcome& e : step.epochs)
      for (const EstimatorOutcome& o : e.estimators) {
        if (o.result.accepted()) out.realtime[o.kind].push_back(o.result.newest);
        auto& final = out.final[o.kind];
        final.insert(final.end(), o.result.departed.begin(), o.result.departed.end());
      }
    EXPECT_TRUE(step.imu_rejections.empty());
  };
  WallClock::time_point now = WallClock::now();
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    if (before) before(i);
    now += 1ms;
    const LogRecord& r = *arrivals[i].record;
    std::optional<Refusal> refused;
    if (const auto* imu = std::get_if<ImuSample>(&r)) refused = session.addImu({arrivals[i].seq, *imu}, now);
    if (const auto* pr = std::get_if<PseudorangeEpoch>(&r)) refused = session.addEpoch({arrivals[i].seq, *pr}, now);
    if (const auto* fix = std::get_if<PositionFix>(&r)) refused = session.addEpoch({arrivals[i].seq, *fix}, now);
    EXPECT_FALSE(refused) << refused->reason;
    collect(session.step(now, false, false));
  }
  collect(session.step(now, true, true));
  for (const RetiredWindow& w : session.finish()) {
    auto& final = out.final[w.kind];
    final.insert(final.end(), w.states.begin(), w.states.end());
  }
  return out;
}

std::vector<Arrival> inLogOrder(const std::vector<LogRecord>& records) {
  std::vector<Arrival> out;
  std::uint64_t seq = 0;
  for (const LogRecord& r : records) out.push_back({&r, seq++});
  return out;
}

void expectBitwiseEqual(const std::vector<StateEstimate>& got, const std::vector<StateEstimate>& offline) {
  ASSERT_EQ(got.size(), offline.size());
  ASSERT_GT(got.size(), 100u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].time, offline[i].time) << "epoch " << i;
    ASSERT_TRUE(sameBits(got[i].state, offline[i].state)) << "epoch " << i;
  }
}

void expectBitwiseEqual(const PerEstimator& server, const OfflineRun& offline) {
  for (const EstimatorRun& run : offline.runs) {
    SCOPED_TRACE(std::string(estimatorName(run.kind)));
    ASSERT_TRUE(server.count(run.kind));
    expectBitwiseEqual(server.at(run.kind), run.realtime);
  }
}

SessionOptions sessionOptions(double window_s) {
  SessionOptions o;
  o.estimator.smoother.window = Window::ofSeconds(window_s);
  return o;
}

TEST(SessionMatchesOffline, InLogOrderEveryEstimatorAndEpochIsBitForBitTheOfflineRunners) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  SessionOptions options = sessionOptions(30);
  VehicleSession session("car", options);
  const auto server = runSession(session, inLogOrder(records));
  expectBitwiseEqual(server.realtime, runOffline(records, options.estimator, OfflineRunOptions{}));
}

TEST(SessionMatchesOffline, EpochsAheadOfTheirImuAndSwappedImuGiveTheSameResults) {
  // Each GNSS/FIX record arrives 40 IMU samples early, and IMU pairs are swapped: the topics'
  // relative order over DDS is not guaranteed, and samples from one writer may be reordered.
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  std::vector<Arrival> arrivals = inLogOrder(records);
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    if (recordKind(*arrivals[i].record) == RecordKind::Imu) continue;
    std::size_t j = i, moved = 0;
    while (j > 0 && moved < 40 && recordKind(*arrivals[j - 1].record) == RecordKind::Imu) {
      std::swap(arrivals[j - 1], arrivals[j]);
      --j;
      ++moved;
    }
  }
  for (std::size_t i = 1; i + 1 < arrivals.size(); i += 7)
    if (recordKind(*arrivals[i].record) == RecordKind::Imu && recordKind(*arrivals[i + 1].record) == RecordKind::Imu)
      std::swap(arrivals[i], arrivals[i + 1]);
  SessionOptions options = sessionOptions(30);
  options.alignment.reorder_window_s = 0.05;
  VehicleSession session("car", options);
  const auto server = runSession(session, arrivals);
  expectBitwiseEqual(server.realtime, runOffline(records, options.estimator, OfflineRunOptions{}));
}

TEST(SessionMatchesOffline, WindowChangeBetweenEpochsEqualsTheOfflineChangeAtThatEpoch) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  SessionOptions options = sessionOptions(30);
  options.estimators = {EstimatorKind::FgoTc};
  VehicleSession session("car", options);
  // Change to 5 s just before the 60th pseudorange epoch reaches the session.
  const std::vector<Arrival> arrivals = inLogOrder(records);
  int epochs_seen = 0;
  const auto server = runSession(session, arrivals, [&](std::size_t i) {
    if (recordKind(*arrivals[i].record) != RecordKind::Gnss) return;
    if (epochs_seen++ == 60) {
      const ControlOutcome out = session.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(5.0)});
      ASSERT_TRUE(out.ok) << out.reason;
      EXPECT_EQ(out.window, Window::ofSeconds(5.0));
    }
  });
  auto offlineWithChange = [&](std::vector<WindowChange> changes) {
    OfflineRunOptions run;
    run.estimators = {EstimatorKind::FgoTc};
    run.window_changes = std::move(changes);
    return runOffline(records, options.estimator, run).runs[0];
  };
  const EstimatorRun changed = offlineWithChange({{60, Window::ofSeconds(5)}});
  expectBitwiseEqual(server.realtime.at(EstimatorKind::FgoTc), changed.realtime);
  expectBitwiseEqual(server.final.at(EstimatorKind::FgoTc), changed.smoothed);
  // The final states tell the epoch of the change apart (the real-time estimates barely do):
  // one epoch later moves them by about 1 m, no change at all by about 12 m.
  const double late_shift = test::largestPositionShift(changed.smoothed, offlineWithChange({{61, Window::ofSeconds(5)}}).smoothed);
  const double none_shift = test::largestPositionShift(changed.smoothed, offlineWithChange({}).smoothed);
  EXPECT_GT(late_shift, 0.5) << "a change one epoch later moves the final states by only " << late_shift << " m";
  EXPECT_GT(none_shift, 5.0) << "the change moves the final states by only " << none_shift << " m";
  std::printf("final states moved by %.3f m (change one epoch later), %.3f m (no change)\n", late_shift, none_shift);
}

}  // namespace
}  // namespace canyon

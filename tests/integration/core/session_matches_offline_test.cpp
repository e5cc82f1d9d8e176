// VehicleSession fed a simulated log gives, for every estimator and epoch, bit for bit the offline
// runner's estimates: it hands the estimators the same calls in the same order (all IMU at or
// before t, then the epoch at t), whatever order the samples arrived in. Also: a window change
// applied between epochs equals the offline runner's window_changes at the same epoch.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <random>

#include "server/vehicle_session.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;

bool bitwiseEqual(const VecX& a, const VecX& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// One sample as it reaches the session: which record, with which seq.
struct Arrival {
  const LogRecord* record;
  std::uint64_t seq;
};

// Feeds the arrivals, one per simulated millisecond of wall time, and flushes at the end.
std::map<EstimatorKind, std::vector<StateEstimate>> runSession(VehicleSession& session,
                                                               const std::vector<Arrival>& arrivals,
                                                               const std::function<void(std::size_t)>& before = {}) {
  std::map<EstimatorKind, std::vector<StateEstimate>> out;
  auto collect = [&](const SessionStep& step) {
    for (const EpochOutcome& e : step.epochs)
      for (const EstimatorOutcome& o : e.estimators)
        if (o.result.accepted) out[o.kind].push_back(o.result.newest);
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
  return out;
}

std::vector<Arrival> inLogOrder(const std::vector<LogRecord>& records) {
  std::vector<Arrival> out;
  std::uint64_t seq = 0;
  for (const LogRecord& r : records) out.push_back({&r, seq++});
  return out;
}

void expectBitwiseEqual(const std::map<EstimatorKind, std::vector<StateEstimate>>& server, const OfflineRun& offline) {
  for (const EstimatorRun& run : offline.runs) {
    SCOPED_TRACE(std::string(estimatorName(run.kind)));
    ASSERT_TRUE(server.count(run.kind));
    const std::vector<StateEstimate>& got = server.at(run.kind);
    ASSERT_EQ(got.size(), run.realtime.size());
    ASSERT_GT(got.size(), 100u);
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i].time, run.realtime[i].time);
      ASSERT_TRUE(bitwiseEqual(got[i].state, run.realtime[i].state)) << "epoch " << i;
    }
  }
}

SessionOptions sessionOptions(double window_s) {
  SessionOptions o;
  o.estimator.smoother.window_s = window_s;
  return o;
}

TEST(SessionMatchesOffline, InLogOrderEveryEstimatorAndEpochIsBitForBitTheOfflineRunners) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  SessionOptions options = sessionOptions(30);
  VehicleSession session("car", options);
  const auto server = runSession(session, inLogOrder(records));
  expectBitwiseEqual(server, runOffline(records, options.estimator, OfflineRunOptions{}));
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
  expectBitwiseEqual(server, runOffline(records, options.estimator, OfflineRunOptions{}));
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
      const ControlOutcome out = session.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, 5.0});
      ASSERT_TRUE(out.ok) << out.reason;
      EXPECT_EQ(out.window_s, 5.0);
    }
  });
  OfflineRunOptions changed;
  changed.estimators = {EstimatorKind::FgoTc};
  changed.window_changes = {{60, 5.0}};
  expectBitwiseEqual(server, runOffline(records, options.estimator, changed));
  OfflineRunOptions unchanged;
  unchanged.estimators = {EstimatorKind::FgoTc};
  const OfflineRun without = runOffline(records, options.estimator, unchanged);
  EXPECT_FALSE(bitwiseEqual(server.at(EstimatorKind::FgoTc).back().state, without.runs[0].realtime.back().state))
      << "the change must have had an effect";
}

}  // namespace
}  // namespace canyon

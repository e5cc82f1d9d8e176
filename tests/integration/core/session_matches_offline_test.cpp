// VehicleSession fed a simulated log gives, for every estimator and epoch, bit for bit the offline
// runner's estimates: it hands the estimators the same calls in the same order (all IMU at or
// before t, then the epoch at t), whatever order the samples arrived in. Also: a window change
// applied between epochs equals the offline runner's window_changes at the same epoch, in the
// real-time estimates and in the final state of every epoch; so does a change to the adaptive
// window (canyon-offline --window-change N:adaptive), and a session whose config starts adaptive
// equals canyon-offline -w adaptive.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <set>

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
  // Factor graphs: each state's last departure (as it left the window, or held at the end), in
  // order of first departure: a window that grows back restores states that had left it, and
  // their second departure is final, as the offline runner keeps them.
  PerEstimator final;
  std::map<EstimatorKind, std::map<StateKey, std::size_t>> final_at;
  std::map<EstimatorKind, std::vector<Window>> windows;  // factor graphs: in force for each accepted epoch
  std::map<EstimatorKind, std::vector<bool>> adaptive;   // whether the adaptive policy chose it
  void depart(EstimatorKind kind, const StateEstimate& s) {
    std::vector<StateEstimate>& states = final[kind];
    const auto [at, fresh] = final_at[kind].try_emplace(s.key, states.size());
    if (fresh) states.push_back(s);
    else states[at->second] = s;
  }
};

// Feeds the arrivals, one per simulated millisecond of wall time, flushes at the end and finishes.
SessionRun runSession(VehicleSession& session, const std::vector<Arrival>& arrivals,
                      const std::function<void(std::size_t)>& before = {}) {
  SessionRun out;
  auto collect = [&](const SessionStep& step) {
    for (const EpochOutcome& e : step.epochs)
      for (const EstimatorOutcome& o : e.estimators) {
        if (o.result.accepted()) {
          out.realtime[o.kind].push_back(o.result.newest);
          if (o.window) out.windows[o.kind].push_back(*o.window);
          out.adaptive[o.kind].push_back(o.adaptive_window);
        }
        for (const StateEstimate& d : o.result.departed) out.depart(o.kind, d);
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
  for (const RetiredWindow& w : session.finish())
    for (const StateEstimate& held : w.states) out.depart(w.kind, held);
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

// The Status figures: each estimator's wall and CPU time per update, p50 <= p99 <= max, over the
// updates it made (not a timing test: no bound on the values, only what they must be).
TEST(SessionStatus, EveryEstimatorReportsWallAndCpuTimePerUpdateAsOrderedPercentiles) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  VehicleSession session("car", sessionOptions(30));
  runSession(session, inLogOrder(records));
  for (const EstimatorState& st : session.estimatorStates()) {
    SCOPED_TRACE(std::string(estimatorName(st.kind)));
    ASSERT_GT(st.updates, 100u);
    EXPECT_GT(st.latency_p50_s, 0);
    EXPECT_LE(st.latency_p50_s, st.latency_p99_s);
    EXPECT_LE(st.latency_p99_s, st.latency_max_s);
    EXPECT_GT(st.cpu_p50_s, 0);
    EXPECT_LE(st.cpu_p50_s, st.cpu_p99_s);
    EXPECT_LE(st.cpu_p99_s, st.cpu_max_s);
  }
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

// FGO-TC alone (30 s) fed the drive in log order, `order` given just before the `epoch`-th
// (0-based) pseudorange epoch reaches the session; `check` sees its outcome.
SessionRun runWithOrderBefore(const std::vector<LogRecord>& records, const SessionOptions& options, int epoch,
                              const ControlOrder& order, const std::function<void(const ControlOutcome&)>& check) {
  VehicleSession session("car", options);
  const std::vector<Arrival> arrivals = inLogOrder(records);
  int epochs_seen = 0;
  return runSession(session, arrivals, [&](std::size_t i) {
    if (recordKind(*arrivals[i].record) != RecordKind::Gnss || epochs_seen++ != epoch) return;
    check(session.control(order));
  });
}

SessionOptions fgoTcOnly() {
  SessionOptions options = sessionOptions(30);
  options.estimators = {EstimatorKind::FgoTc};
  return options;
}

TEST(SessionMatchesOffline, WindowChangeBetweenEpochsEqualsTheOfflineChangeAtThatEpoch) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  const SessionOptions options = fgoTcOnly();
  // Change to 5 s just before the 60th pseudorange epoch reaches the session.
  const auto server = runWithOrderBefore(records, options, 60,
                                         {ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(5.0)},
                                         [](const ControlOutcome& out) {
                                           ASSERT_TRUE(out.ok) << out.reason;
                                           EXPECT_EQ(out.window, Window::ofSeconds(5.0));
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

// Shorter than the default 5-30 s and unlike the fixed 30 s, so that the switch shows.
AdaptiveWindowOptions adaptiveBounds() {
  AdaptiveWindowOptions a;
  a.min_s = 4;
  a.max_s = 20;
  a.step_s = 4;
  return a;
}

EstimatorRun offlineFgoTc(const std::vector<LogRecord>& records, const SessionOptions& options, OfflineRunOptions run) {
  run.estimators = {EstimatorKind::FgoTc};
  return runOffline(records, options.estimator, run).runs[0];
}

TEST(SessionMatchesOffline, AdaptiveWindowOrderedBetweenEpochsEqualsTheOfflineChangeToAdaptiveAtThatEpoch) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  const SessionOptions options = fgoTcOnly();
  // Adaptive within 4-20 s just before the 40th pseudorange epoch reaches the session.
  const auto server = runWithOrderBefore(
      records, options, 40, {ControlCommand::SetWindow, EstimatorKind::FgoTc, std::nullopt, adaptiveBounds()},
      [](const ControlOutcome& out) {
        ASSERT_TRUE(out.ok) << out.reason;
        ASSERT_TRUE(out.adaptive);
        EXPECT_EQ(out.adaptive->min_s, 4);
        EXPECT_EQ(out.adaptive->max_s, 20);
        EXPECT_EQ(out.window, Window::ofSeconds(20)) << "the policy starts at its longest window";
      });
  OfflineRunOptions run;
  run.window_changes = {{40, Window::batch(), adaptiveBounds()}};  // canyon-offline --window-change 40:adaptive
  const EstimatorRun changed = offlineFgoTc(records, options, run);
  expectBitwiseEqual(server.realtime.at(EstimatorKind::FgoTc), changed.realtime);
  expectBitwiseEqual(server.final.at(EstimatorKind::FgoTc), changed.smoothed);
  const std::vector<Window>& windows = server.windows.at(EstimatorKind::FgoTc);
  ASSERT_EQ(windows, changed.windows);
  // Fixed before the order, the policy's choice after it, and the choice moved.
  const std::vector<bool>& adaptive = server.adaptive.at(EstimatorKind::FgoTc);
  ASSERT_EQ(adaptive.size(), windows.size());
  std::set<double> chosen;
  for (std::size_t i = 0; i < windows.size(); ++i) {
    EXPECT_EQ(adaptive[i], i >= 40) << "epoch " << i;
    if (i >= 40) chosen.insert(windows[i].seconds());
  }
  ASSERT_GT(chosen.size(), 1u) << "the policy never changed the window: the test would not tell it from 20 s";
  EXPECT_LE(*chosen.rbegin(), 20);
  EXPECT_GE(*chosen.begin(), 4);
  std::printf("adaptive windows chosen after the order: %zu lengths, %g s to %g s\n", chosen.size(), *chosen.begin(),
              *chosen.rbegin());
}

TEST(SessionMatchesOffline, AConfigThatStartsAdaptiveEqualsTheOfflineAdaptiveRun) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  SessionOptions options = fgoTcOnly();
  options.estimator.smoother.window = Window::ofSeconds(adaptiveBounds().max_s);  // as parseEstimatorConfig sets it
  options.window.adaptive = true;
  options.window.adaptive_window = adaptiveBounds();
  VehicleSession session("car", options);
  const EstimatorState state = session.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoTc)];
  ASSERT_TRUE(state.adaptive);
  EXPECT_EQ(state.adaptive->min_s, 4);
  const auto server = runSession(session, inLogOrder(records));
  OfflineRunOptions run;
  run.adaptive_window = adaptiveBounds();  // canyon-offline -w adaptive
  const EstimatorRun adaptive = offlineFgoTc(records, options, run);
  expectBitwiseEqual(server.realtime.at(EstimatorKind::FgoTc), adaptive.realtime);
  EXPECT_EQ(server.windows.at(EstimatorKind::FgoTc), adaptive.windows);
  for (bool a : server.adaptive.at(EstimatorKind::FgoTc)) EXPECT_TRUE(a);
}

}  // namespace
}  // namespace canyon

// The server over DDS against the offline runner on the same simulated log: every estimator's
// estimate at every epoch is bit for bit the offline runner's (the server makes the same estimator
// calls in the same order, and the wire carries doubles unchanged), and so is every state that
// leaves the window. A window change sent mid-stream is acknowledged with the window in force and
// the following epochs, and the final state of every epoch, equal the offline result with the same
// change at the same epoch (the final states move by metres when the change comes one epoch later).
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cstdio>
#include <map>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "server/estimator_codes.h"
#include "attitude_checks.h"
#include "final_states.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"
#include "support/smoothed_states.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

std::size_t totalRealtime(const OfflineRun& run) {
  std::size_t n = 0;
  for (const EstimatorRun& r : run.runs) n += r.realtime.size();
  return n;
}

// Estimates per estimator, in the order they were published.
std::map<EstimatorKind, std::vector<canyon_v1_Estimate>> byEstimator(std::vector<canyon_v1_Estimate> all) {
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  std::map<EstimatorKind, std::vector<canyon_v1_Estimate>> out;
  for (const canyon_v1_Estimate& e : all) out[*estimatorKindFromWire(e.estimator)].push_back(e);
  return out;
}

void expectSameAsOffline(const std::vector<canyon_v1_Estimate>& got, const EstimatorRun& run) {
  SCOPED_TRACE(std::string(estimatorName(run.kind)));
  ASSERT_EQ(got.size(), run.realtime.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].time_ns, run.realtime[i].time) << "epoch " << i;
    ASSERT_TRUE(sameBits(stateOf(got[i], couplingOf(run.kind)), run.realtime[i].state)) << "epoch " << i;
    for (int k = 0; k < 9; ++k)
      ASSERT_EQ(got[i].position_covariance[k], run.realtime[i].position_covariance(k / 3, k % 3)) << "epoch " << i;
    expectAttitudeOf(got[i], run.realtime[i], couplingOf(run.kind));
    if (::testing::Test::HasFailure()) return;
  }
}

class ServerEqualsOffline : public ServerTest {};

TEST_F(ServerEqualsOffline, EveryEstimatorAndEpochIsBitForBitTheOfflineRunners) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(30);
  const OfflineRun offline = runOffline(records, options, OfflineRunOptions{});

  startServer({"--window", "30"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_FinalState> finals(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && finals.waitForMatch(20s));
  LogStreamer streamer(participant(), qos(), streamOptions("car-offline"));
  ASSERT_TRUE(streamer.waitForServer());
  const StreamReport report = streamer.stream(records);
  ASSERT_TRUE(report.all_acknowledged) << report.error;
  EXPECT_EQ(report.unused, 0u);

  const auto all = collect<canyon_v1_Estimate>(
      estimates, [&](const auto& got) { return got.size() >= totalRealtime(offline); }, 30s);
  const auto per = byEstimator(all);
  for (const EstimatorRun& run : offline.runs) {
    ASSERT_TRUE(per.count(run.kind)) << estimatorName(run.kind);
    expectSameAsOffline(per.at(run.kind), run);
  }
  // States that left the 30 s window: their final values are the offline runner's.
  const auto departed = collect<canyon_v1_FinalState>(
      finals, [](const auto& got) { return got.size() >= 2 * 90; }, 10s);
  for (EstimatorKind kind : {EstimatorKind::FgoLc, EstimatorKind::FgoTc})
    EXPECT_GE(expectFinalStatesMatchSmoothed(departed, *offline.find(kind)), 90u) << estimatorName(kind);
  stopServer();
}

TEST_F(ServerEqualsOffline, WindowChangeMidStreamIsAcknowledgedAndEqualsTheOfflineChangeAtThatEpoch) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  constexpr std::size_t kChangeAt = 60;  // before the 61st GNSS epoch
  // Epochs each kind of estimator was offered before the change (the offline runner counts per
  // estimator).
  const EpochsBefore before = epochsBefore(records, kChangeAt);
  const GpsNanos change_time = before.time;
  const int pseudorange_before = before.pseudoranges, fixes_before = before.fixes;
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(30);

  startServer({"--window", "30"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_FinalState> finals(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && finals.waitForMatch(20s));
  ControlClient control(participant(), qos());
  ASSERT_TRUE(control.waitForServer(20s));
  LogStreamer streamer(participant(), qos(), streamOptions("car-window"));
  ASSERT_TRUE(streamer.waitForServer());
  std::optional<canyon_v1_ControlReply> reply;
  const StreamReport report = streamer.stream(records, {}, [&](std::size_t epoch) {
    if (epoch != kChangeAt) return;
    // Everything before the change has been processed; the change applies before the next epoch.
    ASSERT_TRUE(streamer.waitForAllAcks(30s));
    reply = control.request("car-window", canyon_v1_ESTIMATOR_ALL, wire::code(wire::Command::SetWindow), 10.0);
  });
  ASSERT_TRUE(report.all_acknowledged) << report.error;
  ASSERT_TRUE(reply) << "no reply to set_window";
  EXPECT_TRUE(reply->ok) << boundedView(reply->reason);
  EXPECT_EQ(reply->window_s, 10.0);
  EXPECT_FALSE(reply->batch);
  EXPECT_LT(reply->time_ns, change_time) << "the reply names the newest epoch processed before the change";

  OfflineRunOptions tc;
  tc.estimators = {EstimatorKind::EkfTc, EstimatorKind::FgoTc};
  tc.window_changes = {{pseudorange_before, Window::ofSeconds(10)}};
  OfflineRunOptions lc;
  lc.estimators = {EstimatorKind::EkfLc, EstimatorKind::FgoLc};
  lc.window_changes = {{fixes_before, Window::ofSeconds(10)}};
  const OfflineRun offline_tc = runOffline(records, options, tc);
  const OfflineRun offline_lc = runOffline(records, options, lc);
  const std::size_t expected = totalRealtime(offline_tc) + totalRealtime(offline_lc);
  const auto per = byEstimator(
      collect<canyon_v1_Estimate>(estimates, [&](const auto& got) { return got.size() >= expected; }, 30s));
  for (const OfflineRun* offline : {&offline_tc, &offline_lc})
    for (const EstimatorRun& run : offline->runs) {
      ASSERT_TRUE(per.count(run.kind));
      expectSameAsOffline(per.at(run.kind), run);
      if (isFactorGraph(run.kind)) {
        EXPECT_EQ(per.at(run.kind).back().window_s, 10.0) << "estimates carry the window in force";
        EXPECT_EQ(per.at(run.kind).front().window_s, 30.0);
      }
    }
  // Every epoch's final state (those that left the window, then those held at the stop).
  const std::size_t expected_finals =
      offline_tc.find(EstimatorKind::FgoTc)->smoothed.size() + offline_lc.find(EstimatorKind::FgoLc)->smoothed.size();
  auto departed = collect<canyon_v1_FinalState>(finals, [](const auto&) { return false; }, 1s);
  stopServer();
  const auto rest = collect<canyon_v1_FinalState>(
      finals, [&](const auto& more) { return departed.size() + more.size() >= expected_finals; }, 20s);
  departed.insert(departed.end(), rest.begin(), rest.end());
  for (const OfflineRun* offline : {&offline_tc, &offline_lc})
    for (const EstimatorRun& run : offline->runs) {
      if (isFactorGraph(run.kind)) {
        EXPECT_EQ(expectFinalStatesMatchSmoothed(departed, run), run.smoothed.size()) << estimatorName(run.kind);
      }
    }
  // The change had an effect the final states show, far beyond rounding: against no change, and
  // against the same change one epoch later (which the real-time estimates hardly tell apart).
  const auto& changed = offline_tc.find(EstimatorKind::FgoTc)->smoothed;
  tc.window_changes = {{pseudorange_before + 1, Window::ofSeconds(10)}};
  const double late_shift = largestPositionShift(changed, runOffline(records, options, tc).find(EstimatorKind::FgoTc)->smoothed);
  tc.window_changes = {};
  const double none_shift = largestPositionShift(changed, runOffline(records, options, tc).find(EstimatorKind::FgoTc)->smoothed);
  std::printf("fgo-tc final states moved by %.3f m (change one epoch later), %.3f m (no change)\n", late_shift, none_shift);
  EXPECT_GT(late_shift, 0.05) << "a change one epoch later moves the final states by only " << late_shift << " m";
  EXPECT_GT(none_shift, 1.0) << "the change moves the final states by only " << none_shift << " m";
}

}  // namespace
}  // namespace canyon::test

// The adaptive window over DDS: a set_window with bounds that break a rule is refused with the
// rule and changes nothing; a set_window adaptive mid-stream is acknowledged with the bounds and
// the window in force, the next Status shows them, and every estimate equals the offline runner's
// with the same change at the same epoch, flagged as chosen by the policy from that epoch on.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <set>
#include <string>

#include "idl/bounded_string.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"
#include "support/smoothed_states.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

// The newest FGO-TC row of the vehicle's Status samples that satisfies `done` (read while the
// sample's sequence is still loaned), or none before the timeout.
std::optional<canyon_v1_EstimatorStatus> fgoTcStatus(Reader<canyon_v1_Status>& reader, const std::string& vehicle,
                                                     const std::function<bool(const canyon_v1_EstimatorStatus&)>& done,
                                                     std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const SampleBatch<canyon_v1_Status> batch = reader.take(64, 50ms);
    for (const canyon_v1_Status& s : batch) {
      if (boundedView(s.vehicle_id) != vehicle) continue;
      for (std::uint32_t i = 0; i < s.estimators._length; ++i)
        if (s.estimators._buffer[i].estimator == canyon_v1_ESTIMATOR_FGO_TC && done(s.estimators._buffer[i]))
          return s.estimators._buffer[i];
    }
  }
  return std::nullopt;
}

class AdaptiveWindowOverDds : public ServerTest {};

TEST_F(AdaptiveWindowOverDds, SetWindowAdaptiveIsReportedAndEqualsTheOfflineAdaptiveChange) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  constexpr std::size_t kChangeAt = 40;
  const std::string vehicle = "car-adaptive";
  const EpochsBefore before = epochsBefore(records, kChangeAt);

  startServer({"--window", "30", "--estimators", "fgo-tc", "--status-period", "0.1"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_Status> status(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && status.waitForMatch(20s));
  ControlClient control(participant(), qos());
  ASSERT_TRUE(control.waitForServer(20s));
  LogStreamer streamer(participant(), qos(), streamOptions(vehicle));
  ASSERT_TRUE(streamer.waitForServer());
  std::optional<canyon_v1_ControlReply> bad, good;
  std::optional<canyon_v1_EstimatorStatus> shown;
  const StreamReport report = streamer.stream(records, {}, [&](std::size_t epoch) {
    if (epoch != kChangeAt) return;
    ASSERT_TRUE(streamer.waitForAllAcks(30s));
    bad = control.requestAdaptive(vehicle, canyon_v1_ESTIMATOR_FGO_TC, 20, 10);
    // 0: the server's smoother.adaptive_window.min_s (5 s by default).
    good = control.requestAdaptive(vehicle, canyon_v1_ESTIMATOR_FGO_TC, 0, 20);
    shown = fgoTcStatus(status, vehicle, [](const auto& e) { return e.adaptive_window; }, 10s);
  });
  ASSERT_TRUE(report.all_acknowledged) << report.error;

  ASSERT_TRUE(bad) << "no reply to the bad bounds";
  EXPECT_FALSE(bad->ok);
  EXPECT_NE(std::string(boundedView(bad->reason)).find("adaptive window: max_s 10 must be a number of seconds >= min_s 20"),
            std::string::npos)
      << boundedView(bad->reason);
  EXPECT_FALSE(bad->adaptive_window) << "nothing changed";
  EXPECT_EQ(bad->window_s, 30.0);

  ASSERT_TRUE(good) << "no reply to set_window adaptive";
  EXPECT_TRUE(good->ok) << boundedView(good->reason);
  EXPECT_TRUE(good->adaptive_window);
  EXPECT_EQ(good->adaptive_min_s, 5.0);
  EXPECT_EQ(good->adaptive_max_s, 20.0);
  EXPECT_EQ(good->window_s, 20.0) << "the policy starts at its longest window";

  ASSERT_TRUE(shown) << "no Status with the adaptive window";
  EXPECT_EQ(shown->adaptive_min_s, 5.0);
  EXPECT_EQ(shown->adaptive_max_s, 20.0);
  EXPECT_GE(shown->window_s, 5.0);
  EXPECT_LE(shown->window_s, 20.0);

  AdaptiveWindowOptions bounds;
  bounds.max_s = 20;
  OfflineRunOptions run;
  run.estimators = {EstimatorKind::FgoTc};
  run.window_changes = {{before.pseudoranges, Window::batch(), bounds}};
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(30);
  const EstimatorRun offline = runOffline(records, options, run).runs[0];

  auto got = collect<canyon_v1_Estimate>(
      estimates, [&](const auto& all) { return all.size() >= offline.realtime.size(); }, 30s,
      [&](const canyon_v1_Estimate& e) { return boundedView(e.vehicle_id) == vehicle; });
  std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  ASSERT_EQ(got.size(), offline.realtime.size());
  ASSERT_EQ(offline.windows.size(), got.size());
  std::set<double> chosen;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].time_ns, offline.realtime[i].time) << "epoch " << i;
    ASSERT_TRUE(sameBits(stateOf(got[i], Coupling::Tight), offline.realtime[i].state)) << "epoch " << i;
    ASSERT_EQ(got[i].window_s, offline.windows[i].seconds()) << "epoch " << i;
    const bool after = got[i].time_ns >= before.time;
    EXPECT_EQ(got[i].adaptive_window, after) << "epoch " << i;
    if (after) chosen.insert(got[i].window_s);
  }
  EXPECT_GT(chosen.size(), 1u) << "the policy never moved the window";
  std::printf("adaptive windows after the change: %zu lengths, %g s to %g s\n", chosen.size(), *chosen.begin(),
              *chosen.rbegin());
  stopServer();
}

}  // namespace
}  // namespace canyon::test

// The full loop over DDS with the real programs: canyon-server, canyon-record, a short simulated
// log streamed by canyon-replay, and a window change sent with canyon-ctl mid-stream. What must
// hold: the reply carries the new window, the next Status (published after the reply) shows it,
// and in the recording the FGO-TC estimates switch once from the old window to the new one, at an
// epoch after those that were published before the request, and the recorded final states are,
// exactly, the offline runner's smoothed states with the change before that epoch (the final
// states, unlike the real-time ones, move by metres when the change comes one epoch later).
// Loopback config, its own domain
// (client test domain + 1). Skips, saying why, when a program it needs is not built.
#include <gtest/gtest.h>

#include "solver/window.h"
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <filesystem>
#include <optional>

#include "child_process.h"
#include "idl/bounded_string.h"
#include "idl/dds.h"
#include "solver/evaluation/offline_run.h"
#include "solver/evaluation/recording_reader.h"
#include "solver/log/log_reader.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST(EndToEnd, CtlWindowChangeShowsInTheReplyTheNextStatusAndTheRecordedEstimates) {
#if !defined(CANYON_SERVER_EXE) || !defined(CANYON_REPLAY_EXE) || !defined(CANYON_SIM_EXE)
  GTEST_SKIP() << "needs canyon-server, canyon-replay and canyon-sim in this build (not all are built yet)";
#else
  const std::string work = test::freshDirectory("end_to_end");
  const std::string domain = std::to_string(test::clientTestDomain() + 1);
  constexpr double kOldWindow = 30, kNewWindow = 5;
  const auto sim = test::run(CANYON_SIM_EXE, {"-d", "60", "-o", work + "/sim.log"}, work + "/sim", 120s);
  ASSERT_EQ(sim.status, 0) << sim.err;

  Participant participant(static_cast<dds_domainid_t>(std::stoi(domain)));
  Reader<canyon_v1_Estimate> estimates(participant);
  Reader<canyon_v1_Status> statuses(participant);
  Reader<canyon_v1_ControlReply> replies(participant);

  test::ChildProcess server(CANYON_SERVER_EXE, {"--domain", domain, "--window", "30"}, work + "/server");
  test::ChildProcess recorder(CANYON_RECORD_EXE, {"-o", work + "/rec", "--domain", domain}, work + "/record");
  ASSERT_TRUE(estimates.waitForMatch(20s)) << "canyon-server did not come up: " << server.err();
  ASSERT_TRUE(replies.waitForMatch(20s));
  // Give canyon-record its readers before any estimate is published (bounded).
  for (int i = 0; i < 100 && recorder.running() && recorder.err().find("recording every vehicle") == std::string::npos; ++i)
    std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(recorder.running()) << recorder.err();
  std::this_thread::sleep_for(500ms);  // discovery of the recorder's readers by the server

  test::ChildProcess replay(CANYON_REPLAY_EXE, {work + "/sim.log", "--vehicle", "e2e-car", "--domain", domain, "--rate", "4", "--quiet"},
                            work + "/replay");

  // Wait (bounded) until FGO-TC has published 15 epochs, remembering the newest one seen.
  std::string vehicle;
  std::int64_t newest_before = -1;
  int fgo_tc_epochs = 0;
  const auto deadline = Clock::now() + 120s;
  while (fgo_tc_epochs < 15 && Clock::now() < deadline && replay.running()) {
    auto batch = estimates.take(64, 100ms);
    for (const auto& e : batch) {
      if (e.estimator != canyon_v1_ESTIMATOR_FGO_TC) continue;
      vehicle = std::string(boundedView(e.vehicle_id));
      newest_before = std::max<std::int64_t>(newest_before, e.time_ns);
      ++fgo_tc_epochs;
    }
  }
  ASSERT_EQ(fgo_tc_epochs, 15) << "replay: " << replay.err() << "\nserver: " << server.err();

  const auto ctl = test::run(CANYON_CTL_EXE,
                             {"--domain", domain, "--timeout", "20", "--vehicle", vehicle, "--estimator", "fgo-tc",
                              "set-window", "5", "--json"},
                             work + "/ctl");
  ASSERT_EQ(ctl.status, 0) << ctl.err << ctl.out;
  EXPECT_NE(ctl.out.find("\"window_s\":5,\"batch\":false"), std::string::npos) << ctl.out;

  // The reply as the server published it: its source time stamp orders it against statuses.
  std::optional<dds_time_t> reply_stamp;
  for (int i = 0; i < 50 && !reply_stamp; ++i) {
    auto batch = replies.take(16, 100ms);
    for (std::size_t k = 0; k < batch.size(); ++k)
      if (batch[k].command == canyon_v1_COMMAND_SET_WINDOW && batch[k].ok) reply_stamp = batch.info(k).source_timestamp;
  }
  ASSERT_TRUE(reply_stamp.has_value());

  // The next Status published after the reply shows the new window for fgo-tc.
  std::optional<double> next_status_window;
  const auto status_deadline = Clock::now() + 30s;
  while (!next_status_window && Clock::now() < status_deadline) {
    auto batch = statuses.take(16, 200ms);
    for (std::size_t k = 0; k < batch.size() && !next_status_window; ++k) {
      if (batch.info(k).source_timestamp <= *reply_stamp || boundedView(batch[k].vehicle_id) != vehicle) continue;
      for (std::uint32_t j = 0; j < batch[k].estimators._length; ++j)
        if (batch[k].estimators._buffer[j].estimator == canyon_v1_ESTIMATOR_FGO_TC)
          next_status_window = batch[k].estimators._buffer[j].window_s;
    }
  }
  ASSERT_TRUE(next_status_window.has_value()) << "no status after the reply";
  EXPECT_EQ(*next_status_window, kNewWindow);
  // canyon-ctl status shows it too (it reads the newest status, TRANSIENT_LOCAL).
  const auto shown = test::run(CANYON_CTL_EXE,
                               {"--domain", domain, "--timeout", "20", "--vehicle", vehicle, "--estimator", "fgo-tc",
                                "status", "--json"},
                               work + "/ctl_status");
  ASSERT_EQ(shown.status, 0) << shown.err;
  EXPECT_NE(shown.out.find("\"estimator\":\"fgo-tc\",\"enabled\":true,\"window_s\":5,\"batch\":false"),
            std::string::npos)
      << shown.out;

  const auto replayed = replay.wait(180s);
  ASSERT_TRUE(replayed.has_value()) << "canyon-replay did not finish";
  EXPECT_EQ(*replayed, 0) << replay.err();
  // The server first: at its stop it publishes the final states of its open windows (and waits
  // for the recorder's readers to acknowledge them).
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(60s).value_or(-1), 0) << server.err();
  std::this_thread::sleep_for(1s);  // the last outputs reach the recorder
  recorder.signal(SIGTERM);
  ASSERT_EQ(recorder.wait(30s).value_or(-1), 0) << recorder.err();

  // Recorded FGO-TC estimates: the old window up to the epochs seen before the request, then the
  // new one from a single switch on, to the end.
  const Recording rec = readRecording(work + "/rec");
  std::vector<const RecordedEstimate*> fgo_tc;
  for (const auto& e : rec.estimates)
    if (e.estimator == EstimatorKind::FgoTc && e.kind == EstimateRowKind::RealTime && e.vehicle_id == vehicle)
      fgo_tc.push_back(&e);
  std::sort(fgo_tc.begin(), fgo_tc.end(), [](auto* a, auto* b) { return a->time < b->time; });
  ASSERT_GT(fgo_tc.size(), 20u);
  std::optional<GpsNanos> switched_at;
  for (const RecordedEstimate* e : fgo_tc) {
    if (e->time <= newest_before) {
      EXPECT_EQ(e->window, Window::ofSeconds(kOldWindow)) << "epoch " << e->time << " was published before the request";
    } else if (e->window == Window::ofSeconds(kNewWindow) && !switched_at) {
      switched_at = e->time;
    }
    if (switched_at) {
      EXPECT_EQ(e->window, Window::ofSeconds(kNewWindow)) << "epoch " << e->time << " after the switch";
    }
  }
  ASSERT_TRUE(switched_at.has_value()) << "no recorded estimate carries the new window";
  EXPECT_EQ(fgo_tc.back()->window, Window::ofSeconds(kNewWindow));
  bool status_shows_it = false;
  for (const auto& s : rec.status)
    if (s.estimator == EstimatorKind::FgoTc && s.window == Window::ofSeconds(kNewWindow)) status_shows_it = true;
  EXPECT_TRUE(status_shows_it) << "status.csv never shows the new window";

  // The recorded final states against the offline runner with the change before the switch epoch.
  const Log log = readLogFile(work + "/sim.log");
  ASSERT_TRUE(log.issues.empty()) << describe(log.issues.front());
  int epochs_before = 0;
  for (const LogRecord& r : log.records)
    if (recordKind(r) == RecordKind::Gnss && recordTime(r) < *switched_at) ++epochs_before;
  auto offlineWithChangeBefore = [&](int epoch) {
    EstimatorOptions options;
    options.smoother.window = Window::ofSeconds(kOldWindow);
    OfflineRunOptions run;
    run.estimators = {EstimatorKind::FgoTc};
    run.window_changes = {{epoch, Window::ofSeconds(kNewWindow)}};
    return runOffline(log.records, options, run).runs[0].smoothed;
  };
  const std::vector<StateEstimate> smoothed = offlineWithChangeBefore(epochs_before);
  std::vector<const RecordedEstimate*> finals;
  for (const auto& e : rec.estimates)
    if (e.estimator == EstimatorKind::FgoTc && e.kind == EstimateRowKind::Final && e.vehicle_id == vehicle)
      finals.push_back(&e);
  std::sort(finals.begin(), finals.end(), [](auto* a, auto* b) { return a->time < b->time; });
  ASSERT_EQ(finals.size(), smoothed.size()) << "one final state per epoch";
  for (std::size_t i = 0; i < finals.size(); ++i) {
    ASSERT_EQ(finals[i]->time, smoothed[i].time) << "state " << i;
    ASSERT_TRUE(finals[i]->position == smoothed[i].state.head<3>()) << "state " << i << " at " << finals[i]->time;
    ASSERT_TRUE(finals[i]->velocity && *finals[i]->velocity == smoothed[i].state.segment<3>(3)) << "state " << i;
  }
  double shift = 0;  // how far the same change one epoch later moves them
  const std::vector<StateEstimate> later = offlineWithChangeBefore(epochs_before + 1);
  for (std::size_t i = 0; i < later.size() && i < smoothed.size(); ++i)
    shift = std::max(shift, (later[i].state.head<3>() - smoothed[i].state.head<3>()).norm());
  std::printf("fgo-tc final states: the change one epoch later would move them by %.3f m\n", shift);
  EXPECT_GT(shift, 1.0) << "a change one epoch later would move the final states by only " << shift << " m";
#endif
}

}  // namespace
}  // namespace canyon

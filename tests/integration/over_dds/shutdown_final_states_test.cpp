// At SIGTERM the server publishes what it owes: besides the states that left the window while
// streaming, a FinalState for every state still in a factor graph's window, so that a recorder
// holds exactly one final state per epoch, and these are bit for bit the offline runner's
// smoothed estimates (departed states, then the states held at the end of the log).
#include <gtest/gtest.h>

#include "solver/window.h"

#include "final_states.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

class ShutdownFinalStates : public ServerTest {};

TEST_F(ShutdownFinalStates, EveryEpochGetsExactlyOneFinalStateEqualToTheOfflineSmoothedEstimate) {
  startServer({"--window", "10"});
  Reader<canyon_v1_FinalState> finals(participant(), qos());
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(10);  // the server's
  const OfflineRun offline = runOffline(records, options, OfflineRunOptions{});
  ASSERT_TRUE(finals.waitForMatch(20s));
  LogStreamer streamer(participant(), qos(), streamOptions("car-shutdown"));
  ASSERT_TRUE(streamer.waitForServer());
  const StreamReport report = streamer.stream(records);
  ASSERT_TRUE(report.all_acknowledged) << report.error;

  // Before the stop: only the states that left the 10 s window.
  std::size_t expected = 0;
  for (EstimatorKind kind : {EstimatorKind::FgoLc, EstimatorKind::FgoTc}) expected += offline.find(kind)->smoothed.size();
  auto got = collect<canyon_v1_FinalState>(finals, [](const auto&) { return false; }, 2s);
  EXPECT_GT(got.size(), 0u);
  EXPECT_LT(got.size(), expected) << "states still in the window are not final before the stop";

  stopServer();  // SIGTERM; the server waits for this reader to acknowledge before it exits
  const auto rest = collect<canyon_v1_FinalState>(
      finals, [&](const auto& more) { return got.size() + more.size() >= expected; }, 20s);
  got.insert(got.end(), rest.begin(), rest.end());
  EXPECT_EQ(got.size(), expected);
  EXPECT_NE(serverLog().find("final states of open windows published"), std::string::npos);

  for (EstimatorKind kind : {EstimatorKind::FgoLc, EstimatorKind::FgoTc}) {
    const EstimatorRun& run = *offline.find(kind);
    // One per epoch the estimator used, none twice.
    ASSERT_EQ(run.smoothed.size(), run.realtime.size());
    EXPECT_EQ(expectFinalStatesMatchSmoothed(got, run), run.smoothed.size()) << estimatorName(kind);
  }
}

}  // namespace
}  // namespace canyon::test

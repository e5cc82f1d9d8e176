// The server's life: --help lists every option, bad configuration exits 2 with the reason, SIGTERM
// drains what arrived (an epoch still waiting for IMU is processed and acknowledged) and exits 0;
// vehicles past --max-vehicles get a diagnostic; canyon-replay without a server exits 4.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <thread>

#include "idl/bounded_string.h"
#include "idl/conversions/measurements.h"
#include "server_fixture.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

TEST(ServerProgram, HelpListsEveryOptionAndExitsZero) {
  const ProcessResult help = runProgram(CANYON_SERVER_EXE, {"--help"}, 30s);
  EXPECT_EQ(help.exit_code, 0);
  for (const char* flag : {"--config", "--estimator-config", "--domain", "--partition", "--server-id", "--estimators",
                           "--window", "--retention", "--set", "--max-vehicles", "--imu-hold", "--reorder-window",
                           "--status-period", "--shutdown-timeout", "--log-level", "--print-config", "Exit codes"})
    EXPECT_NE(help.output.find(flag), std::string::npos) << flag;
}

TEST(ServerProgram, BadConfigurationExitsTwoNamingTheProblem) {
  const ProcessResult window = runProgram(CANYON_SERVER_EXE, {"--window", "-3", "--print-config"}, 30s);
  EXPECT_EQ(window.exit_code, 2);
  EXPECT_NE(window.output.find("--window"), std::string::npos) << window.output;
  const ProcessResult key = runProgram(CANYON_SERVER_EXE, {"--set", "gnss.no_such_key=1", "--print-config"}, 30s);
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_NE(key.output.find("no_such_key"), std::string::npos) << key.output;
  const ProcessResult estimators = runProgram(CANYON_SERVER_EXE, {"--estimators", "ekf-lc,ukf", "--print-config"}, 30s);
  EXPECT_EQ(estimators.exit_code, 2);
  EXPECT_NE(estimators.output.find("unknown estimator 'ukf'"), std::string::npos) << estimators.output;
  const ProcessResult flag = runProgram(CANYON_SERVER_EXE, {"--no-such-flag"}, 30s);
  EXPECT_EQ(flag.exit_code, 2);
}

TEST(ServerProgram, PrintConfigShowsTheFlagsInForce) {
  const ProcessResult r = runProgram(CANYON_SERVER_EXE, {"--window", "batch", "--max-vehicles", "3", "--print-config"}, 30s);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("smoother.window batch"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max_vehicles: 3"), std::string::npos) << r.output;
}

TEST(ReplayProgram, WithoutAServerExitsFourAfterTheMatchTimeout) {
  const std::string path = scratchDirectory() + "/drive.log";
  writeSimulatedLog(simulatedDrive(), path);
  const ProcessResult r = runProgram(CANYON_REPLAY_EXE,
                                     {path, "--vehicle", "nobody", "--domain", std::to_string(integrationDomain()),
                                      "--partition", uniquePartition(), "--match-timeout", "1"},
                                     60s);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("no canyon-server"), std::string::npos) << r.output;
}

TEST(ReplayProgram, UnreadableLogExitsThree) {
  const std::string path = scratchDirectory() + "/empty.log";
  { std::ofstream(path) << ""; }
  // Its own domain and partition all the same: nothing it might publish can reach another test.
  const ProcessResult r = runProgram(CANYON_REPLAY_EXE,
                                     {path, "--vehicle", "x", "--domain", std::to_string(integrationDomain()),
                                      "--partition", uniquePartition(), "--match-timeout", "1"},
                                     60s);
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

class ServerLifecycle : public ServerTest {};

TEST_F(ServerLifecycle, StopProcessesTheEpochStillWaitingForImuAcknowledgesItAndExitsZero) {
  std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  // End the stream right after the FIX of epoch 20: that epoch waits for an IMU sample that never
  // comes, and with a 60 s hold only the shutdown will process it.
  std::size_t epochs = 0, cut = records.size();
  for (std::size_t i = 0; i < records.size(); ++i)
    if (recordKind(records[i]) == RecordKind::Fix && ++epochs == 21) { cut = i + 1; break; }
  records.resize(cut);
  const GpsNanos last = recordTime(records.back());

  startServer({"--window", "30", "--imu-hold", "60"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s));
  StreamOptions o = streamOptions("car-stop");
  o.ack_timeout = 2s;
  LogStreamer streamer(participant(), qos(), o);
  ASSERT_TRUE(streamer.waitForServer());
  const StreamReport report = streamer.stream(records);
  EXPECT_FALSE(report.all_acknowledged) << "the last epoch must still be waiting";
  EXPECT_EQ(streamer.acks().outstanding(), 2u) << "its pseudorange epoch and fix";

  std::thread stopper([&] { stopServer(); });
  const bool acked = streamer.waitForAllAcks(30s);
  stopper.join();
  EXPECT_TRUE(acked) << "the shutdown must process and acknowledge the waiting epoch";
  const auto got = collect<canyon_v1_Estimate>(
      estimates, [&](const auto& all) { return std::count_if(all.begin(), all.end(), [&](const auto& e) {
                                                return e.time_ns == last;
                                              }) == 4; },
      10s);
  EXPECT_EQ(std::count_if(got.begin(), got.end(), [&](const auto& e) { return e.time_ns == last; }), 4)
      << "all four estimators published the last epoch before the server exited";
}

TEST_F(ServerLifecycle, VehiclesPastTheLimitGetADiagnosticAndTheFirstIsStillServed) {
  startServer({"--max-vehicles", "1"});
  Reader<canyon_v1_Diagnostic> diagnostics(participant(), qos());
  Writer<canyon_v1_ImuSample> imu(participant(), qos());
  ASSERT_TRUE(diagnostics.waitForMatch(20s) && imu.waitForMatch(20s));
  ImuSample s;
  s.time = 1'000'000'000;
  imu.write(toWire(s, "first", 0));
  imu.write(toWire(s, "second", 0));
  s.time += 10'000'000;
  imu.write(toWire(s, "first", 1));
  const auto diags = collect<canyon_v1_Diagnostic>(diagnostics, [](const auto& got) { return !got.empty(); }, 10s);
  ASSERT_EQ(diags.size(), 1u);
  EXPECT_EQ(boundedView(diags[0].vehicle_id), "second");
  EXPECT_EQ(diags[0].code, canyon_v1_DIAGNOSTIC_LIMIT_REACHED);
  EXPECT_NE(std::string(boundedView(diags[0].reason)).find("max_vehicles"), std::string::npos);
  stopServer();
}

}  // namespace
}  // namespace canyon::test

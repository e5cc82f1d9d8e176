// canyon-replay streaming at 50 x real time (100 Hz IMU + 1 Hz GNSS) into the server: zero
// samples lost, counted by sequence numbers on both sides (the replay numbers every sample from 0;
// the server counts what it received and the gaps in seq, and reports both in Status).
#include <gtest/gtest.h>

#include "idl/bounded_string.h"
#include "server_fixture.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

class ReplayRate : public ServerTest {};

TEST_F(ReplayRate, FiftyTimesRealTimeLosesNoSample) {
  const SimulatedLog& log = simulatedDrive();
  std::uint64_t imu = 0, epochs = 0, fixes = 0;
  for (const LogRecord& r : log.records) {
    imu += recordKind(r) == RecordKind::Imu;
    epochs += recordKind(r) == RecordKind::Gnss;
    fixes += recordKind(r) == RecordKind::Fix;
  }
  const std::string path = scratchDirectory() + "/drive.log";
  writeSimulatedLog(log, path);

  startServer({"--window", "30"});
  Reader<canyon_v1_Status> status(participant(), qos());
  ASSERT_TRUE(status.waitForMatch(20s));
  const ProcessResult replay =
      runProgram(CANYON_REPLAY_EXE,
                 {path, "--vehicle", "car-50x", "--rate", "50", "--domain", std::to_string(integrationDomain()),
                  "--partition", partition(), "--match-timeout", "20", "--ack-timeout", "60"},
                 120s);
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("sent " + std::to_string(imu) + " IMU samples"), std::string::npos) << replay.output;

  // The server's own counts, from its Status (published every second and at shutdown).
  struct Counts {
    std::uint64_t imu, epochs, fixes, lost, rejected;
  };
  std::vector<Counts> seen;
  collect<canyon_v1_Status>(
      status,
      [&](const auto&) { return !seen.empty() && seen.back().imu == imu && seen.back().epochs == epochs; }, 20s,
      [&](const canyon_v1_Status& s) {
        if (boundedView(s.vehicle_id) != "car-50x") return false;
        seen.push_back({s.imu.received, s.pseudorange_epoch.received, s.position_fix.received,
                        s.imu.lost + s.pseudorange_epoch.lost + s.position_fix.lost,
                        s.imu.rejected + s.pseudorange_epoch.rejected + s.position_fix.rejected});
        return false;
      });
  ASSERT_FALSE(seen.empty()) << "no Status for the vehicle";
  EXPECT_EQ(seen.back().imu, imu);
  EXPECT_EQ(seen.back().epochs, epochs);
  EXPECT_EQ(seen.back().fixes, fixes);
  EXPECT_EQ(seen.back().lost, 0u);
  EXPECT_EQ(seen.back().rejected, 0u);
  stopServer();
}

}  // namespace
}  // namespace canyon::test

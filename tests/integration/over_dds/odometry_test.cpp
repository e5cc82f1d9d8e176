// Odometry over DDS: a drive streamed with its odometry gives, for every estimator and epoch, the
// offline runner's estimates with the same odometry, which differ from
// the estimates without it; a bad odometry sample gets its Diagnostic on the odometry topic, and
// the Status counts the samples. The aligner knows a vehicle sends odometry only from its first
// sample (a known limitation, docs/server.md), so the test lets the server see that sample before
// the first epoch. The positions are compared within 0.5 m.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <limits>
#include <map>

#include "idl/conversions/measurements.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"
#include "support/smoothed_states.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

constexpr char kVehicle[] = "car-odometry";

class Odometry : public ServerTest {};

TEST_F(Odometry, ServerUsesOdometryAsTheOfflineRunnerDoesAndDiagnosesBadSamples) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDriveWithOdometry());
  std::size_t odometry_samples = 0;
  for (const LogRecord& r : records) odometry_samples += std::holds_alternative<OdometrySample>(r);
  ASSERT_GT(odometry_samples, 1000u);
  std::vector<LogRecord> without;
  for (const LogRecord& r : records)
    if (!std::holds_alternative<OdometrySample>(r)) without.push_back(r);
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(30);
  const OfflineRun offline = runOffline(records, options, OfflineRunOptions{});
  const OfflineRun offline_without = runOffline(without, options, OfflineRunOptions{});

  startServer({"--window", "30"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_Diagnostic> diagnostics(participant(), qos());
  Reader<canyon_v1_Status> status(participant(), qos());
  Writer<canyon_v1_OdometrySample> bad_odometry(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && diagnostics.waitForMatch(20s) && status.waitForMatch(20s) &&
              bad_odometry.waitForMatch(20s));
  LogStreamer streamer(participant(), qos(), streamOptions(kVehicle));
  ASSERT_TRUE(streamer.waitForServer());
  // The aligner knows that a vehicle sends odometry from its first sample on (docs/server.md), and
  // topics are not ordered among themselves: the drive up to its first odometry sample goes first,
  // the rest once the server has counted that sample, so no epoch leaves before the stream is known.
  const auto first_odometry = std::find_if(records.begin(), records.end(), [](const LogRecord& r) {
    return std::holds_alternative<OdometrySample>(r);
  });
  const std::vector<LogRecord> head(records.begin(), first_odometry + 1), rest(first_odometry + 1, records.end());
  for (const LogRecord& r : head)
    ASSERT_TRUE(std::holds_alternative<ImuSample>(r) || std::holds_alternative<OdometrySample>(r))
        << "the drive has a GNSS epoch before its first odometry sample";
  const StreamReport head_report = streamer.stream(head);
  ASSERT_TRUE(head_report.error.empty()) << head_report.error;
  ASSERT_FALSE(collect<canyon_v1_Status>(
                   status, [&](const auto& all) { return !all.empty() && all.back().odometry.received >= 1; }, 15s)
                   .empty());
  const StreamReport report = streamer.stream(rest);
  ASSERT_TRUE(report.all_acknowledged) << report.error;
  EXPECT_EQ(head_report.odometry_sent + report.odometry_sent, odometry_samples);

  // After the stream: a sample stating no speed uncertainty, on its own writer (seq 0).
  OdometrySample bad = std::get<OdometrySample>(*std::find_if(
      records.rbegin(), records.rend(), [](const LogRecord& r) { return std::holds_alternative<OdometrySample>(r); }));
  bad.time += 1'000'000'000;
  bad.speed_variance = 0;
  bad_odometry.write(toWire(bad, kVehicle, 0));

  std::size_t expected = 0;
  for (const EstimatorRun& run : offline.runs) expected += run.realtime.size();
  const auto got = collect<canyon_v1_Estimate>(
      estimates, [&](const auto& all) { return all.size() >= expected; }, 30s);
  std::map<EstimatorKind, std::vector<canyon_v1_Estimate>> per;
  for (const canyon_v1_Estimate& e : got) per[*estimatorKindFromWire(e.estimator)].push_back(e);
  for (const EstimatorRun& run : offline.runs) {
    SCOPED_TRACE(std::string(estimatorName(run.kind)));
    auto& mine = per[run.kind];
    std::sort(mine.begin(), mine.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
    ASSERT_EQ(mine.size(), run.realtime.size());
    std::size_t differs_from_without = 0;
    const EstimatorRun& plain = *offline_without.find(run.kind);
    for (std::size_t i = 0; i < mine.size(); ++i) {
      ASSERT_EQ(mine[i].time_ns, run.realtime[i].time) << "epoch " << i;
      const VecX state = stateOf(mine[i], couplingOf(run.kind));
      ASSERT_LT((state.head<3>() - run.realtime[i].state.head<3>()).norm(), 0.5) << "epoch " << i;
      if (i < plain.realtime.size() && !sameBits(state, plain.realtime[i].state)) ++differs_from_without;
    }
    EXPECT_GT(differs_from_without, mine.size() / 2) << "odometry changed too few epochs";
  }

  // Only the bad sample is diagnosed on the odometry topic (epochs may have their own).
  const auto onOdometry = [](const std::vector<canyon_v1_Diagnostic>& all) {
    std::vector<canyon_v1_Diagnostic> out;
    for (const auto& d : all)
      if (std::string(d.topic) == topics::kOdometry) out.push_back(d);
    return out;
  };
  const auto diagnosed = onOdometry(collect<canyon_v1_Diagnostic>(
      diagnostics, [&](const auto& all) { return !onOdometry(all).empty(); }, 10s));
  ASSERT_EQ(diagnosed.size(), 1u);
  EXPECT_STREQ(diagnosed[0].topic, topics::kOdometry);
  EXPECT_EQ(diagnosed[0].code, canyon_v1_DIAGNOSTIC_INVALID_VALUE);
  EXPECT_EQ(diagnosed[0].time_ns, bad.time);
  EXPECT_NE(std::string(diagnosed[0].reason).find("speed_variance = 0"), std::string::npos) << diagnosed[0].reason;

  const auto statuses = collect<canyon_v1_Status>(
      status, [&](const auto& all) { return !all.empty() && all.back().odometry.received == odometry_samples + 1; }, 15s);
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().odometry.received, odometry_samples + 1);
  EXPECT_EQ(statuses.back().odometry.rejected, 1u);
  stopServer();
}

}  // namespace
}  // namespace canyon::test

// A bad-input corpus sent into a running server mid-stream: every case gets its Diagnostic (topic,
// vehicle, time or seq of the sample, the code) or, for control requests, a reply with ok = false
// and the reason; nothing stalls, and the server keeps estimating: afterwards every estimator
// still equals the offline runner bit for bit (no bad sample reached an estimator).
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/measurements.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

constexpr char kVehicle[] = "car-bad";

struct Expected {
  std::string what;
  const char* topic;
  std::int32_t code;
  GpsNanos time;
};

class BadInput : public ServerTest {};

TEST_F(BadInput, EveryCaseGetsItsDiagnosticAndTheServerKeepsEstimating) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(30);
  const OfflineRun offline = runOffline(records, options, OfflineRunOptions{});
  std::vector<const PseudorangeEpoch*> epochs;
  std::vector<const ImuSample*> imus;
  for (const LogRecord& r : records) {
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) epochs.push_back(e);
    if (const auto* i = std::get_if<ImuSample>(&r)) imus.push_back(i);
  }
  constexpr std::size_t kCorpusAt = 30;  // before the 31st epoch
  const GpsNanos t = epochs.at(kCorpusAt - 1)->time;  // newest epoch processed when the corpus comes

  startServer({"--window", "30"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_Diagnostic> diagnostics(participant(), qos());
  Reader<canyon_v1_Status> status(participant(), qos());
  Writer<canyon_v1_ImuSample> bad_imu(participant(), qos());
  Writer<canyon_v1_PseudorangeEpoch> bad_epochs(participant(), qos());
  Writer<canyon_v1_PositionFix> bad_fixes(participant(), qos());
  ControlClient control(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && diagnostics.waitForMatch(20s) && bad_imu.waitForMatch(20s) &&
              bad_epochs.waitForMatch(20s) && bad_fixes.waitForMatch(20s) && control.waitForServer(20s));
  LogStreamer streamer(participant(), qos(), streamOptions(kVehicle));
  ASSERT_TRUE(streamer.waitForServer());

  std::vector<Expected> expected;
  std::map<std::string, canyon_v1_ControlReply> replies;
  bool oversize_refused_by_dds = false;
  const StreamReport report = streamer.stream(records, {}, [&](std::size_t epoch) {
    if (epoch != kCorpusAt) return;
    ASSERT_TRUE(streamer.waitForAllAcks(30s));
    const ImuSample& imu = *imus.front();
    std::uint64_t imu_seq = 0, epoch_seq = 0, fix_seq = 0;

    ImuSample nan_imu = imu;
    nan_imu.time = t + 5'000'000;
    nan_imu.specific_force.x() = std::numeric_limits<double>::quiet_NaN();
    bad_imu.write(toWire(nan_imu, kVehicle, imu_seq++));
    expected.push_back({"NaN specific force", topics::kImu, canyon_v1_DIAGNOSTIC_INVALID_VALUE, nan_imu.time});

    ImuSample tilted = imu;
    tilted.time = t + 6'000'000;
    tilted.orientation = Eigen::Quaterniond(1.1, 0, 0, 0);  // norm 1.1
    bad_imu.write(toWire(tilted, kVehicle, imu_seq++));
    expected.push_back({"non-unit quaternion", topics::kImu, canyon_v1_DIAGNOSTIC_INVALID_VALUE, tilted.time});

    ImuSample backwards = imu;
    backwards.time = t - 2'000'000'000;  // two seconds before what was processed
    bad_imu.write(toWire(backwards, kVehicle, imu_seq++));
    expected.push_back({"IMU time going backwards", topics::kImu, canyon_v1_DIAGNOSTIC_OUT_OF_ORDER, backwards.time});

    auto unknown_system = toWire(*epochs.at(kCorpusAt), kVehicle, epoch_seq++);
    unknown_system->time_ns = t + 500'000'000;
    unknown_system->observations._buffer[0].system = 9;  // no such constellation
    bad_epochs.write(unknown_system);
    expected.push_back({"unknown system", topics::kPseudorangeEpoch, canyon_v1_DIAGNOSTIC_UNKNOWN_CODE,
                        t + 500'000'000});

    bad_epochs.write(toWire(*epochs.at(kCorpusAt - 1), kVehicle, epoch_seq++));
    expected.push_back({"duplicate epoch", topics::kPseudorangeEpoch, canyon_v1_DIAGNOSTIC_DUPLICATE, t});

    PositionFix nan_fix;
    nan_fix.time = t + 600'000'000;
    nan_fix.position = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    nan_fix.hdop = 1;
    bad_fixes.write(toWire(nan_fix, kVehicle, fix_seq++));
    expected.push_back({"NaN fix", topics::kPositionFix, canyon_v1_DIAGNOSTIC_INVALID_VALUE, nan_fix.time});

    // More observations than the wire's bound: the DDS serializer refuses it at the writer, so it
    // never reaches the server; if it did, the server would reject it with DIAGNOSTIC_BAD_COUNT.
    auto oversize = toWire(*epochs.at(kCorpusAt), kVehicle, epoch_seq);
    OwnedSample<canyon_v1_PseudorangeEpoch> big;
    std::memcpy(big->vehicle_id, oversize->vehicle_id, sizeof big->vehicle_id);
    big->time_ns = t + 700'000'000;
    big->seq = epoch_seq;
    allocateSequence(big->observations, canyon_v1_MAX_SATELLITES + 1);
    for (std::uint32_t i = 0; i < big->observations._length; ++i)
      big->observations._buffer[i] = oversize->observations._buffer[0];
    try {
      bad_epochs.write(big);
      ++epoch_seq;
      expected.push_back({"oversize epoch", topics::kPseudorangeEpoch, canyon_v1_DIAGNOSTIC_BAD_COUNT,
                          t + 700'000'000});
    } catch (const DdsError& e) {
      oversize_refused_by_dds = true;
    }

    ImuSample anonymous = imu;
    anonymous.time = t + 7'000'000;
    auto no_vehicle = toWire(anonymous, "x", 0);
    no_vehicle->vehicle_id[0] = '\0';
    bad_imu.write(no_vehicle);
    expected.push_back({"empty vehicle id", topics::kImu, canyon_v1_DIAGNOSTIC_BAD_VEHICLE_ID, anonymous.time});

    const std::uint8_t set = wire::code(wire::Command::SetWindow);
    const std::uint8_t fgo_tc = wire::code(wire::Estimator::FgoTc);
    if (auto r = control.request("no-such-car", fgo_tc, set, 10)) replies["unknown vehicle"] = *r;
    if (auto r = control.request(kVehicle, 7, set, 10)) replies["unknown estimator"] = *r;
    if (auto r = control.request(kVehicle, fgo_tc, 42)) replies["unknown command"] = *r;
    if (auto r = control.request(kVehicle, fgo_tc, set, -5)) replies["negative window"] = *r;
    if (auto r = control.request(kVehicle, wire::code(wire::Estimator::EkfTc), set, 10)) replies["filter window"] = *r;
  });
  ASSERT_TRUE(report.all_acknowledged) << report.error;

  // Control: refused with a reason that names the problem; nothing changed.
  const std::map<std::string, std::string> reason_says = {{"unknown vehicle", "unknown vehicle 'no-such-car'"},
                                                          {"unknown estimator", "unknown estimator code 7"},
                                                          {"unknown command", "unknown command code 42"},
                                                          {"negative window", "window_s -5"},
                                                          {"filter window", "ekf-tc is a filter"}};
  for (const auto& [what, text] : reason_says) {
    ASSERT_TRUE(replies.count(what)) << "no reply for " << what;
    EXPECT_FALSE(replies[what].ok) << what;
    EXPECT_NE(std::string(boundedView(replies[what].reason)).find(text), std::string::npos)
        << what << ": " << boundedView(replies[what].reason);
  }
  EXPECT_EQ(replies["negative window"].window_s, 30.0) << "the reply carries the window still in force";

  // Every sample case has its diagnostic.
  const auto diags = collect<canyon_v1_Diagnostic>(
      diagnostics, [&](const auto& got) { return got.size() >= expected.size() + reason_says.size(); }, 20s);
  for (const Expected& e : expected) {
    bool found = false;
    for (const canyon_v1_Diagnostic& d : diags)
      found = found || (boundedView(d.topic) == e.topic && d.code == e.code && d.time_ns == e.time);
    EXPECT_TRUE(found) << "no diagnostic for " << e.what;
  }
  int control_diagnostics = 0;
  for (const canyon_v1_Diagnostic& d : diags) {
    EXPECT_FALSE(std::string(boundedView(d.reason)).empty());
    if (boundedView(d.topic) == topics::kControlRequest) ++control_diagnostics;
  }
  EXPECT_EQ(control_diagnostics, static_cast<int>(reason_says.size()));
  if (oversize_refused_by_dds) RecordProperty("oversize", "refused by the DDS writer, never sent");

  // Estimation went on, untouched by the corpus.
  std::size_t expected_estimates = 0;
  for (const EstimatorRun& run : offline.runs) expected_estimates += run.realtime.size();
  auto all = collect<canyon_v1_Estimate>(
      estimates, [&](const auto& got) { return got.size() >= expected_estimates; }, 30s);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  for (const EstimatorRun& run : offline.runs) {
    std::vector<canyon_v1_Estimate> mine;
    for (const auto& e : all)
      if (e.estimator == wireEstimatorCode(run.kind)) mine.push_back(e);
    ASSERT_EQ(mine.size(), run.realtime.size()) << estimatorName(run.kind);
    for (std::size_t i = 0; i < mine.size(); ++i) {
      const VecX x = stateOf(mine[i], couplingOf(run.kind));
      ASSERT_EQ(std::memcmp(x.data(), run.realtime[i].state.data(), sizeof(double) * x.size()), 0)
          << estimatorName(run.kind) << " epoch " << i;
    }
  }

  // The counters say the same: per topic, the rejected samples of this vehicle, and no loss.
  const auto statuses = collect<canyon_v1_Status>(
      status,
      [](const auto& got) {
        return !got.empty() && got.back().imu.rejected >= 3 && got.back().position_fix.rejected >= 1;
      },
      10s, [](const canyon_v1_Status& s) { return boundedView(s.vehicle_id) == kVehicle; });
  ASSERT_FALSE(statuses.empty());
  const canyon_v1_Status& last = statuses.back();
  EXPECT_EQ(last.imu.rejected, 3u);
  EXPECT_EQ(last.pseudorange_epoch.rejected, oversize_refused_by_dds ? 2u : 3u);
  EXPECT_EQ(last.position_fix.rejected, 1u);
  EXPECT_EQ(last.imu.lost + last.pseudorange_epoch.lost + last.position_fix.lost, 0u);
  stopServer();
}

}  // namespace
}  // namespace canyon::test

// The strapdown INS over DDS (imu.mechanisation strapdown, the EKFs): every Estimate of an aligned
// vehicle carries the attitude and gyro bias of the offline runner's state at that epoch, bit for
// bit, with their variances; and the server's Status says per estimator that its INS is not
// aligned during the drive's initial rest and, once it is, since which epoch.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "attitude_checks.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"
#include "support/smoothed_states.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

constexpr EstimatorKind kFilters[] = {EstimatorKind::EkfLc, EstimatorKind::EkfTc};

// Distinct GNSS epoch times in stream order.
std::vector<GpsNanos> epochTimes(const std::vector<LogRecord>& records) {
  std::vector<GpsNanos> times;
  for (const LogRecord& r : records) {
    const RecordKind k = recordKind(r);
    if ((k == RecordKind::Gnss || k == RecordKind::Fix) && (times.empty() || recordTime(r) != times.back()))
      times.push_back(recordTime(r));
  }
  return times;
}

struct InsStatus {
  GpsNanos time = 0;
  std::map<EstimatorKind, canyon_v1_EstimatorStatus> estimators;  // no sequences inside: safe to copy
};

// Statuses until `done`; each is read while its batch still owns the estimator sequence.
std::vector<InsStatus> statuses(Reader<canyon_v1_Status>& reader, const std::function<bool(const InsStatus&)>& done,
                                std::chrono::milliseconds timeout) {
  std::vector<InsStatus> out;
  collect<canyon_v1_Status>(
      reader, [&](const auto&) { return !out.empty() && done(out.back()); }, timeout,
      [&](const canyon_v1_Status& s) {
        InsStatus st;
        st.time = s.time_ns;
        for (std::uint32_t i = 0; i < s.estimators._length; ++i)
          st.estimators[*estimatorKindFromWire(s.estimators._buffer[i].estimator)] = s.estimators._buffer[i];
        out.push_back(st);
        return false;
      });
  return out;
}

// A strapdown estimator's status: aligned since `since`, or not aligned (nullopt).
void expectInsStatus(const InsStatus& status, EstimatorKind kind, std::optional<GpsNanos> since) {
  SCOPED_TRACE(std::string(estimatorName(kind)));
  const auto it = status.estimators.find(kind);
  ASSERT_NE(it, status.estimators.end()) << "no status of this estimator";
  EXPECT_TRUE(it->second.strapdown);
  EXPECT_EQ(it->second.aligned, since.has_value());
  EXPECT_EQ(it->second.aligned_since_ns, since.value_or(0));
}

// Both filters compute their attitude and gyro-bias covariances.
void expectVariancesComputed(const canyon_v1_Estimate& got) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(got.attitude_variance[i], 0);
    EXPECT_GT(got.gyro_bias_variance[i], 0);
  }
}

class StrapdownOverDds : public ServerTest {};

TEST_F(StrapdownOverDds, AlignedEstimatesCarryTheOfflineAttitudeAndStatusSaysSinceWhenAligned) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  const std::vector<GpsNanos> epochs = epochTimes(records);
  EstimatorOptions options;
  options.imu.mechanisation = ImuMechanisation::Strapdown;
  OfflineRunOptions run_options;
  run_options.estimators = {std::begin(kFilters), std::end(kFilters)};
  const OfflineRun offline = runOffline(records, options, run_options);
  for (EstimatorKind k : kFilters) {
    ASSERT_GT(offline.find(k)->realtime.size(), 60u) << estimatorName(k) << ": the INS hardly aligned offline";
    ASSERT_FALSE(offline.find(k)->refused.empty()) << estimatorName(k) << ": nothing refused before alignment";
  }

  startServer({"--estimators", "ekf-lc,ekf-tc", "--set", "imu.mechanisation=strapdown", "--status-period", "0.1"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_Status> status(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && status.waitForMatch(20s));
  LogStreamer streamer(participant(), qos(), streamOptions("car-ins"));
  ASSERT_TRUE(streamer.waitForServer());
  // Three epochs into the initial rest: the status says strapdown, not aligned.
  constexpr std::size_t kDuringRest = 3;
  std::vector<InsStatus> during_rest;
  const StreamReport report = streamer.stream(records, {}, [&](std::size_t epoch) {
    if (epoch != kDuringRest) return;
    ASSERT_TRUE(streamer.waitForAllAcks(30s));
    during_rest = statuses(status, [&](const InsStatus& s) { return s.time >= epochs[kDuringRest - 1]; }, 10s);
  });
  ASSERT_TRUE(report.all_acknowledged) << report.error;
  ASSERT_FALSE(during_rest.empty());
  for (EstimatorKind k : kFilters) expectInsStatus(during_rest.back(), k, std::nullopt);
  // After the drive: aligned, since the first epoch the offline runner estimated.
  const auto after = statuses(status, [&](const InsStatus& s) { return s.time == epochs.back(); }, 10s);
  ASSERT_FALSE(after.empty());
  for (EstimatorKind k : kFilters) expectInsStatus(after.back(), k, offline.find(k)->realtime.front().time);

  std::size_t expected = 0;
  for (const EstimatorRun& r : offline.runs) expected += r.realtime.size();
  const auto all = collect<canyon_v1_Estimate>(estimates, [&](const auto& got) { return got.size() >= expected; }, 30s);
  std::map<EstimatorKind, std::vector<canyon_v1_Estimate>> per;
  for (const canyon_v1_Estimate& e : all) per[*estimatorKindFromWire(e.estimator)].push_back(e);
  for (const EstimatorRun& run : offline.runs) {
    SCOPED_TRACE(std::string(estimatorName(run.kind)));
    auto& got = per[run.kind];
    std::sort(got.begin(), got.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
    ASSERT_EQ(got.size(), run.realtime.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      SCOPED_TRACE("epoch " + std::to_string(i));
      ASSERT_EQ(got[i].time_ns, run.realtime[i].time);
      ASSERT_TRUE(sameBits(stateOf(got[i], couplingOf(run.kind)), run.realtime[i].state.head(
                                                                      StateLayout::dimension(couplingOf(run.kind)))));
      ASSERT_TRUE(got[i].has_attitude);
      expectAttitudeOf(got[i], run.realtime[i], couplingOf(run.kind));
      expectVariancesComputed(got[i]);
      if (HasFailure()) return;
    }
  }
  stopServer();
}

}  // namespace
}  // namespace canyon::test

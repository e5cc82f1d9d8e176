// A GNSS epoch that reaches the server after later epochs were processed: the factor graphs
// insert it where it belongs (from then on they agree with the offline runner that had it in its
// place, within a micrometre), the EKFs refuse it as late with a Diagnostic and stay bit for bit
// what they are without it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstring>

#include "idl/bounded_string.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

constexpr char kVehicle[] = "car-late";

class LateEpoch : public ServerTest {};

TEST_F(LateEpoch, FactorGraphInsertsItAndAgreesWithTheOfflineRunEkfRefusesIt) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  // The GNSS and FIX records of epoch 60 arrive after those of epoch 63.
  std::vector<GpsNanos> times;
  for (const LogRecord& r : records)
    if (recordKind(r) == RecordKind::Gnss) times.push_back(recordTime(r));
  const GpsNanos late = times.at(60), after = times.at(63);
  std::vector<LogRecord> delayed, held, without;
  for (const LogRecord& r : records) {
    const bool epoch_record = recordKind(r) == RecordKind::Gnss || recordKind(r) == RecordKind::Fix;
    if (epoch_record && recordTime(r) == late) {
      held.push_back(r);
      continue;
    }
    without.push_back(r);
    delayed.push_back(r);
    if (epoch_record && recordKind(r) == RecordKind::Fix && recordTime(r) == after)
      delayed.insert(delayed.end(), held.begin(), held.end());
  }
  // Batch (the default window): nothing is marginalised before the insertion. Gauss-Newton: it
  // converges to the optimum (see tests/integration/core/late_epoch_insertion_test.cpp for why
  // Levenberg-Marquardt's stopping point would hide the comparison).
  // The reference smoother: its insertion is what is held to 1e-6 m.
  EstimatorOptions batch;
  batch.smoother.levenberg_marquardt = false;
  batch.smoother.backend = SmootherBackend::Reference;
  const OfflineRun in_place = runOffline(records, batch, OfflineRunOptions{});
  const OfflineRun without_it = runOffline(without, batch, OfflineRunOptions{});

  startServer({"--window", "batch", "--set", "smoother.levenberg_marquardt=false", "--set",
               "smoother.backend=reference"});
  Reader<canyon_v1_Estimate> estimates(participant(), qos());
  Reader<canyon_v1_Diagnostic> diagnostics(participant(), qos());
  ASSERT_TRUE(estimates.waitForMatch(20s) && diagnostics.waitForMatch(20s));
  LogStreamer streamer(participant(), qos(), streamOptions(kVehicle));
  ASSERT_TRUE(streamer.waitForServer());
  const StreamReport report = streamer.stream(delayed, {}, [&](std::size_t epoch) {
    // Epoch index 63 is the late one in `delayed`: let the server finish epoch 63 first.
    if (epoch == 63) {
      ASSERT_TRUE(streamer.waitForAllAcks(30s));
    }
  });
  ASSERT_TRUE(report.all_acknowledged) << report.error;

  // One more estimate per factor graph: the re-estimate of the newest state with the late epoch.
  std::size_t expected = 0;
  for (const EstimatorRun& run : without_it.runs) expected += run.realtime.size() + (isFactorGraph(run.kind) ? 1 : 0);
  auto all = collect<canyon_v1_Estimate>(estimates, [&](const auto& got) { return got.size() >= expected; }, 30s);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
  for (EstimatorKind kind : kAllEstimators) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    std::vector<canyon_v1_Estimate> mine;
    for (const auto& e : all)
      if (e.estimator == wireEstimatorCode(kind)) mine.push_back(e);
    if (!isFactorGraph(kind)) {
      const EstimatorRun& ref = *without_it.find(kind);
      ASSERT_EQ(mine.size(), ref.realtime.size());
      for (std::size_t i = 0; i < mine.size(); ++i) {
        const VecX x = stateOf(mine[i], couplingOf(kind));
        ASSERT_EQ(std::memcmp(x.data(), ref.realtime[i].state.data(), sizeof(double) * x.size()), 0) << i;
      }
      continue;
    }
    // From the insertion on (the second estimate at `after`), within a micrometre of the offline
    // runner with the epoch in place.
    const EstimatorRun& ref = *in_place.find(kind);
    std::size_t first = 0;
    for (std::size_t i = 1; i < mine.size(); ++i)
      if (mine[i].time_ns == after && mine[i - 1].time_ns == after) first = i;
    ASSERT_GT(first, 0u) << "no re-estimate after the insertion";
    double gap = 0;
    int compared = 0;
    for (std::size_t i = first; i < mine.size(); ++i) {
      for (const StateEstimate& s : ref.realtime) {
        if (s.time != mine[i].time_ns) continue;
        gap = std::max(gap, (stateOf(mine[i], couplingOf(kind)).head<3>() - s.state.head<3>()).norm());
        ++compared;
      }
    }
    EXPECT_GT(compared, 50);
    EXPECT_LT(gap, 1e-6);
    RecordProperty(std::string(estimatorName(kind)) + "_max_gap_m", fmt::format("{:.3g}", gap));
  }
  const auto diags = collect<canyon_v1_Diagnostic>(diagnostics, [](const auto& got) { return got.size() >= 2; }, 10s);
  int ekf_late = 0;
  for (const auto& d : diags) {
    const std::string reason(boundedView(d.reason));
    EXPECT_EQ(d.code, canyon_v1_DIAGNOSTIC_OUT_OF_ORDER) << reason;
    EXPECT_EQ(d.time_ns, late);
    if (reason.rfind("ekf-", 0) == 0 && reason.find("late") != std::string::npos) ++ekf_late;
  }
  EXPECT_EQ(ekf_late, 2) << "ekf-lc and ekf-tc each report the late epoch";
  stopServer();
}

}  // namespace
}  // namespace canyon::test

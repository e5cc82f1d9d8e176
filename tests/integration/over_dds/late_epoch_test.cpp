// A GNSS epoch that reaches the server after later epochs were processed: the factor graphs
// insert it where it belongs (from then on they agree with the offline runner that had it in its
// place, within a micrometre), the EKFs refuse it as late with a Diagnostic and stay bit for bit
// what they are without it. With the default (incremental) smoother and a finite window: one
// inside the window is inserted, one older than the window's tail is refused by every estimator
// with a Diagnostic, and the server keeps estimating.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "idl/bounded_string.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/evaluation/offline_run.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

constexpr char kVehicle[] = "car-late";

// The records with the GNSS and FIX records of epoch `late` moved to just after those of epoch
// `after` (indices of GNSS epochs in the log), for each pair; and the log without the epochs in
// `dropped`.
struct Delays {
  std::vector<LogRecord> delayed;
  std::vector<LogRecord> without;
  std::vector<GpsNanos> times;  // of every GNSS epoch, in log order
};

bool epochRecord(const LogRecord& r) { return recordKind(r) == RecordKind::Gnss || recordKind(r) == RecordKind::Fix; }

Delays delayEpochs(const std::vector<LogRecord>& records, const std::vector<std::pair<int, int>>& late_after,
                   const std::vector<int>& dropped) {
  Delays d;
  for (const LogRecord& r : records)
    if (recordKind(r) == RecordKind::Gnss) d.times.push_back(recordTime(r));
  std::map<GpsNanos, GpsNanos> moved_to;  // late epoch time -> the epoch it follows
  for (const auto& [late, after] : late_after) moved_to[d.times.at(late)] = d.times.at(after);
  std::set<GpsNanos> drop;
  for (int i : dropped) drop.insert(d.times.at(i));
  std::map<GpsNanos, std::vector<LogRecord>> held;  // by the time of the epoch they follow
  for (const LogRecord& r : records) {
    const bool epoch = epochRecord(r);
    if (!(epoch && drop.count(recordTime(r)))) d.without.push_back(r);
    if (epoch && moved_to.count(recordTime(r))) {
      held[moved_to.at(recordTime(r))].push_back(r);
      continue;
    }
    d.delayed.push_back(r);
    if (epoch && recordKind(r) == RecordKind::Fix && held.count(recordTime(r)))
      d.delayed.insert(d.delayed.end(), held[recordTime(r)].begin(), held[recordTime(r)].end());
  }
  return d;
}

using Estimates = std::map<EstimatorKind, std::vector<canyon_v1_Estimate>>;

class LateEpoch : public ServerTest {
 protected:
  // Starts a server with `flags`, streams `delayed` waiting before each epoch index in
  // `wait_before` until the server acknowledged everything sent (so the epochs sent before the
  // late one are processed when it arrives), and collects `expected` estimates (per estimator, in
  // publication order) and `diagnostics` Diagnostics.
  Estimates streamAndCollect(const std::vector<std::string>& flags, const std::vector<LogRecord>& delayed,
                             const std::set<std::size_t>& wait_before, std::size_t expected, std::size_t diagnostics,
                             std::vector<canyon_v1_Diagnostic>& diags, StreamReport& report) {
    startServer(flags);
    Reader<canyon_v1_Estimate> estimates(participant(), qos());
    Reader<canyon_v1_Diagnostic> diagnostic_reader(participant(), qos());
    EXPECT_TRUE(estimates.waitForMatch(20s) && diagnostic_reader.waitForMatch(20s));
    LogStreamer streamer(participant(), qos(), streamOptions(kVehicle));
    EXPECT_TRUE(streamer.waitForServer());
    report = streamer.stream(delayed, {}, [&](std::size_t epoch) {
      if (wait_before.count(epoch)) EXPECT_TRUE(streamer.waitForAllAcks(30s));
    });
    EXPECT_TRUE(report.all_acknowledged) << report.error;
    auto all = collect<canyon_v1_Estimate>(estimates, [&](const auto& got) { return got.size() >= expected; }, 30s);
    EXPECT_EQ(all.size(), expected);
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.seq < b.seq; });
    Estimates out;
    for (const auto& e : all) out[*estimatorKindFromWire(e.estimator)].push_back(e);
    diags = collect<canyon_v1_Diagnostic>(
        diagnostic_reader, [&](const auto& got) { return got.size() >= diagnostics; }, 10s);
    return out;
  }
};

// A filter that refused the late epochs: bit for bit the offline run without them.
void expectBitwise(const std::vector<canyon_v1_Estimate>& mine, const EstimatorRun& ref) {
  ASSERT_EQ(mine.size(), ref.realtime.size());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const VecX x = stateOf(mine[i], couplingOf(ref.kind));
    ASSERT_EQ(std::memcmp(x.data(), ref.realtime[i].state.data(), sizeof(double) * x.size()), 0) << i;
  }
}

// A factor graph that inserted the epoch that arrived after the one at `after`: from the
// insertion on (the second estimate at `after`), the largest position gap to `ref`, the offline
// run with the epoch in place.
double gapFromInsertion(const std::vector<canyon_v1_Estimate>& mine, const EstimatorRun& ref, GpsNanos after) {
  std::size_t first = 0;
  for (std::size_t i = 1; i < mine.size(); ++i)
    if (mine[i].time_ns == after && mine[i - 1].time_ns == after) first = i;
  EXPECT_GT(first, 0u) << "no re-estimate after the insertion";
  if (first == 0) return std::numeric_limits<double>::infinity();
  double gap = 0;
  int compared = 0;
  for (std::size_t i = first; i < mine.size(); ++i) {
    for (const StateEstimate& s : ref.realtime) {
      if (s.time != mine[i].time_ns) continue;
      gap = std::max(gap, (stateOf(mine[i], couplingOf(ref.kind)).head<3>() - s.state.head<3>()).norm());
      ++compared;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(mine.size() - first)) << "every estimate has its offline counterpart";
  EXPECT_GT(compared, 50);
  return gap;
}

// Filters bit for bit `filters`; factor graphs from the insertion after the epoch at `after` on
// within `tolerance` of `graphs` (the largest gap is recorded as a test property).
void expectFiltersAndGraphs(const Estimates& got, const OfflineRun& filters, const OfflineRun& graphs, GpsNanos after,
                            double tolerance) {
  for (EstimatorKind kind : kAllEstimators) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    ASSERT_TRUE(got.count(kind));
    if (!isFactorGraph(kind)) {
      expectBitwise(got.at(kind), *filters.find(kind));
      continue;
    }
    const double gap = gapFromInsertion(got.at(kind), *graphs.find(kind), after);
    EXPECT_LT(gap, tolerance);
    ::testing::Test::RecordProperty(std::string(estimatorName(kind)) + "_max_gap_m", fmt::format("{:.3g}", gap));
  }
}

std::size_t estimatesOf(const OfflineRun& run) {
  std::size_t n = 0;
  for (const EstimatorRun& r : run.runs) n += r.realtime.size();
  return n;
}

TEST_F(LateEpoch, FactorGraphInsertsItAndAgreesWithTheOfflineRunEkfRefusesIt) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  // The GNSS and FIX records of epoch 60 arrive after those of epoch 63.
  const Delays d = delayEpochs(records, {{60, 63}}, {60});
  const GpsNanos late = d.times.at(60), after = d.times.at(63);
  // Batch (the default window): nothing is marginalised before the insertion. Gauss-Newton: it
  // converges to the optimum (see tests/integration/core/late_epoch_insertion_test.cpp for why
  // Levenberg-Marquardt's stopping point would hide the comparison).
  // The reference smoother: its insertion is what is held to 1e-6 m.
  EstimatorOptions batch;
  batch.smoother.levenberg_marquardt = false;
  batch.smoother.backend = SmootherBackend::Reference;
  const OfflineRun in_place = runOffline(records, batch, OfflineRunOptions{});
  const OfflineRun without_it = runOffline(d.without, batch, OfflineRunOptions{});

  // One more estimate per factor graph: the re-estimate of the newest state with the late epoch.
  std::vector<canyon_v1_Diagnostic> diags;
  StreamReport report;
  const Estimates got = streamAndCollect(
      {"--window", "batch", "--set", "smoother.levenberg_marquardt=false", "--set", "smoother.backend=reference"},
      d.delayed, {63}, estimatesOf(without_it) + 2, 2, diags, report);
  ASSERT_FALSE(HasFailure());
  expectFiltersAndGraphs(got, without_it, in_place, after, 1e-6);
  int ekf_late = 0;
  for (const auto& diag : diags) {
    const std::string reason(boundedView(diag.reason));
    EXPECT_EQ(diag.code, canyon_v1_DIAGNOSTIC_OUT_OF_ORDER) << reason;
    EXPECT_EQ(diag.time_ns, late);
    if (reason.rfind("ekf-", 0) == 0 && reason.find("late") != std::string::npos) ++ekf_late;
  }
  EXPECT_EQ(ekf_late, 2) << "ekf-lc and ekf-tc each report the late epoch";
  stopServer();
}

TEST_F(LateEpoch, DefaultSmootherInsertsOneInsideTheWindowAndRefusesOneOlderThanItsTail) {
  const std::vector<LogRecord> records = streamedRecords(simulatedDrive());
  // Window 10 s: epoch 60 arrives 3 s late (inside), epoch 80 15 s late (older than the tail).
  const Delays d = delayEpochs(records, {{60, 63}, {80, 95}}, {80});
  const Delays neither = delayEpochs(records, {}, {60, 80});
  const GpsNanos inside = d.times.at(60), outside = d.times.at(80), after = d.times.at(63);
  EstimatorOptions options;  // the defaults: incremental smoother, Levenberg-Marquardt
  options.smoother.window = Window::ofSeconds(10);
  ASSERT_EQ(options.smoother.backend, SmootherBackend::Incremental);
  const OfflineRun in_place = runOffline(d.without, options, OfflineRunOptions{});  // 60 in place, no 80
  const OfflineRun filters = runOffline(neither.without, options, OfflineRunOptions{});

  // Factor graphs: the epochs in order but 60 and 80, plus the re-estimate at the insertion (as
  // many as the offline run with 60 in place); filters: neither.
  std::size_t expected = 0;
  for (EstimatorKind kind : kAllEstimators)
    expected += (isFactorGraph(kind) ? in_place : filters).find(kind)->realtime.size();
  std::vector<canyon_v1_Diagnostic> diags;
  StreamReport report;
  const Estimates got = streamAndCollect({"--window", "10"}, d.delayed, {63, 95}, expected, 6, diags, report);
  ASSERT_FALSE(HasFailure());
  EXPECT_EQ(report.unused, 2u) << "epoch 80's pseudoranges and fix were used by no estimator";
  // The incremental smoother's own approximations (relinearisation threshold, partial
  // back-substitution) separate it from the in-order run by micrometres.
  expectFiltersAndGraphs(got, filters, in_place, after, 1e-5);
  for (EstimatorKind kind : kAllEstimators)
    if (got.count(kind))
      EXPECT_EQ(got.at(kind).back().time_ns, d.times.back()) << estimatorName(kind) << " estimated to the end of the log";
  // Epoch 60: the two filters say late. Epoch 80: all four, the factor graphs naming the tail.
  std::map<GpsNanos, int> late_filters, beyond_tail;
  for (const auto& diag : diags) {
    const std::string reason(boundedView(diag.reason));
    SCOPED_TRACE(reason);
    EXPECT_EQ(diag.code, canyon_v1_DIAGNOSTIC_OUT_OF_ORDER);
    EXPECT_TRUE(diag.time_ns == inside || diag.time_ns == outside);
    if (reason.rfind("ekf-", 0) == 0) ++late_filters[diag.time_ns];
    if (reason.rfind("fgo-", 0) == 0 && reason.find("older than the window's oldest state") != std::string::npos)
      ++beyond_tail[diag.time_ns];
  }
  EXPECT_EQ(diags.size(), 6u);
  EXPECT_EQ(late_filters[inside], 2);
  EXPECT_EQ(late_filters[outside], 2);
  EXPECT_EQ(beyond_tail[inside], 0) << "inside the window: inserted, no diagnostic";
  EXPECT_EQ(beyond_tail[outside], 2) << "fgo-lc and fgo-tc refuse the epoch older than the tail";
  stopServer();
}

}  // namespace
}  // namespace canyon::test

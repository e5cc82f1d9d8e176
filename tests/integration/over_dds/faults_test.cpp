// Degenerate data end to end over DDS: a simulated drive with six faults injected
// (solver/log/log_faults.h) streams into a real canyon-server. The server stays up and keeps
// answering Status, publishes nothing non-finite, flags the estimates of the faulted spans as
// degraded where an estimator can tell, refuses the time stamps from the future with Diagnostics
// (and the real samples after them still count), and after each fault its 2D error returns to
// within a stated bound of the clean drive's (run offline) within a stated settling time.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include "idl/bounded_string.h"
#include "server/estimator_codes.h"
#include "server_fixture.h"
#include "solver/estimation/degraded.h"
#include "solver/evaluation/error_statistics.h"
#include "solver/evaluation/offline_run.h"
#include "solver/log/log_faults.h"
#include "support/simulated_drive.h"

namespace canyon::test {
namespace {

using namespace std::chrono_literals;

constexpr char kVehicle[] = "car-faults";
constexpr double kDriveS = 400;

// The faults, in seconds after the log's first record, one after the other with clean data
// between, each with the time its estimates may take to settle after it ends. Settling: the
// filters forget a position or velocity offset over some ten epochs (15 s). After the 30 s gap the
// prediction is some tens of metres off, and the EKF's consistency check, seeing large
// innovations, excludes another set of the canyon's NLOS signals than the clean run does for a
// while (here up to 30 s; the clean run with the check has excursions of 65 m itself).
struct Planned {
  LogFault fault;
  double settle_s;
};
const std::vector<Planned> kPlan = {
    {{FaultKind::FutureStamps, 5, 20}, 0},     // [5, 25): changes no estimate at all
    {{FaultKind::FewSatellites, 30, 120}, 15}, // [30, 150): 0-3 satellites for two minutes
    {{FaultKind::ClockJump, 170, 0}, 15},      // +1 ms from 170 s to the end
    {{FaultKind::SatelliteError, 190, 30}, 15},// [190, 220)
    {{FaultKind::StuckImuAxis, 245, 20}, 15},  // [245, 265)
    {{FaultKind::Gap, 295, 30}, 30},           // [295, 325): nothing on any topic
};

std::vector<LogFault> faults() {
  std::vector<LogFault> out;
  for (const Planned& p : kPlan) out.push_back(p.fault);
  return out;
}

// From the end of the settling until the next fault starts (at most kCheckS), the 2D error may
// exceed the clean drive's at the same epoch by at most this much. Why this bound: the clean
// drive's own errors are 10-55 m (urban canyon multipath and NLOS; 2D 95 % about 37 m), so 20 m
// is within the clean run's spread; a fault that is really over leaves a state some metres off
// the clean one, which the following epochs pull back, while a stuck estimator is far beyond it
// (the receiver clock jump not taken out: EKF-TC 35 km, FGO-TC 570 m above the clean run).
constexpr double kRecoveryBoundM = 20;
constexpr double kCheckS = 15;

struct Collected {
  std::vector<canyon_v1_Estimate> estimates;
  std::vector<canyon_v1_Diagnostic> diagnostics;
  std::size_t statuses = 0;
  GpsNanos newest_status = 0;
  std::size_t windows = 0;
  std::vector<std::string> non_finite;  // what held a non-finite value
};

template <std::size_t N>
bool finite(const double (&values)[N]) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

bool finite(const canyon_v1_Estimate& e) {
  return finite(e.position) && finite(e.velocity) && std::isfinite(e.latitude_deg) &&
         std::isfinite(e.longitude_deg) && std::isfinite(e.height_m) && finite(e.accel_bias) &&
         finite(e.clock_bias_m) && std::isfinite(e.clock_drift_mps) && finite(e.position_covariance) &&
         finite(e.attitude_wxyz) && finite(e.roll_pitch_yaw_rad) && finite(e.attitude_variance) &&
         finite(e.gyro_bias) && finite(e.gyro_bias_variance) && std::isfinite(e.window_s);
}

bool finite(const canyon_v1_WindowState& w) {
  return finite(w.position) && finite(w.velocity) && finite(w.accel_bias) && finite(w.clock_bias_m) &&
         std::isfinite(w.clock_drift_mps) && finite(w.position_variance) && finite(w.velocity_variance) &&
         finite(w.clock_variance) && finite(w.attitude_wxyz) && finite(w.roll_pitch_yaw_rad) &&
         finite(w.attitude_variance) && finite(w.gyro_bias) && finite(w.gyro_bias_variance);
}

// Takes every output while the stream runs, so that no reader's history fills.
class OutputCollector {
 public:
  OutputCollector(const Participant& p, const QosOptions& qos)
      : estimates_(p, qos), windows_(p, qos), diagnostics_(p, qos), status_(p, qos) {}
  bool matched() { return estimates_.waitForMatch(20s) && windows_.waitForMatch(20s) &&
                          diagnostics_.waitForMatch(20s) && status_.waitForMatch(20s); }
  void start() { thread_ = std::thread([this] { while (!stop_) takeAll(50ms); }); }
  // Stops after `linger` more of taking.
  Collected finish(std::chrono::milliseconds linger) {
    std::this_thread::sleep_for(linger);
    stop_ = true;
    thread_.join();
    takeAll(0ms);
    return std::move(out_);
  }
  std::size_t statuses() {
    std::lock_guard lock(mutex_);
    return out_.statuses;
  }

 private:
  void takeAll(std::chrono::milliseconds wait) {
    auto e = estimates_.take(512, wait);
    auto w = windows_.take(64, 0ms);
    auto d = diagnostics_.take(512, 0ms);
    auto s = status_.take(64, 0ms);
    std::lock_guard lock(mutex_);
    for (const canyon_v1_Estimate& x : e) {
      if (!finite(x)) out_.non_finite.push_back(fmt::format("Estimate at {} ns", x.time_ns));
      out_.estimates.push_back(x);
    }
    for (const canyon_v1_SmoothedWindow& x : w) {
      ++out_.windows;
      for (std::uint32_t i = 0; i < x.states._length; ++i)
        if (!finite(x.states._buffer[i]))
          out_.non_finite.push_back(fmt::format("SmoothedWindow state at {} ns", x.states._buffer[i].time_ns));
    }
    for (const canyon_v1_Diagnostic& x : d) out_.diagnostics.push_back(x);
    for (const canyon_v1_Status& x : s)
      if (boundedView(x.vehicle_id) == kVehicle) {
        ++out_.statuses;
        out_.newest_status = std::max<GpsNanos>(out_.newest_status, x.time_ns);
      }
  }

  Reader<canyon_v1_Estimate> estimates_;
  Reader<canyon_v1_SmoothedWindow> windows_;
  Reader<canyon_v1_Diagnostic> diagnostics_;
  Reader<canyon_v1_Status> status_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  Collected out_;
};

double seconds(GpsNanos t, GpsNanos first) { return toSeconds(t - first); }

// 2D error against the truth, by epoch time.
std::map<GpsNanos, double> errorsOf(const std::vector<TimedPosition>& positions, const std::vector<GroundTruth>& truth) {
  std::map<GpsNanos, double> out;
  for (const EpochError& e : horizontalErrors(positions, truth)) out[e.time] = e.horizontal;
  return out;
}

class FaultsOverDds : public ServerTest {};

TEST_F(FaultsOverDds, ServerRidesThroughDegenerateDataAndReturnsToTheCleanError) {
  const SimulatedLog log = simulateDrive(kDriveS);
  const std::vector<LogRecord> clean = streamedRecords(log);
  const std::vector<LogRecord> faulted = injectFaults(clean, faults());
  const GpsNanos first = recordTime(clean.front());
  const auto at = [&](double s) { return first + fromSeconds(s); };
  std::size_t future_sent = 0;
  for (const LogRecord& r : faulted) future_sent += recordTime(r) > at(kDriveS + 3600);
  ASSERT_GT(future_sent, 200u);

  EstimatorOptions options;
  options.smoother.window = Window::ofSeconds(30);
  options.ekf_consistency.enabled = true;  // so that the EKFs can tell a satellite 500 m off
  std::map<EstimatorKind, std::map<GpsNanos, std::uint32_t>> clean_degraded;
  const OfflineRun reference = runOffline(log.records, options, OfflineRunOptions{},  // with the truth
                                          [&](EstimatorKind kind, const EpochResult& r) {
                                            if (r.accepted()) clean_degraded[kind][r.time] = r.degraded;
                                          });
  ASSERT_GT(reference.truth.size(), 300u);

  // At info the log leaves out the 240 Diagnostics of the future stamps (the test reads them).
  startServer({"--window", "30", "--set", "ekf_consistency.enabled=true", "--status-period", "0.2", "--log-level", "info"});
  OutputCollector collector(participant(), qos());
  ASSERT_TRUE(collector.matched());
  collector.start();
  LogStreamer streamer(participant(), qos(), streamOptions(kVehicle));
  ASSERT_TRUE(streamer.waitForServer());
  const StreamReport report = streamer.stream(faulted);
  ASSERT_TRUE(report.all_acknowledged) << report.error;
  Collected got = collector.finish(2s);
  std::fprintf(stderr, "streamed %zu records (%zu from the future) in %.1f s\n", faulted.size(), future_sent,
               report.wall_seconds);

  // Up all along, answering Status up to the last epoch, and nothing non-finite published.
  EXPECT_GT(got.statuses, 5u);
  EXPECT_GE(got.newest_status, at(kDriveS - 1));
  EXPECT_TRUE(got.non_finite.empty()) << got.non_finite.size() << " non-finite, first " << got.non_finite.front();
  EXPECT_GT(got.windows, 0u);

  // Every time stamp from the future refused with its Diagnostic; none reached an estimator.
  std::size_t future_refused = 0;
  for (const canyon_v1_Diagnostic& d : got.diagnostics)
    future_refused += std::string(boundedView(d.reason)).find("from the future") != std::string::npos;
  EXPECT_EQ(future_refused, future_sent);
  for (const canyon_v1_Estimate& e : got.estimates) ASSERT_LT(e.time_ns, at(kDriveS + 1)) << "a future epoch was used";

  std::map<EstimatorKind, std::map<GpsNanos, canyon_v1_Estimate>> per;
  for (const canyon_v1_Estimate& e : got.estimates) per[*estimatorKindFromWire(e.estimator)][e.time_ns] = e;
  ASSERT_EQ(per.size(), 4u);
  const auto has = [](const canyon_v1_Estimate& e, std::uint32_t bit) {
    EXPECT_EQ(e.degraded, e.degraded_reasons != 0);
    return (e.degraded_reasons & bit) != 0;
  };

  for (auto& [kind, estimates] : per) {
    SCOPED_TRACE(std::string(estimatorName(kind)));
    const bool tight = couplingOf(kind) == Coupling::Tight;
    const auto firstFrom = [&](double s) { return estimates.lower_bound(at(s)); };
    // 0-3 satellites: a tightly coupled estimate says so; a loosely coupled one gets no fix, and
    // its first estimate after the span follows a gap.
    std::size_t in_span = 0;
    for (auto it = firstFrom(30); it != estimates.end() && it->first < at(150); ++it, ++in_span)
      EXPECT_TRUE(has(it->second, degraded::kFewSatellites)) << seconds(it->first, first) << " s";
    if (tight) {
      EXPECT_GT(in_span, 60u);
    } else {
      EXPECT_EQ(in_span, 0u);
      EXPECT_TRUE(has(firstFrom(150)->second, degraded::kGnssGap));
    }
    // The receiver clock jump: taken out at the first epoch after it, once.
    std::size_t jumps = 0;
    for (const auto& [t, e] : estimates) jumps += has(e, degraded::kClockJump);
    EXPECT_EQ(jumps, tight ? 1u : 0u);
    if (tight) {
      EXPECT_TRUE(has(firstFrom(170)->second, degraded::kClockJump));
    }
    // A satellite 500 m off: the EKF's consistency check excludes it at every epoch. (In this
    // canyon it excludes NLOS signals at most clean epochs too: the bit says that something was
    // left out, not what.)
    if (kind == EstimatorKind::EkfTc) {
      for (auto it = firstFrom(190); it->first < at(220); ++it)
        EXPECT_TRUE(has(it->second, degraded::kMeasurementsRejected)) << seconds(it->first, first) << " s";
    }
    // The stuck accelerometer axis, from one second into the span to its end.
    for (auto it = firstFrom(246); it->first < at(265); ++it)
      EXPECT_TRUE(has(it->second, degraded::kImuStuck)) << seconds(it->first, first) << " s";
    EXPECT_FALSE(has(firstFrom(266)->second, degraded::kImuStuck));
    // The gap in every topic: nothing estimated inside, the first estimate after it says so.
    EXPECT_GE(firstFrom(295)->first, at(325));
    EXPECT_TRUE(has(firstFrom(295)->second, degraded::kGnssGap));
    // Through the future stamps, up to the next fault, the estimates and their flags are the
    // clean run's to the bit: none of those samples reached an estimator. After the last fault
    // only what clean data earns too (the consistency check excluding NLOS signals) is flagged.
    const auto& clean_realtime = reference.find(kind)->realtime;
    std::map<GpsNanos, const StateEstimate*> clean_at;
    for (const StateEstimate& s : clean_realtime) clean_at[s.time] = &s;
    std::size_t before_faults = 0;
    for (auto it = estimates.begin(); it->first < at(30); ++it, ++before_faults) {
      ASSERT_TRUE(clean_at.count(it->first)) << seconds(it->first, first) << " s";
      const Vec3 clean_position = clean_at[it->first]->state.head<3>();
      for (int i = 0; i < 3; ++i) EXPECT_EQ(it->second.position[i], clean_position[i]) << seconds(it->first, first) << " s";
      EXPECT_EQ(it->second.degraded_reasons, clean_degraded[kind][it->first]) << seconds(it->first, first) << " s";
    }
    EXPECT_GE(before_faults, 25u);
    for (auto it = firstFrom(360); it != estimates.end(); ++it)
      EXPECT_EQ(it->second.degraded_reasons & ~degraded::kMeasurementsRejected, 0u) << seconds(it->first, first) << " s";

    // Back to the clean drive's error after each fault.
    std::vector<TimedPosition> positions;
    for (const auto& [t, e] : estimates) positions.push_back({t, Vec3(e.position[0], e.position[1], e.position[2])});
    const auto faulted_errors = errorsOf(positions, reference.truth);
    const auto clean_errors = errorsOf(positionsOf(reference.find(kind)->realtime), reference.truth);
    for (std::size_t f = 0; f < kPlan.size(); ++f) {
      const LogFault& fault = kPlan[f].fault;
      const double end = fault.duration_s > 0 ? fault.start_s + fault.duration_s : fault.start_s;
      const double next = f + 1 < kPlan.size() ? kPlan[f + 1].fault.start_s : kDriveS;
      const double from = end + kPlan[f].settle_s, to = std::min(next, from + kCheckS);
      double worst = -1e9;
      std::size_t compared = 0;
      for (auto it = faulted_errors.lower_bound(at(from)); it != faulted_errors.end() && it->first < at(to); ++it) {
        const auto c = clean_errors.find(it->first);
        if (c == clean_errors.end()) continue;
        worst = std::max(worst, it->second - c->second);
        ++compared;
      }
      std::fprintf(stderr, "%s after %s: %zu epochs in [%.0f, %.0f) s, 2D error at most %.2f m above the clean run's\n",
                   std::string(estimatorName(kind)).c_str(), std::string(faultName(fault.kind)).c_str(), compared,
                   from, to, worst);
      EXPECT_GE(compared, 3u) << faultName(fault.kind);
      EXPECT_LE(worst, kRecoveryBoundM) << faultName(fault.kind);
    }
  }
  stopServer();
}

}  // namespace
}  // namespace canyon::test

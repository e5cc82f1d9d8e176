// canyon-bench-server: measures canyon-server over DDS on loopback (the bundled loopback-only
// config; its own domain and partition), starting and stopping the server process itself:
//   1. end-to-end latency from writing a GNSS pseudorange epoch to receiving its fgo-tc estimate
//      (p50/p99), at window 30 s and batch, one epoch in flight (the IMU after each epoch is
//      written at once, so the number is transport + alignment + all four estimators' update);
//   2. the highest IMU rate one vehicle can stream in real time with zero loss (received and lost
//      counted by the server from seq numbers, read from its Status) while staying on schedule;
//   3. the highest replay speed (100 Hz IMU + 1 Hz GNSS, window 30 s, all four estimators) the
//      server keeps up with, with zero loss.
// Every stage is bounded in samples and time. Prints Markdown for docs/performance.md.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "clients/common/log_streamer.h"
#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "idl/bounded_string.h"
#include "idl/conversions/measurements.h"
#include "idl/dds.h"
#include "over_dds/server_process.h"
#include "server/estimator_codes.h"

namespace canyon {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Bench {
  int domain = 44;
  std::string partition;
  QosOptions qos() const {
    QosOptions q;
    q.partition = partition;
    return q;
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(p / 100.0 * v.size()));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

std::string freshPartition(const char* tag) {
  static int n = 0;
  return fmt::format("canyon_bench_{}_{}_{}", tag, ::getpid(), n++);
}

std::vector<std::string> serverFlags(const Bench& b, std::vector<std::string> flags) {
  flags.insert(flags.end(), {"--domain", std::to_string(b.domain), "--log-level", "warn"});
  return flags;
}

// The server's newest Status for `vehicle`, waiting until `done` holds or the timeout passes.
struct StatusCounts {
  bool seen = false;
  std::uint64_t imu_received = 0, lost = 0, rejected = 0;
  double fgo_tc_p50_us = 0, fgo_tc_p99_us = 0;
  std::uint64_t fgo_tc_updates = 0;
};

StatusCounts waitForStatus(Reader<canyon_v1_Status>& reader, const std::string& vehicle,
                           const std::function<bool(const StatusCounts&)>& done, std::chrono::seconds timeout) {
  StatusCounts last;
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline && !(last.seen && done(last))) {
    const SampleBatch<canyon_v1_Status> batch = reader.take(64, 100ms);
    for (const canyon_v1_Status& s : batch) {
      if (boundedView(s.vehicle_id) != vehicle) continue;
      last.seen = true;
      last.imu_received = s.imu.received;
      last.lost = s.imu.lost + s.pseudorange_epoch.lost + s.position_fix.lost;
      last.rejected = s.imu.rejected + s.pseudorange_epoch.rejected + s.position_fix.rejected;
      for (std::uint32_t i = 0; i < s.estimators._length; ++i)
        if (s.estimators._buffer[i].estimator == wireEstimatorCode(EstimatorKind::FgoTc)) {
          last.fgo_tc_p50_us = s.estimators._buffer[i].latency_p50_us;
          last.fgo_tc_p99_us = s.estimators._buffer[i].latency_p99_us;
          last.fgo_tc_updates = s.estimators._buffer[i].updates;
        }
    }
  }
  return last;
}

struct LatencyResult {
  std::vector<double> ms;
  StatusCounts status;
  double wall_s = 0;
};

LatencyResult measureLatency(Bench b, const std::vector<LogRecord>& records, const std::string& window,
                             const std::string& backend) {
  b.partition = freshPartition("latency");
  test::ServerProcess server(serverFlags(b, {"--window", window, "--set", "smoother.backend=" + backend}), b.partition);
  Participant participant(b.domain);
  Writer<canyon_v1_ImuSample> imu(participant, b.qos());
  Writer<canyon_v1_PseudorangeEpoch> epochs(participant, b.qos());
  Writer<canyon_v1_PositionFix> fixes(participant, b.qos());
  Reader<canyon_v1_Estimate> estimates(participant, b.qos());
  Reader<canyon_v1_EpochAck> acks(participant, b.qos());
  Reader<canyon_v1_Status> status(participant, b.qos());
  if (!(imu.waitForMatch(20s) && epochs.waitForMatch(20s) && fixes.waitForMatch(20s) && estimates.waitForMatch(20s) &&
        acks.waitForMatch(20s)))
    throw std::runtime_error("the server did not appear within 20 s");
  const std::string vehicle = "bench-latency";
  const std::uint8_t fgo_tc = wireEstimatorCode(EstimatorKind::FgoTc);
  std::map<GpsNanos, Clock::time_point> written;
  LatencyResult result;
  std::uint64_t imu_seq = 0, epoch_seq = 0, fix_seq = 0;
  std::optional<std::uint64_t> waiting_for;  // seq of the pseudorange epoch not yet acknowledged
  auto poll = [&](std::chrono::nanoseconds wait) {
    const SampleBatch<canyon_v1_Estimate> got = estimates.take(64, wait);
    const Clock::time_point now = Clock::now();
    for (const canyon_v1_Estimate& e : got) {
      if (e.estimator != fgo_tc) continue;
      if (const auto it = written.find(e.time_ns); it != written.end()) {
        result.ms.push_back(std::chrono::duration<double, std::milli>(now - it->second).count());
        written.erase(it);
      }
    }
    for (const canyon_v1_EpochAck& a : acks.take(64))
      if (a.source == canyon_v1_SOURCE_PSEUDORANGE_EPOCH && waiting_for && a.epoch_seq == *waiting_for) waiting_for.reset();
  };
  // The last epoch has no IMU after it: it waits imu_hold_s, which is not latency but the end of
  // the stream, so it is not timed.
  GpsNanos last_epoch = 0;
  for (const LogRecord& r : records)
    if (recordKind(r) == RecordKind::Gnss) last_epoch = recordTime(r);
  const Clock::time_point start = Clock::now();
  for (const LogRecord& r : records) {
    if (const auto* s = std::get_if<ImuSample>(&r)) {
      imu.write(toWire(*s, vehicle, imu_seq++));
      poll(0ns);
    } else if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) {
      const auto deadline = Clock::now() + 30s;
      while (waiting_for && Clock::now() < deadline) poll(10ms);  // one epoch in flight
      if (e->time != last_epoch) written[e->time] = Clock::now();
      waiting_for = epoch_seq;
      epochs.write(toWire(*e, vehicle, epoch_seq++));
    } else if (const auto* f = std::get_if<PositionFix>(&r)) {
      fixes.write(toWire(*f, vehicle, fix_seq++));
    }
  }
  const auto deadline = Clock::now() + 30s;
  while ((waiting_for || !written.empty()) && Clock::now() < deadline) poll(10ms);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  // A Status that covers every update (they come once a second).
  const std::uint64_t updates = result.ms.size();
  result.status = waitForStatus(status, vehicle, [&](const StatusCounts& c) { return c.fgo_tc_updates >= updates; }, 5s);
  imu.waitForAcks(10s);
  server.stop();
  return result;
}

// CPU time (user + system) of the threads of process `pid` (0: this process), s, by thread name:
// the server's main thread is "canyon-server", Cyclone's receive thread "recvUC". Read from
// /proc, so that a figure on a shared machine counts the work, not the wait for a core.
std::map<std::string, double> threadCpuSeconds(pid_t pid) {
  std::map<std::string, double> out;
  const std::string task = pid == 0 ? "/proc/self/task" : fmt::format("/proc/{}/task", pid);
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(task, ec)) {
    std::ifstream in(entry.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    const auto open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {  // fields 14 and 15: utime, stime (ticks)
      if (i == 14) utime = std::stod(field);
      if (i == 15) stime = std::stod(field);
    }
    out[line.substr(open + 1, close - open - 1)] += (utime + stime) / tick;
  }
  return out;
}

// Main thread, Cyclone's receive threads, all threads: CPU seconds used between two readings.
struct CpuSplit {
  double main = 0, receive = 0, total = 0;
};
CpuSplit cpuBetween(const std::map<std::string, double>& before, const std::map<std::string, double>& after,
                    const std::string& main_thread) {
  CpuSplit c;
  for (const auto& [name, seconds] : after) {
    const auto it = before.find(name);
    const double used = seconds - (it == before.end() ? 0.0 : it->second);
    c.total += used;
    if (name == main_thread) c.main += used;
    if (name.rfind("recv", 0) == 0) c.receive += used;
  }
  return c;
}

struct RateResult {
  double rate = 0;          // samples/s (IMU) or x real time (replay)
  std::uint64_t sent = 0, received = 0, lost = 0;
  double data_s = 0, wall_s = 0;
  double catch_up_s = 0;    // from the last write to the last acknowledgement
  bool on_schedule = false;
  CpuSplit server_cpu, writer_cpu;  // while streaming and catching up
  bool ok() const { return sent == received && lost == 0 && on_schedule; }
};

RateResult streamAndCount(Bench b, const std::vector<LogRecord>& records, double rate_multiple,
                          const std::vector<std::string>& flags, const std::string& vehicle) {
  b.partition = freshPartition("rate");
  test::ServerProcess server(serverFlags(b, flags), b.partition);
  Participant participant(b.domain);
  Reader<canyon_v1_Status> status(participant, b.qos());
  StreamOptions o;
  o.vehicle_id = vehicle;
  o.pacing = Pacing::RealTimeMultiple;
  o.rate = rate_multiple;
  o.match_timeout = 20s;
  o.ack_timeout = 30s;
  LogStreamer streamer(participant, b.qos(), o);
  if (!streamer.waitForServer() || !status.waitForMatch(20s)) throw std::runtime_error("no server within 20 s");
  const auto server_before = threadCpuSeconds(server.pid()), writer_before = threadCpuSeconds(0);
  const StreamReport report = streamer.stream(records);
  RateResult r;
  r.server_cpu = cpuBetween(server_before, threadCpuSeconds(server.pid()), "canyon-server");
  r.writer_cpu = cpuBetween(writer_before, threadCpuSeconds(0), "canyon-bench-se");
  r.sent = report.imu_sent;
  r.data_s = report.data_seconds;
  r.wall_s = report.send_seconds;
  // On schedule: the last record was written within 10 % (+0.2 s) of the time the data spans at
  // this speed (a writer the server cannot keep up with is held back by its full reader), and
  // every GNSS epoch was acknowledged. (The final wait for acknowledgements includes the IMU hold
  // of the last epoch, which has no IMU after it, so it is not part of the schedule.)
  // And the server kept up: its last acknowledgement came within 1 s of the last write (0.5 s of
  // which is that hold), not after working off a backlog queued in its readers.
  const double due = report.data_seconds / rate_multiple;
  r.catch_up_s = report.wall_seconds - report.send_seconds;
  r.on_schedule = report.error.empty() && report.all_acknowledged && report.send_seconds <= 1.1 * due + 0.2 &&
                  r.catch_up_s <= 1.0;
  const StatusCounts c =
      waitForStatus(status, vehicle, [&](const StatusCounts& s) { return s.imu_received >= r.sent; }, 10s);
  r.received = c.imu_received;
  r.lost = c.lost;
  server.stop();
  return r;
}

// Runs the rates in increasing order until one is not kept up with; returns the highest that was.
double highestKeptUp(const std::vector<double>& rates, const std::function<RateResult(double)>& run) {
  double best = 0;
  for (double rate : rates) {
    if (!run(rate).ok()) break;
    best = rate;
  }
  return best;
}

// Stationary IMU samples at `rate` Hz for `seconds` (with attitude), no GNSS: the ingest path only.
std::vector<LogRecord> syntheticImu(double rate, double seconds) {
  std::vector<LogRecord> out;
  const auto n = static_cast<std::size_t>(rate * seconds);
  const GpsNanos start = 1'330'840'800LL * kNanosPerSecond;
  for (std::size_t i = 0; i < n; ++i) {
    ImuSample s;
    s.time = start + static_cast<GpsNanos>(std::llround(static_cast<double>(i) * 1e9 / rate));
    s.specific_force = Vec3(0.01, -0.02, 9.79);
    s.angular_rate = Vec3(0, 0, 7.29e-5);
    s.orientation = Eigen::Quaterniond::Identity();
    out.emplace_back(s);
  }
  return out;
}

// Others may share the machine: every result is printed with the load it was measured under.
std::string loadAverage() {
  double load[3] = {0, 0, 0};
  if (::getloadavg(load, 3) != 3) return "unknown";
  return fmt::format("{:.2f} / {:.2f} / {:.2f}", load[0], load[1], load[2]);
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char text[32] = {0};
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return text;
}

}  // namespace
}  // namespace canyon

int main(int argc, char** argv) {
  using namespace canyon;
  CLI::App app{"canyon-bench-server: latency and throughput of canyon-server over DDS on loopback; prints Markdown "
               "for docs/performance.md. Starts and stops its own canyon-server processes."};
  Bench bench;
  double duration = 300, imu_seconds = 5;
  std::vector<double> imu_rates{1000, 2000, 5000, 10000, 20000, 50000, 100000, 200000};
  std::vector<double> replay_speeds{25, 50, 100, 200, 400, 800, 1600, 3200};
  app.add_option("--domain", bench.domain, "DDS domain id (default 44)")->check(CLI::Range(0, 232));
  app.add_option("--duration", duration, "simulated drive for the latency and replay stages, s (default 300)");
  app.add_option("--imu-seconds", imu_seconds, "seconds streamed at each IMU rate (default 5)");
  app.add_option("--imu-rates", imu_rates, "IMU rates to try, samples/s, increasing")->delimiter(',');
  app.add_option("--replay-speeds", replay_speeds, "replay speeds to try, x real time, increasing")->delimiter(',');
  std::vector<std::string> stages{"latency", "imu", "replay"};
  app.add_option("--stages", stages, "stages to run: latency, imu, replay (default all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"latency", "imu", "replay"}));
  CLI11_PARSE(app, argc, argv);
  const auto runs = [&](const char* stage) { return std::find(stages.begin(), stages.end(), stage) != stages.end(); };

  try {
    ::setenv("CYCLONEDDS_URI", ("file://" + bundledDdsConfigPath()).c_str(), 1);  // loopback only, always
    std::cerr << ensureDdsConfig() << "\n";
    ScenarioOptions scenario = loadScenario(std::string(CANYON_SCENARIO_DIR) + "/urban_canyon.yaml");
    scenario.drive.duration_s = duration;
    const SimulatedLog log = simulate(scenario);
    std::vector<LogRecord> records;
    for (const LogRecord& r : log.records)
      if (recordKind(r) != RecordKind::Truth) records.push_back(r);

    std::string command = "canyon-bench-server";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    std::cout << fmt::format("Command: `{}`; {} on {} cores (`nproc`); load average (1 / 5 / 15 min) at the "
                             "start: {}.\n\n",
                             command, utcNow(), std::thread::hardware_concurrency(), loadAverage());
    const char* default_backend =
        EstimatorOptions{}.smoother.backend == SmootherBackend::Incremental ? "incremental" : "reference";
    if (runs("latency")) {
      std::cout << fmt::format("### End-to-end latency, GNSS epoch written -> fgo-tc estimate received\n\n"
                               "Simulated urban drive, {:.0f} s ({} epochs), all four estimators (Levenberg-Marquardt, "
                               "the default), one epoch in flight; the last epoch (no IMU after it, so it waits the "
                               "0.5 s IMU hold) is not timed. The server's own fgo-tc update time (Status) is the "
                               "estimator's share.\n\n",
                               duration, log.stats.gnss_epochs);
      std::cout << "| smoother | window | epochs | p50 (ms) | p99 (ms) | max (ms) | server fgo-tc update p50 / p99 (ms) | load after |\n"
                   "|---|---|---|---|---|---|---|---|\n";
      for (const std::string backend : {"reference", "incremental"})
        for (const std::string window : {"30", "batch"}) {
          const LatencyResult r = measureLatency(bench, records, window, backend);
          std::cout << fmt::format("| {} | {} | {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} / {:.2f} | {} |\n", backend,
                                   window == "batch" ? "batch" : window + " s", r.ms.size(), percentile(r.ms, 50),
                                   percentile(r.ms, 99), percentile(r.ms, 100), r.status.fgo_tc_p50_us / 1000,
                                   r.status.fgo_tc_p99_us / 1000, loadAverage())
                    << std::flush;
        }
    }

    if (runs("imu")) {
      std::cout << fmt::format("\n### Highest sustained IMU rate, one vehicle, real time, zero loss\n\n"
                               "Stationary IMU samples only, {:.0f} s per rate; counted by the server from seq numbers "
                               "(Status). On schedule: the last sample written within 10 % + 0.2 s of real time. "
                               "CPU: microseconds of CPU time per sample (user + system, from /proc) of the "
                               "server's main thread, its DDS receive thread and all its threads, and of the "
                               "writing process's main thread (the load of the machine does not enter it).\n\n"
                               "| IMU rate (samples/s) | sent | received | lost | writing took (s) | on schedule | "
                               "server CPU us/sample main / receive / all | writer CPU us/sample |\n"
                               "|---|---|---|---|---|---|---|---|\n",
                               imu_seconds);
      const double best_imu = highestKeptUp(imu_rates, [&](double rate) {
        const RateResult r = streamAndCount(bench, syntheticImu(rate, imu_seconds), 1.0, {}, "bench-imu");
        const double per = 1e6 / std::max<double>(1, static_cast<double>(r.sent));
        std::cout << fmt::format("| {:.0f} | {} | {} | {} | {:.2f} | {} | {:.2f} / {:.2f} / {:.2f} | {:.2f} |\n", rate,
                                 r.sent, r.received, r.lost, r.wall_s, r.on_schedule ? "yes" : "no",
                                 r.server_cpu.main * per, r.server_cpu.receive * per, r.server_cpu.total * per,
                                 r.writer_cpu.main * per)
                  << std::flush;
        return r;
      });
      std::cout << fmt::format("\nHighest rate with zero loss on schedule: **{:.0f} samples/s** (load average after: {}).\n",
                               best_imu, loadAverage());
    }

    if (runs("replay")) {
      std::cout << fmt::format("\n### Replay speed, 100 Hz IMU + 1 Hz GNSS, window 30 s, all four estimators, {} "
                               "smoother (the default)\n\n"
                               "Kept up: the last record written within 10 % + 0.2 s of the data's time at that "
                               "speed, and the last epoch acknowledged within 1 s after it (0.5 s of which is the IMU "
                               "hold of the last epoch).\n\n"
                               "| speed (x real time) | IMU sent | received | lost | writing took (s) | last ack after (s) | kept up |\n"
                               "|---|---|---|---|---|---|---|\n",
                               default_backend);
      const double best_speed = highestKeptUp(replay_speeds, [&](double speed) {
        const RateResult r = streamAndCount(bench, records, speed, {"--window", "30"}, "bench-replay");
        std::cout << fmt::format("| {:.0f} | {} | {} | {} | {:.2f} | {:.2f} | {} |\n", speed, r.sent, r.received, r.lost,
                                 r.wall_s, r.catch_up_s, r.on_schedule ? "yes" : "no")
                  << std::flush;
        return r;
      });
      std::cout << fmt::format("\nHighest replay speed kept up with, zero loss: **{:.0f}x real time**.\n", best_speed);
    }
    std::cout << fmt::format("\nLoad average (1 / 5 / 15 min) at the end: {} ({}).\n", loadAverage(), utcNow());
  } catch (const std::exception& e) {
    std::cerr << "canyon-bench-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// canyon-replay: streams a canonical log (docs/log-format.md) into canyon-server over DDS as one
// vehicle, flow-controlled by the server's EpochAcks (default), at N x real time, or as fast as
// possible; shows progress; at the end waits until the server has acknowledged the last epoch.
// Exit codes:
//   0  everything sent and every GNSS epoch acknowledged
//   1  the server did not acknowledge every epoch within --ack-timeout (or stopped taking samples)
//   2  bad command line
//   3  the log could not be read or has nothing to send
//   4  no server matched within --match-timeout, or DDS failed
//   5  interrupted (SIGINT/SIGTERM) before the end
// --live publishes records as they arrive on stdin or a FIFO (a receiver adapter such as
// canyon-ubx2log --stream writing into it), flow-controlled by the acks like a file.
// --resume asks the server (a get_progress control request) for the newest epoch it processed of
// the vehicle and starts at the epoch after it: a replay killed mid-stream and started again
// neither loses nor repeats an epoch. An epoch that was sent but still waited for its IMU in the
// server is sent again and rejected there as a duplicate (one diagnostic, nothing counted twice).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "clients/common/control_client.h"
#include "clients/common/log_streamer.h"
#include "clients/common/progress_meter.h"
#include "idl/dds.h"
#include "solver/log/log_reader.h"

namespace {

constexpr int kExitNotAcknowledged = 1;
constexpr int kExitUsage = 2;
constexpr int kExitBadLog = 3;
constexpr int kExitNoServer = 4;
constexpr int kExitInterrupted = 5;

std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop.store(true); }

// The epoch to resume at: the first after the newest one the server processed of `vehicle`.
// nullopt (and a message) when no server answered.
std::optional<std::size_t> resumeEpoch(const canyon::Participant& participant, const canyon::QosOptions& qos,
                                       const std::string& vehicle, std::chrono::milliseconds timeout,
                                       const std::vector<canyon::LogRecord>& records, bool quiet) {
  using namespace canyon;
  ControlClientOptions options;
  options.timeout = timeout;
  options.qos = qos;
  options.settle = std::chrono::milliseconds(0);
  ControlClient client(participant, options);
  const ControlExchange outcome = client.send(ControlTarget{vehicle, std::nullopt}, wire::Command::GetProgress);
  if (outcome.result != ControlExchange::Result::Answered) {
    std::cerr << fmt::format("canyon-replay: --resume: no canyon-server answered for vehicle '{}' within {} s\n",
                             vehicle, timeout.count() / 1000.0);
    return std::nullopt;
  }
  std::int64_t newest = 0;
  for (const ControlAnswer& a : outcome.answers) newest = std::max(newest, a.time_ns);
  if (newest == 0) {
    if (!quiet)
      std::cerr << fmt::format("canyon-replay: --resume: the server has no epoch of '{}' yet{}; starting at the first\n",
                               vehicle, outcome.answers.front().ok ? "" : " (" + outcome.answers.front().reason + ")");
    return 0;
  }
  const std::size_t start = firstEpochAfter(records, newest);
  if (!quiet)
    std::cerr << fmt::format("canyon-replay: --resume: the server processed '{}' up to {:.3f} s (GPS); starting at "
                             "epoch {}\n",
                             vehicle, newest * 1e-9, start);
  return start;
}

// Prints the streaming summary; returns the exit code it means.
int finish(const canyon::StreamReport& report) {
  std::cerr << fmt::format(
      "canyon-replay: sent {} IMU samples, {} pseudorange epochs, {} fixes, {} odometry samples in {:.2f} s ({:.1f} s "
      "of data); "
      "{} acknowledged ({} not used by the server), {} writes retried\n",
      report.imu_sent, report.pseudorange_epochs_sent, report.fixes_sent, report.odometry_sent, report.wall_seconds, report.data_seconds,
      report.acknowledged, report.unused, report.write_retries);
  if (report.interrupted) {
    std::cerr << "canyon-replay: interrupted\n";
    return kExitInterrupted;
  }
  if (!report.error.empty()) {
    std::cerr << "canyon-replay: " << report.error << "\n";
    return kExitNotAcknowledged;
  }
  return 0;
}

// --live: records are published as the reader completes them; bad lines are reported as they come.
int streamLive(const std::string& path, const canyon::StreamOptions& options, int domain, const std::string& partition,
               bool quiet) {
  using namespace canyon;
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) {
      std::cerr << "canyon-replay: " << path << ": cannot open\n";
      return kExitBadLog;
    }
    in = &file;
  }
  try {
    std::cerr << ensureDdsConfig() << "\n";
    Participant participant(domain);
    QosOptions qos;
    qos.partition = partition;
    LogStreamer streamer(participant, qos, options);
    if (!streamer.waitForServer()) {
      std::cerr << fmt::format("canyon-replay: no canyon-server on DDS domain {} within {} s\n", domain,
                               options.match_timeout.count() / 1000.0);
      return kExitNoServer;
    }
    if (!quiet) std::cerr << fmt::format("canyon-replay: live from {}, streaming as '{}'\n", path == "-" ? "stdin" : path, options.vehicle_id);
    LogReader reader(*in, path == "-" ? "stdin" : path);
    std::size_t issues_shown = 0, last_reported = 0;
    const StreamReport report = streamer.streamLive(
        reader,
        [&](const StreamProgress& p) {
          for (; issues_shown < reader.issues().size(); ++issues_shown)
            std::cerr << describe(reader.issues()[issues_shown]) << "\n";
          if (!quiet && p.epochs_sent >= last_reported + 60) {
            last_reported = p.epochs_sent;
            std::cerr << fmt::format("canyon-replay: {} epochs sent ({:.0f} s of data)\n", p.epochs_sent, p.data_seconds);
          }
        },
        &g_stop);
    for (; issues_shown < reader.issues().size(); ++issues_shown) std::cerr << describe(reader.issues()[issues_shown]) << "\n";
    const int code = finish(report);
    if (code == 0 && report.imu_sent + report.pseudorange_epochs_sent + report.fixes_sent + report.odometry_sent == 0) {
      std::cerr << "canyon-replay: the input held no record to send\n";
      return kExitBadLog;
    }
    return code;
  } catch (const std::exception& e) {
    std::cerr << "canyon-replay: " << e.what() << "\n";
    return kExitNoServer;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace canyon;
  CLI::App app{
      "canyon-replay: stream a canonical log into canyon-server over DDS as one vehicle. By default it is "
      "flow-controlled: at most --max-in-flight GNSS epochs are unacknowledged by the server, so nothing is "
      "lost and it runs as fast as the server keeps up. At the end it waits for the server's acknowledgement "
      "of the last epoch. With CYCLONEDDS_URI unset, DDS runs on the bundled loopback-only config. "
      "Exit codes: 0 all acknowledged, 1 not acknowledged within --ack-timeout, 2 bad command line, "
      "3 unreadable or empty log, 4 no server / DDS failure, 5 interrupted."};
  std::string log_path, vehicle, partition;
  int domain = 0;
  double rate = 0, match_timeout = 10, ack_timeout = 30;
  bool fast = false, quiet = false, resume = false, live = false;
  std::size_t max_in_flight = 8, start_epoch = 0;
  app.add_option("log", log_path, "canonical log to stream (docs/log-format.md); with --live also '-' (stdin) or a FIFO")
      ->required();
  app.add_option("--vehicle", vehicle, "vehicle id to stream as (1..32 characters)")->required();
  auto* rate_opt = app.add_option("--rate", rate, "pace at N x the log's real time (e.g. 50)")->check(CLI::PositiveNumber);
  auto* fast_opt = app.add_flag("--as-fast-as-possible", fast,
                                "no pacing and no flow control; only DDS back-pressure limits the speed");
  rate_opt->excludes(fast_opt);
  app.add_option("--max-in-flight", max_in_flight,
                 "flow control: GNSS epochs sent and not yet acknowledged (default 8)")
      ->check(CLI::PositiveNumber);
  auto* start_opt = app.add_option("--start-epoch", start_epoch,
                                   "resume at this GNSS epoch (0-based; the IMU since the previous epoch is sent first)");
  auto* resume_opt = app.add_flag("--resume", resume,
               "start after the newest epoch the server has processed for this vehicle (asked over DDS); "
               "from the first epoch when the server has none")
      ->excludes(start_opt);
  app.add_option("-d,--domain", domain, "DDS domain id (default 0)")->check(CLI::Range(0, 232));
  app.add_option("--partition", partition, "DDS partition of the server (default: the default partition)");
  app.add_option("--match-timeout", match_timeout, "seconds to wait for the server (default 10)")
      ->check(CLI::PositiveNumber);
  app.add_option("--ack-timeout", ack_timeout,
                 "seconds to wait for an acknowledgement, and for the last one at the end (default 30)")
      ->check(CLI::PositiveNumber);
  auto* live_opt = app.add_flag("--live", live,
                                 "publish each record as it arrives on the input (stdin '-', a FIFO, or a file "
                                 "still being written), e.g. from canyon-ubx2log --stream; the pace is the data's");
  live_opt->excludes(rate_opt)->excludes(start_opt)->excludes(resume_opt);
  app.add_flag("-q,--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every other command-line error exits 2 with CLI11's message.
    const int cli = app.exit(e);
    return cli == 0 ? 0 : kExitUsage;
  }

  if (vehicle.empty() || vehicle.size() > 32) {
    std::cerr << "canyon-replay: --vehicle: must have 1 to 32 characters\n";
    return kExitUsage;
  }
  // No SA_RESTART: a signal also ends a --live read that is waiting for input.
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  StreamOptions options;
  options.vehicle_id = vehicle;
  options.pacing = fast ? Pacing::AsFastAsPossible : (rate > 0 ? Pacing::RealTimeMultiple : Pacing::FlowControlled);
  options.rate = rate > 0 ? rate : 1.0;
  options.max_in_flight = max_in_flight;
  options.start_epoch = start_epoch;
  options.match_timeout = std::chrono::milliseconds(static_cast<long long>(match_timeout * 1000));
  options.ack_timeout = std::chrono::milliseconds(static_cast<long long>(ack_timeout * 1000));

  if (live) return streamLive(log_path, options, domain, partition, quiet);
  if (!std::filesystem::is_regular_file(log_path)) {
    std::cerr << "canyon-replay: " << log_path << ": no such file (use --live for stdin or a FIFO)\n";
    return kExitBadLog;
  }
  const Log log = readLogFile(log_path);
  std::size_t errors = 0;
  for (const LogIssue& issue : log.issues) {
    if (issue.severity == IssueSeverity::Error) ++errors;
    if (!quiet) std::cerr << describe(issue) << "\n";
  }
  if (log.records.empty()) {
    std::cerr << "canyon-replay: " << log_path << ": no usable records\n";
    return kExitBadLog;
  }
  const std::size_t epochs = countEpochs(log.records);
  if (start_epoch >= epochs && start_epoch > 0) {
    std::cerr << fmt::format("canyon-replay: --start-epoch {}: the log has {} GNSS epochs (0..{})\n", start_epoch,
                             epochs, epochs == 0 ? 0 : epochs - 1);
    return kExitUsage;
  }

  try {
    std::cerr << ensureDdsConfig() << "\n";
    Participant participant(domain);
    QosOptions qos;
    qos.partition = partition;
    if (resume) {
      const auto start = resumeEpoch(participant, qos, vehicle, options.match_timeout, log.records, quiet);
      if (!start) return kExitNoServer;
      if (*start >= epochs) {
        std::cerr << fmt::format("canyon-replay: --resume: the server has processed all {} epochs of the log\n", epochs);
        return 0;
      }
      options.start_epoch = start_epoch = *start;
    }
    LogStreamer streamer(participant, qos, options);
    if (!streamer.waitForServer()) {
      std::cerr << fmt::format("canyon-replay: no canyon-server on DDS domain {}{} within {} s\n", domain,
                               partition.empty() ? "" : ", partition '" + partition + "'", match_timeout);
      return kExitNoServer;
    }
    if (!quiet)
      std::cerr << fmt::format("{}: {} records ({} lines rejected), {} GNSS epochs; streaming as '{}'\n", log_path,
                               log.records.size(), errors, epochs - std::min(start_epoch, epochs), vehicle);
    ProgressMeter meter(stderr, ::isatty(STDERR_FILENO) == 1, "canyon-replay");
    const StreamReport report = streamer.stream(
        log.records, [&](const StreamProgress& p) { if (!quiet) meter.update(p); }, {}, &g_stop);
    meter.finish();
    return finish(report);
  } catch (const std::exception& e) {
    std::cerr << "canyon-replay: " << e.what() << "\n";
    return kExitNoServer;
  }
  return 0;
}

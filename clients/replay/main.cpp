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
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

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
  bool fast = false, quiet = false;
  std::size_t max_in_flight = 8, start_epoch = 0;
  app.add_option("log", log_path, "canonical log to stream (docs/log-format.md)")->required()->check(CLI::ExistingFile);
  app.add_option("--vehicle", vehicle, "vehicle id to stream as (1..32 characters)")->required();
  auto* rate_opt = app.add_option("--rate", rate, "pace at N x the log's real time (e.g. 50)")->check(CLI::PositiveNumber);
  auto* fast_opt = app.add_flag("--as-fast-as-possible", fast,
                                "no pacing and no flow control; only DDS back-pressure limits the speed");
  rate_opt->excludes(fast_opt);
  app.add_option("--max-in-flight", max_in_flight,
                 "flow control: GNSS epochs sent and not yet acknowledged (default 8)")
      ->check(CLI::PositiveNumber);
  app.add_option("--start-epoch", start_epoch,
                 "resume at this GNSS epoch (0-based; the IMU since the previous epoch is sent first)");
  app.add_option("-d,--domain", domain, "DDS domain id (default 0)")->check(CLI::Range(0, 232));
  app.add_option("--partition", partition, "DDS partition of the server (default: the default partition)");
  app.add_option("--match-timeout", match_timeout, "seconds to wait for the server (default 10)")
      ->check(CLI::PositiveNumber);
  app.add_option("--ack-timeout", ack_timeout,
                 "seconds to wait for an acknowledgement, and for the last one at the end (default 30)")
      ->check(CLI::PositiveNumber);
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

  StreamOptions options;
  options.vehicle_id = vehicle;
  options.pacing = fast ? Pacing::AsFastAsPossible : (rate > 0 ? Pacing::RealTimeMultiple : Pacing::FlowControlled);
  options.rate = rate > 0 ? rate : 1.0;
  options.max_in_flight = max_in_flight;
  options.start_epoch = start_epoch;
  options.match_timeout = std::chrono::milliseconds(static_cast<long long>(match_timeout * 1000));
  options.ack_timeout = std::chrono::milliseconds(static_cast<long long>(ack_timeout * 1000));

  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  try {
    std::cerr << ensureDdsConfig() << "\n";
    Participant participant(domain);
    QosOptions qos;
    qos.partition = partition;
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
    std::cerr << fmt::format(
        "canyon-replay: sent {} IMU samples, {} pseudorange epochs, {} fixes in {:.2f} s ({:.1f} s of data); "
        "{} acknowledged ({} not used by the server), {} writes retried\n",
        report.imu_sent, report.pseudorange_epochs_sent, report.fixes_sent, report.wall_seconds, report.data_seconds,
        report.acknowledged, report.unused, report.write_retries);
    if (report.interrupted) {
      std::cerr << "canyon-replay: interrupted\n";
      return kExitInterrupted;
    }
    if (!report.error.empty()) {
      std::cerr << "canyon-replay: " << report.error << "\n";
      return kExitNotAcknowledged;
    }
  } catch (const std::exception& e) {
    std::cerr << "canyon-replay: " << e.what() << "\n";
    return kExitNoServer;
  }
  return 0;
}

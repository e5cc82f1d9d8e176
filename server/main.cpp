// canyon-server: the long-running GNSS/INS estimation server. It takes IMU samples, pseudorange
// epochs and position fixes over DDS, runs the configured estimators (EKF-LC, EKF-TC, FGO-LC,
// FGO-TC) per vehicle id, and publishes estimates, smoothed windows, final states, residuals,
// status and diagnostics until SIGINT/SIGTERM; then it drains, publishes what it owes and exits 0.
// Exit codes: 0 stopped cleanly, 1 a runtime failure (DDS), 2 bad command line or configuration.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "idl/dds_config.h"
#include "server/server.h"
#include "server/server_options.h"
#include "solver/window.h"

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void onStopSignal(int) { g_stop.store(true); }

void installSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

constexpr int kExitRuntimeFailure = 1;
constexpr int kExitBadConfiguration = 2;

}  // namespace

int main(int argc, char** argv) {
  using namespace canyon;
  CLI::App app{
      "canyon-server: GNSS/INS estimation server over DDS. Per vehicle id it runs EKF-LC, EKF-TC, FGO-LC and "
      "FGO-TC (or the ones chosen) on the IMU, pseudorange and position-fix topics, and publishes estimates, "
      "smoothed windows, final states, residuals, status and diagnostics; control requests set the window, "
      "enable/disable estimators and reset vehicles at runtime. Runs until SIGINT/SIGTERM, then drains its "
      "input, publishes what it owes (a final state for every state still in a window) and exits 0. "
      "With CYCLONEDDS_URI unset, DDS runs on the bundled loopback-only config (docs/dds.md). "
      "Precedence: built-in defaults < --config file < --estimator-config < flags. "
      "Exit codes: 0 clean stop, 1 runtime (DDS) failure, 2 bad command line or configuration."};
  std::string config_path, estimator_config, estimators_text, window_text, log_level = "info", server_id, partition;
  std::string journal_path, journal_sync;
  std::vector<std::string> overrides;
  int domain = -1;
  double retention = -1, imu_hold = -1, reorder = -1, status_period = -1, shutdown_timeout = -1;
  long long max_vehicles = -1;
  bool print_config = false;
  app.add_option("-c,--config", config_path, "server config (YAML; every key is documented in config/server.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--estimator-config", estimator_config,
                 "estimator config (YAML; config/canyon.yaml documents every key); replaces the server config's "
                 "estimator_config")
      ->check(CLI::ExistingFile);
  app.add_option("-d,--domain", domain, "DDS domain id, 0..232 (default 0)");
  app.add_option("--partition", partition, "DDS partition to serve (default: the default partition)");
  app.add_option("--server-id", server_id, "name in the Status samples (default canyon-server-<host>-<pid>)");
  app.add_option("-e,--estimators", estimators_text,
                 "estimators each vehicle gets, comma-separated: ekf-lc,ekf-tc,fgo-lc,fgo-tc (default: all)");
  app.add_option("-w,--window", window_text,
                 "FGO window in seconds, 'batch', or 'adaptive' (within smoother.adaptive_window; sets "
                 "smoother.window)");
  app.add_option("--retention", retention,
                 "seconds of marginalised history (and IMU) kept so the window can grow back and late epochs "
                 "can be inserted (sets retention_s)");
  app.add_option("--set", overrides,
                 "override one estimator config key, KEY=VALUE with KEY as in config/canyon.yaml, e.g. "
                 "gnss.s_uere=5, process.position_sigma=0.5, gnss.pseudorange_loss.kind=huber (repeatable)");
  app.add_option("--max-vehicles", max_vehicles, "vehicles served at once; samples of more get a diagnostic (default 16)");
  app.add_option("--imu-hold", imu_hold,
                 "seconds a GNSS epoch waits for the IMU to pass it before it is processed anyway (default 0.5)");
  app.add_option("--reorder-window", reorder,
                 "seconds of IMU data held back to sort samples that arrive out of order; a GNSS epoch at t waits for IMU newer than t + this (default 0.02)");
  app.add_option("--status-period", status_period, "seconds between Status samples per vehicle (default 1)");
  app.add_option("--shutdown-timeout", shutdown_timeout,
                 "seconds allowed for draining and waiting for acknowledgements at shutdown (default 5)");
  app.add_option("--journal", journal_path,
                 "journal every input the estimators use to this SQLite file and rebuild the vehicles it holds at "
                 "start, so a killed server continues where it was (sets journal.path; docs/reliability.md)");
  app.add_option("--journal-sync", journal_sync, "normal (survives a killed process) or full (an fsync per commit: "
                                                 "survives a power cut too); default normal")
      ->check(CLI::IsMember({"normal", "full"}));
  app.add_option("--log-level", log_level, "trace, debug, info, warn or error (default info)");
  app.add_flag("--print-config", print_config, "print the effective configuration and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every other command-line error exits 2 with CLI11's message.
    const int cli = app.exit(e);
    return cli == 0 ? 0 : kExitBadConfiguration;
  }

  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ canyon-server: %v");
  const auto level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off") {
    std::cerr << "canyon-server: --log-level: unknown level '" << log_level << "'\n";
    return kExitBadConfiguration;
  }
  spdlog::set_level(level);

  ServerOptions options;
  try {
    if (!config_path.empty()) options = loadServerOptions(config_path);
    if (!estimator_config.empty()) options.estimator_config = estimator_config;
    if (!window_text.empty()) {
      try {
        if (window_text != "adaptive") Window::parse(window_text);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string("--window: ") + e.what());
      }
      overrides.push_back("smoother.window=" + window_text);
    }
    if (retention >= 0) overrides.push_back("retention_s=" + std::to_string(retention));
    if (!estimator_config.empty() || !overrides.empty()) {
      const EstimatorConfig config = loadEstimatorConfigWithOverrides(options.estimator_config, overrides);
      options.estimator = config.estimator;
      options.window = config.window;
    }
    if (domain >= 0) options.domain = domain;
    if (!partition.empty()) options.partition = partition;
    if (!server_id.empty()) options.server_id = server_id;
    if (!estimators_text.empty()) {
      std::vector<std::string> names;
      std::stringstream ss(estimators_text);
      for (std::string name; std::getline(ss, name, ',');) names.push_back(name);
      options.estimators = parseEstimatorList(names);
    }
    if (max_vehicles >= 0) options.max_vehicles = static_cast<std::size_t>(max_vehicles);
    if (max_vehicles == 0) throw std::runtime_error("--max-vehicles must be at least 1");
    if (imu_hold >= 0) options.alignment.imu_hold_s = imu_hold;
    if (reorder >= 0) options.alignment.reorder_window_s = reorder;
    if (status_period >= 0) options.status_period_s = status_period;
    if (shutdown_timeout >= 0) options.shutdown_timeout_s = shutdown_timeout;
    if (!journal_path.empty()) options.journal.path = journal_path;
    if (!journal_sync.empty()) options.journal.sync = journal_sync == "full" ? JournalSync::Full : JournalSync::Normal;
    options.validate();
  } catch (const std::exception& e) {
    std::cerr << "canyon-server: " << e.what() << "\n";
    return kExitBadConfiguration;
  }
  if (print_config) {
    std::cout << describeServerOptions(options);
    return 0;
  }

  installSignalHandlers();
  try {
    spdlog::info("{}", ensureDdsConfig());
    spdlog::info("configuration: {}", describeServerOptionsInline(options));
    Server server(options);
    server.run(g_stop);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitRuntimeFailure;
  }
  return 0;
}

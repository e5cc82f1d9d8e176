#pragma once
// Everything canyon-server is configured with, and its defaults. config/server.yaml documents
// every key (the YAML keys are these field names); the estimators' own options (noise, window,
// retention) come from an estimator config (config/canyon.yaml) named by `estimator_config`,
// with individual keys overridable (applyEstimatorOverrides). Command-line flags override both.
#include <cstddef>
#include <string>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/estimation/estimator.h"
#include "solver/estimation/window_config.h"

namespace canyon {

// How the IMU and GNSS streams of one vehicle are put into processing order (server/time_aligner.h).
struct AlignmentOptions {
  // Wall-clock time a GNSS epoch waits for an IMU sample newer than itself before it is processed
  // anyway (an IMU stream that stalled or stopped). Also how long a vehicle must send GNSS without
  // IMU before it counts as having no IMU at all.
  double imu_hold_s = 0.5;
  // IMU samples are held back this much data time so that samples arriving slightly out of order
  // are sorted before the estimators see them; a GNSS epoch at t waits for an IMU sample newer
  // than t + reorder_window_s (so it costs this much latency at real-time rates; 0 = no reordering).
  double reorder_window_s = 0.02;
  // GNSS epochs waiting per vehicle; beyond this the oldest is processed without waiting.
  std::size_t max_pending_epochs = 1000;
  // IMU samples buffered per vehicle; beyond this the oldest go to the estimators unsorted-safe.
  std::size_t max_buffered_imu = 100000;
  // A sample stamped more than this data time after the newest one the vehicle sent (any topic) is
  // refused as from the future: let in, it would make every later real sample look late. Longer
  // than any gap of the whole stream the vehicle should ride through without losing a sample.
  double max_lead_s = 60;
  // So many such samples in a row, with none near the stream between them, are the stream's new
  // time after a long silence: the next one is taken (the ones refused before it are lost).
  std::size_t lead_confirmations = 20;
};

// The input journal (server/journal.h): what a restarted server rebuilds its vehicles from.
enum class JournalSync { Normal, Full };

struct JournalOptions {
  std::string path;                  // the SQLite file; "" = no journal
  JournalSync sync = JournalSync::Normal;  // full: an fsync per commit
  double retention_s = 86400.0;      // data time kept per vehicle behind its newest epoch
  std::size_t compact_batch = 2000;  // expired rows deleted per commit at most
};

struct ServerOptions {
  int domain = 0;                       // DDS domain id
  std::string partition;                // DDS partition ("" = the default partition)
  std::string server_id;                // in Status samples; "" = canyon-server-<host>-<pid>
  std::vector<EstimatorKind> estimators{std::begin(kAllEstimators), std::end(kAllEstimators)};
  std::string estimator_config;         // estimator YAML ("" = built-in defaults, the paper's)
  EstimatorOptions estimator;           // what estimator_config (and overrides) gave
  WindowConfig window;                  // smoother.window: adaptive and smoother.adaptive_window of it
  std::size_t max_vehicles = 16;        // vehicles with an estimator set; more get a diagnostic
  AlignmentOptions alignment;
  JournalOptions journal;
  double status_period_s = 1.0;         // Status per vehicle this often
  std::size_t latency_samples = 1000;   // recent updates per estimator behind the p50/p99
  double shutdown_timeout_s = 5.0;      // bound on draining and waiting for acks at SIGINT/SIGTERM
  double idle_wait_s = 0.05;            // longest wait for input before housekeeping runs again

  // The one check of the whole set (the Server's constructor and canyon-server's command line run
  // it): throws std::invalid_argument naming the field and the rule.
  void validate() const;
};

// Reads a server config (all keys optional; unknown keys, wrong types and out-of-range values are
// errors naming file and key). A relative estimator_config is taken from the config's directory;
// the estimator options are loaded from it. Throws std::runtime_error.
ServerOptions loadServerOptions(const std::string& path);
ServerOptions parseServerOptions(const std::string& yaml_text, const std::string& source_name,
                                 const std::string& base_dir);

// Loads `estimator_config` ("" = defaults) with `overrides` applied: each "key.path=value" sets
// one key of that YAML (e.g. "gnss.s_uere=5", "smoother.window=batch") before it is parsed, so
// the same checks apply. Throws std::runtime_error naming the override or key at fault.
EstimatorOptions loadEstimatorOptionsWithOverrides(const std::string& estimator_config,
                                                   const std::vector<std::string>& overrides);
// The same with the factor graphs' window policy (smoother.window: adaptive, smoother.adaptive_window).
EstimatorConfig loadEstimatorConfigWithOverrides(const std::string& estimator_config,
                                                 const std::vector<std::string>& overrides);

// "ekf-lc,fgo-tc" -> kinds; throws std::runtime_error naming an unknown name or a repeat.
std::vector<EstimatorKind> parseEstimatorList(const std::vector<std::string>& names);

}  // namespace canyon

namespace canyon {

// The effective configuration as YAML-like lines (for --print-config), and as one log line.
std::string describeServerOptions(const ServerOptions& options);
std::string describeServerOptionsInline(const ServerOptions& options);

}  // namespace canyon

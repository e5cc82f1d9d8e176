// canyon-offline: runs the paper's four GNSS/INS integrations on a canonical log (no DDS) and
// prints Table 2 (real-time and smoothed) and, on request, the FGO window sweep of Fig. 8. With
// --record it also writes the run as a recording (docs/recording-format.md) for canyon-eval.
// With --outages it runs the GNSS outage experiment instead (outage_report.h).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "clients/offline/outage_report.h"
#include "solver/core/estimator_options.h"
#include "solver/estimation/window_config.h"
#include "solver/evaluation/comparison.h"
#include "solver/evaluation/offline_run.h"
#include "solver/evaluation/recorded_runs.h"
#include "solver/evaluation/recording_writer.h"
#include "solver/evaluation/update_timing.h"
#include "solver/log/log_reader.h"
#include "solver/window.h"

namespace {

// How an adaptive window moved over a run: its range, median, epochs at the shortest, changes.
std::string adaptiveWindowReport(const canyon::EstimatorRun& run) {
  std::vector<double> s;
  int changes = 0;
  for (std::size_t i = 0; i < run.windows.size(); ++i) {
    s.push_back(run.windows[i].seconds());
    if (i > 0 && run.windows[i] != run.windows[i - 1]) ++changes;
  }
  if (s.empty()) return "";
  const double shortest = *std::min_element(s.begin(), s.end());
  const auto at_shortest = std::count(s.begin(), s.end(), shortest);
  std::vector<double> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  return fmt::format("{}: window {:g}-{:g} s, median {:g} s, {} of {} epochs at {:g} s, {} changes",
                     canyon::columnLabel(run), shortest, sorted.back(), sorted[sorted.size() / 2], at_shortest, s.size(),
                     shortest, changes);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace canyon;
  CLI::App app{"canyon-offline: run EKF-LC, EKF-TC, FGO-LC and FGO-TC on a canonical log and compare them "
               "against its ground truth (the paper's Table 2 and Fig. 8)."};
  std::string log_path, config_path, window_text, sweep_text, record_dir;
  std::vector<std::string> estimator_names, window_change_texts;
  bool fixed_only = false, quiet_issues = false, timing = false;
  app.add_option("log", log_path, "canonical log (see docs/log-format.md)")->required()->check(CLI::ExistingFile);
  app.add_option("-c,--config", config_path, "estimator config (YAML, see config/canyon.yaml); defaults are the paper's")
      ->check(CLI::ExistingFile);
  app.add_option("-e,--estimators", estimator_names, "estimators to run: ekf-lc ekf-tc fgo-lc fgo-tc (default: all)")
      ->delimiter(',');
  app.add_option("-w,--window", window_text, "FGO window in seconds, 'batch', or 'adaptive' (within the config's "
                 "smoother.adaptive_window bounds; overrides the config)");
  app.add_option("--window-change", window_change_texts,
                 "EPOCH:WINDOW (seconds, batch or adaptive): set the FGO window before the 0-based epoch EPOCH of each factor graph, as "
                 "canyon-ctl set-window does at run time (repeatable)");
  app.add_option("--sweep", sweep_text, "FGO-TC window sweep, e.g. 1,5,10,30,batch,adaptive (Fig. 8)");
  app.add_flag("--fixed-only", fixed_only, "evaluate only against truth points marked fixed (RTK fix)");
  app.add_option("--record", record_dir,
                 "also write the run as a recording in this directory for canyon-eval (docs/recording-format.md); "
                 "an earlier recording there is replaced");
  app.add_flag("--timing", timing,
               "also print the time per update of each estimator: p50, p99, max and total, wall clock and CPU "
               "(docs/performance.md)");
  app.add_flag("--quiet-issues", quiet_issues, "do not list the log's rejected lines (the count is still printed)");
  OutageExperiment outages;
  app.add_option("--outages", outages.lengths_s,
                 "instead of Table 2: withhold GNSS for outages of these lengths, s (e.g. 10,30,60), and print the "
                 "2D error of each estimator's prediction at every outage's end")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  app.add_option("--outage-first", outages.first_s, "--outages: the first starts this long after the first GNSS, s")
      ->capture_default_str();
  app.add_option("--outage-spacing", outages.spacing_s, "--outages: starts this far apart, s")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  EstimatorOptions options;
  WindowConfig window_config;
  try {
    if (!config_path.empty()) {
      EstimatorConfig config = loadEstimatorConfig(config_path);
      options = std::move(config.estimator);
      window_config = config.window;
    }
  } catch (const std::exception& e) {
    std::cerr << "canyon-offline: " << e.what() << "\n";
    return 2;
  }
  OfflineRunOptions run_options;
  if (!estimator_names.empty()) {
    run_options.estimators.clear();
    for (const std::string& n : estimator_names) {
      const auto k = parseEstimatorKind(n);
      if (!k) { std::cerr << "canyon-offline: --estimators: unknown estimator '" << n << "'\n"; return 2; }
      run_options.estimators.push_back(*k);
    }
  }
  // An adaptive window's bounds and test are the config's (smoother.adaptive_window).
  const AdaptiveWindowOptions& adaptive = window_config.adaptive_window;
  if (window_config.adaptive && window_text.empty()) run_options.adaptive_window = adaptive;
  if (window_text == "adaptive") {
    run_options.adaptive_window = adaptive;
  } else if (!window_text.empty()) {
    try {
      run_options.window = Window::parse(window_text);
    } catch (const std::invalid_argument& e) {
      std::cerr << "canyon-offline: --window: " << e.what() << "\n";
      return 2;
    }
  }
  for (const std::string& text : window_change_texts) {
    const auto colon = text.find(':');
    int epoch = -1;
    try {
      std::size_t used = 0;
      epoch = std::stoi(text.substr(0, colon), &used);
      if (used != colon) epoch = -1;
    } catch (const std::exception&) {
    }
    if (colon == std::string::npos || epoch < 0) {
      std::cerr << "canyon-offline: --window-change: '" << text << "' is not EPOCH:WINDOW (epoch >= 0)\n";
      return 2;
    }
    try {
      const std::string window = text.substr(colon + 1);
      if (window == "adaptive") run_options.window_changes.push_back({epoch, Window::batch(), adaptive});
      else run_options.window_changes.push_back({epoch, Window::parse(window), std::nullopt});
    } catch (const std::invalid_argument& e) {
      std::cerr << "canyon-offline: --window-change: '" << text << "': " << e.what() << "\n";
      return 2;
    }
  }
  std::vector<std::optional<Window>> sweep;  // none: adaptive
  if (!sweep_text.empty()) {
    std::stringstream ss(sweep_text);
    std::string item;
    while (std::getline(ss, item, ',')) {
      try {
        if (item == "adaptive") sweep.push_back(std::nullopt);
        else sweep.push_back(Window::parse(item));
      } catch (const std::invalid_argument& e) {
        std::cerr << "canyon-offline: --sweep: " << e.what() << "\n";
        return 2;
      }
    }
  }

  const Log log = readLogFile(log_path);
  int errors = 0;
  for (const LogIssue& issue : log.issues) {
    if (issue.severity == IssueSeverity::Error) ++errors;
    if (!quiet_issues) std::cerr << describe(issue) << "\n";
  }
  if (log.records.empty()) { std::cerr << "canyon-offline: " << log_path << ": no usable records\n"; return 1; }
  std::cerr << fmt::format("{}: {} records, {} rejected lines, {} warnings\n", log_path, log.records.size(), errors,
                           log.issues.size() - errors);

  if (!outages.lengths_s.empty()) {
    if (run_options.window) options.smoother.window = *run_options.window;  // --window holds here too
    try {
      std::cout << outageReport(log.records, options, run_options.estimators, outages);
      return 0;
    } catch (const std::invalid_argument& e) {
      std::cerr << "canyon-offline: --outages: " << e.what() << "\n";
      return 2;
    }
  }
  std::map<EstimatorKind, std::vector<double>> epoch_seconds;  // for the recording's latencies
  const OfflineRun run = runOffline(log.records, options, run_options,
                                    [&](EstimatorKind k, const EpochResult& r) { epoch_seconds[k].push_back(r.seconds); });
  if (run.truth.empty()) { std::cerr << "canyon-offline: the log has no TRUTH records to evaluate against\n"; return 1; }
  std::vector<ComparisonColumn> realtime, smoothed;
  for (const EstimatorRun& r : run.runs) {
    if (!r.refused.empty())
      std::cerr << fmt::format("{}: {} epochs not processed (first: {})\n", estimatorName(r.kind), r.refused.size(),
                               r.refused.front());
    const std::string label = columnLabel(r);
    realtime.push_back(evaluateRun(r, run.truth, EstimateKind::RealTime, fixed_only, label));
    if (isFactorGraph(r.kind)) smoothed.push_back(evaluateRun(r, run.truth, EstimateKind::Smoothed, fixed_only, label));
  }
  std::cout << formatComparison("Real-time estimates (newest state at each epoch), 2D error in ENU:", realtime) << "\n";
  if (timing) {
    std::vector<TimingRow> rows;
    for (const EstimatorRun& r : run.runs) {
      rows.push_back({columnLabel(r), summarize(r.update_times)});
    }
    std::cout << formatTimingTable("Time per update:", rows) << "\n";
  }
  for (const EstimatorRun& r : run.runs)
    if (isFactorGraph(r.kind) && !r.iterations.empty()) std::cout << iterationReport(r) << "\n";
  for (const EstimatorRun& r : run.runs)
    if (r.adaptive_window) std::cout << adaptiveWindowReport(r) << "\n";
  if (!smoothed.empty())
    std::cout << formatComparison("Smoothed FGO estimates (each state's final value), 2D error in ENU:", smoothed)
              << "\n";

  if (!record_dir.empty()) {
    try {
      RunRecordingOptions recording_options;
      recording_options.epoch_seconds = std::move(epoch_seconds);
      RecordingWriterOptions writer_options;
      writer_options.replace_existing = true;
      RecordingWriter writer(record_dir, writer_options);
      writer.write(recordingOf(run, log.records, recording_options));
      writer.close();
      std::cerr << "recording written to " << record_dir << "\n";
    } catch (const std::exception& e) {
      std::cerr << "canyon-offline: --record: " << e.what() << "\n";
      return 1;
    }
  }

  if (!sweep.empty()) {
    std::vector<ComparisonColumn> sweep_rt, sweep_sm;
    for (const std::optional<Window>& w : sweep) {
      OfflineRunOptions o;
      o.estimators = {EstimatorKind::FgoTc};
      if (w) o.window = *w;
      else o.adaptive_window = adaptive;
      const OfflineRun r = runOffline(log.records, options, o);
      const std::string label = w ? w->label() : adaptiveWindowLabel(adaptive);
      sweep_rt.push_back(evaluateRun(r.runs[0], r.truth, EstimateKind::RealTime, fixed_only, label));
      sweep_sm.push_back(evaluateRun(r.runs[0], r.truth, EstimateKind::Smoothed, fixed_only, label));
      if (!w) std::cout << adaptiveWindowReport(r.runs[0]) << "\n";
    }
    std::cout << formatComparison("FGO-TC window sweep, real-time estimates:", sweep_rt) << "\n";
    std::cout << formatComparison("FGO-TC window sweep, smoothed estimates:", sweep_sm) << "\n";
  }
  return 0;
}

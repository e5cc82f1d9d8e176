#pragma once
// Runs estimators over a time-ordered record stream, the way the server does, and keeps what
// the evaluation needs: the real-time estimate of every epoch (newest state when it was solved),
// the smoothed estimate of every state (its value when it left the window, or at the end of the
// run) and per-epoch residuals and processing time.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/estimation/adaptive_window.h"
#include "solver/estimation/estimator.h"
#include "solver/evaluation/update_timing.h"
#include "solver/evaluation/error_statistics.h"
#include "solver/log/log_record.h"

namespace canyon {

struct EstimatorRun {
  EstimatorKind kind;
  std::optional<Window> window;           // in force at the end (none for a filter)
  std::optional<AdaptiveWindowOptions> adaptive_window;  // FGO: adaptive at the end, within these bounds
  std::vector<Window> windows;            // FGO: the window each processed epoch's update used
  std::vector<bool> adaptive_windows;     // FGO: per processed epoch, whether the adaptive policy chose it
  std::vector<StateEstimate> realtime;    // newest state at each processed epoch
  std::vector<std::uint32_t> degraded;    // EpochResult::degraded of each processed epoch (empty: not known)
  std::vector<StateEstimate> smoothed;    // final estimate of every state (FGO); equals realtime for the EKF
  std::vector<EpochResiduals> residuals;  // at the real-time estimate, one per processed epoch
  std::vector<std::string> refused;       // reasons of epochs that were not processed
  std::vector<int> iterations;            // solver iterations of each processed epoch
  int unconverged = 0;                    // epochs whose update ended without converging (FGO)
  double seconds = 0;                     // processing time of all epochs (IMU buffering included)
  int epochs = 0;
  UpdateTimes update_times;               // per GNSS epoch offered (solver/evaluation/update_timing.h)
};

// A window change to apply before the epoch with this index (0-based count of epochs offered to
// the estimator), for reproducing a runtime change offline.
struct WindowChange {
  int before_epoch = 0;
  Window window = Window::batch();
  std::optional<AdaptiveWindowOptions> adaptive;  // set: adaptive within these bounds (window unused)
};

struct OfflineRunOptions {
  std::vector<EstimatorKind> estimators{std::begin(kAllEstimators), std::end(kAllEstimators)};
  std::optional<Window> window;             // overrides options.smoother.window for the FGOs
  std::optional<AdaptiveWindowOptions> adaptive_window;  // overrides both: the FGOs adaptive within these
  std::vector<WindowChange> window_changes; // applied to the FGOs
};

struct OfflineRun {
  std::vector<EstimatorRun> runs;           // in OfflineRunOptions::estimators order
  std::vector<GroundTruth> truth;
  const EstimatorRun* find(EstimatorKind k) const;
};

// Called after each processed epoch (for progress or streaming comparisons).
using EpochObserver = std::function<void(EstimatorKind, const EpochResult&)>;

OfflineRun runOffline(const std::vector<LogRecord>& records, const EstimatorOptions& options,
                      const OfflineRunOptions& run_options, const EpochObserver& observer = {});

// One line on how the run's updates converged: iterations per epoch (mean, median, 99th
// percentile, max) and how many epochs ended without converging.
std::string iterationReport(const EstimatorRun& run);

std::vector<TimedPosition> positionsOf(const std::vector<StateEstimate>& estimates);

}  // namespace canyon

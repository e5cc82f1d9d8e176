#pragma once
// The paper's Table 2 and Fig. 8 as text: per-estimator 2D error statistics and processing time
// (columns are estimators, rows are metrics), and the FGO window sweep.
#include <string>
#include <vector>

#include "solver/evaluation/error_statistics.h"
#include "solver/evaluation/offline_run.h"

namespace canyon {

enum class EstimateKind { RealTime, Smoothed };

struct ComparisonColumn {
  std::string label;        // e.g. "ekf-tc" or "fgo-tc 30 s"
  ErrorStatistics stats;
  double seconds = 0;       // processing time
  int epochs = 0;
};

// A run's column label: "ekf-tc", "fgo-tc 30 s", "fgo-lc batch" (the window in force at the end).
std::string columnLabel(const EstimatorRun& run);

ComparisonColumn evaluateRun(const EstimatorRun& run, const std::vector<GroundTruth>& truth, EstimateKind kind,
                             bool fixed_only = false, std::string label = {});

// Rows: mean, std, RMS, 95%, max, epochs, used time; one column per entry.
std::string formatComparison(const std::string& title, const std::vector<ComparisonColumn>& columns);

}  // namespace canyon

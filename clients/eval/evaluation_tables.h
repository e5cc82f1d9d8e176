#pragma once
// The tables canyon-eval prints: Table 2 (real-time estimates of every estimator; the FGOs'
// smoothed estimates in a separate, labelled table, never mixed with the filtered EKF) and the
// window sweep of Fig. 8 (one recording per window). Titles and labels are those canyon-offline
// prints, so a recording of an offline run gives the same text.
#include <string>
#include <vector>

#include "clients/eval/eval_inputs.h"
#include "solver/evaluation/comparison.h"

namespace canyon {

inline constexpr const char* kRealTimeTitle = "Real-time estimates (newest state at each epoch), 2D error in ENU:";
inline constexpr const char* kSmoothedTitle = "Smoothed FGO estimates (each state's final value), 2D error in ENU:";
inline constexpr const char* kSmoothedNote =
    "Smoothed FGO states were estimated with later data than the real-time ones; compare them with the "
    "filtered EKF only with that in mind.";

struct Table2 {
  std::vector<ComparisonColumn> realtime;  // every estimator in the recording
  std::vector<ComparisonColumn> smoothed;  // the FGOs only
};
Table2 table2(const LoadedRecording& recording, const std::vector<GroundTruth>& truth, bool fixed_only);

struct SweepColumn {
  std::string directory;
  Window window = Window::batch();
  ComparisonColumn realtime, smoothed;  // labelled by window ("5 s", "batch")
};
// One column per recording for `estimator` (a factor graph), in the order given. A recording
// without that estimator is an EvalInputError; two recordings of the same window get their
// directory added to the label.
std::vector<SweepColumn> sweepTable(const std::vector<LoadedRecording>& recordings, EstimatorKind estimator,
                                    const std::vector<GroundTruth>& truth, bool fixed_only);
std::string sweepTitle(EstimatorKind estimator, EstimateKind kind);  // "FGO-TC window sweep, real-time estimates:"

// The whole text report of the tables (what canyon-eval prints without --json).
std::string formatTable2(const Table2& table);
std::string formatSweep(EstimatorKind estimator, const std::vector<SweepColumn>& sweep);

}  // namespace canyon

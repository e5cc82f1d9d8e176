#pragma once
// Between offline runs and recordings, so that both are evaluated by the same code:
//   recordingOf: the rows an offline run would have published (what canyon-offline --record writes);
//   runsOf:      the estimator runs one vehicle's rows describe (what canyon-eval evaluates).
// runsOf(recordingOf(run)) gives back the run's real-time and smoothed positions, its windows and
// its processing time exactly, so a table from either path is the same.
#include <map>
#include <string>
#include <vector>

#include "solver/evaluation/offline_run.h"
#include "solver/evaluation/recording.h"
#include "solver/log/log_record.h"

namespace canyon {

struct RunRecordingOptions {
  std::string vehicle_id = "offline";  // offline runs have no vehicle; recordings need one
  // Processing time (s) of each epoch per estimator, for the status latencies (p50, p99). Leave
  // empty to write the latency cells empty.
  std::map<EstimatorKind, std::vector<double>> epoch_seconds;
};

// Estimates (real-time rows, then final rows of the FGOs), residuals (per satellite for TC, per
// ECEF axis for LC) and one status row per estimator at its last epoch. `inputs` are the records
// the run consumed (for the received counts).
Recording recordingOf(const OfflineRun& run, const std::vector<LogRecord>& inputs,
                      const RunRecordingOptions& options = {});

// Vehicle ids in order of first appearance in the estimates.
std::vector<std::string> vehiclesIn(const Recording& recording);

// One run per estimator that has real-time rows for `vehicle_id`, in kAllEstimators order:
// realtime and smoothed (final rows; the real-time rows for an EKF) in file order, residuals per
// epoch, window from the last real-time row, epochs = real-time rows, seconds = processing_s of
// the estimator's last status row (NaN when the recording has none).
std::vector<EstimatorRun> runsOf(const Recording& recording, const std::string& vehicle_id);

}  // namespace canyon

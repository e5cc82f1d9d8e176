#pragma once
// What canyon-eval evaluates: the ground truth (TRUTH records of a canonical log) and recordings
// (directories in docs/recording-format.md), each reduced to the estimator runs of one vehicle.
// Every failure throws EvalInputError with the file (and line) at fault and why.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/evaluation/offline_run.h"
#include "solver/evaluation/recording.h"

namespace canyon {

class EvalInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TruthOptions {
  bool lenient = false;  // true: rejected log lines are warnings (listed) instead of an error
};

// The TRUTH records of a canonical log, in file order. Rejected lines are an error unless
// `lenient`; problems are listed on `notes` either way. No TRUTH record at all is an error.
std::vector<GroundTruth> loadTruth(const std::string& log_path, const TruthOptions& options,
                                   std::vector<std::string>& notes);

struct LoadedRecording {
  std::string directory;
  std::string vehicle_id;
  Recording recording;
  std::vector<EstimatorRun> runs;  // runsOf(recording, vehicle_id)
  const EstimatorRun* find(EstimatorKind k) const;
};

// Reads a recording and picks its vehicle: `vehicle` when given (it must be there), otherwise
// the only one (several vehicles without a choice is an error naming them).
LoadedRecording loadRecording(const std::string& directory, const std::optional<std::string>& vehicle);

}  // namespace canyon

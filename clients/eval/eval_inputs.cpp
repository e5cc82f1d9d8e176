#include "clients/eval/eval_inputs.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "solver/evaluation/recorded_runs.h"
#include "solver/evaluation/recording_reader.h"
#include "solver/log/log_reader.h"

namespace canyon {

std::vector<GroundTruth> loadTruth(const std::string& log_path, const TruthOptions& options,
                                   std::vector<std::string>& notes) {
  if (!std::filesystem::is_regular_file(log_path))
    throw EvalInputError(fmt::format("{}: the truth log does not exist or is not a file", log_path));
  const Log log = readLogFile(log_path);
  int errors = 0;
  for (const LogIssue& issue : log.issues) {
    if (issue.severity == IssueSeverity::Error) ++errors;
    notes.push_back(describe(issue));
  }
  if (errors > 0 && !options.lenient)
    throw EvalInputError(fmt::format("{}: {} rejected line{} (listed above; --lenient-truth evaluates the rest)",
                                     log_path, errors, errors == 1 ? "" : "s"));
  std::vector<GroundTruth> truth;
  for (const LogRecord& r : log.records)
    if (const auto* t = std::get_if<GroundTruth>(&r)) truth.push_back(*t);
  if (truth.empty()) throw EvalInputError(fmt::format("{}: no TRUTH records to evaluate against", log_path));
  return truth;
}

const EstimatorRun* LoadedRecording::find(EstimatorKind k) const {
  for (const EstimatorRun& r : runs)
    if (r.kind == k) return &r;
  return nullptr;
}

LoadedRecording loadRecording(const std::string& directory, const std::optional<std::string>& vehicle) {
  LoadedRecording out;
  out.directory = directory;
  try {
    out.recording = readRecording(directory);
  } catch (const RecordingError& e) {
    throw EvalInputError(e.what());
  }
  const std::vector<std::string> vehicles = vehiclesIn(out.recording);
  if (vehicles.empty()) throw EvalInputError(fmt::format("{}: the recording holds no estimates", directory));
  if (vehicle) {
    if (std::find(vehicles.begin(), vehicles.end(), *vehicle) == vehicles.end())
      throw EvalInputError(fmt::format("{}: no estimates of vehicle '{}' (it holds: {})", directory, *vehicle,
                                       fmt::join(vehicles, ", ")));
    out.vehicle_id = *vehicle;
  } else {
    if (vehicles.size() > 1)
      throw EvalInputError(fmt::format("{}: the recording holds several vehicles ({}); choose one with --vehicle",
                                       directory, fmt::join(vehicles, ", ")));
    out.vehicle_id = vehicles.front();
  }
  out.runs = runsOf(out.recording, out.vehicle_id);
  return out;
}

}  // namespace canyon

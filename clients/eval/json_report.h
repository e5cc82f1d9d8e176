#pragma once
// canyon-eval --json: the same tables as the text output, as one JSON document for scripts.
// Numbers are in metres and seconds (non-finite ones, such as an unknown processing time, are
// null); a batch window is the string "batch".
#include <optional>
#include <string>
#include <vector>

#include "clients/eval/evaluation_tables.h"
#include "clients/eval/plot_tables.h"

namespace canyon {

struct EvalReport {
  std::string truth_path;
  GpsNanos time_origin = 0;                 // the first truth point; times below are relative to it
  std::optional<std::string> recording;     // Table 2's recording directory
  std::string vehicle_id;
  std::optional<Table2> table2;
  std::optional<EstimatorKind> sweep_estimator;
  std::vector<SweepColumn> sweep;
  std::vector<MixtureFigure> mixtures;
  std::vector<std::string> plots;           // PNG files written
};

std::string jsonReport(const EvalReport& report);

}  // namespace canyon

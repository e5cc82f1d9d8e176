#include "clients/eval/evaluation_tables.h"

#include <fmt/format.h>

#include <cctype>

namespace canyon {

Table2 table2(const LoadedRecording& recording, const std::vector<GroundTruth>& truth, bool fixed_only) {
  Table2 t;
  for (const EstimatorRun& r : recording.runs) {
    const std::string label = columnLabel(r);
    t.realtime.push_back(evaluateRun(r, truth, EstimateKind::RealTime, fixed_only, label));
    if (isFactorGraph(r.kind)) t.smoothed.push_back(evaluateRun(r, truth, EstimateKind::Smoothed, fixed_only, label));
  }
  return t;
}

std::vector<SweepColumn> sweepTable(const std::vector<LoadedRecording>& recordings, EstimatorKind estimator,
                                    const std::vector<GroundTruth>& truth, bool fixed_only) {
  std::vector<SweepColumn> sweep;
  for (const LoadedRecording& rec : recordings) {
    const EstimatorRun* run = rec.find(estimator);
    if (!run)
      throw EvalInputError(fmt::format("{}: no {} estimates for the window sweep", rec.directory,
                                       estimatorName(estimator)));
    if (!run->window)
      throw EvalInputError(fmt::format("{}: {} has no window to sweep (a filter)", rec.directory,
                                       estimatorName(estimator)));
    SweepColumn c;
    c.directory = rec.directory;
    c.window = *run->window;
    std::string label = c.window.label();
    for (const SweepColumn& other : sweep)
      if (other.window == c.window) label += " (" + rec.directory + ")";
    c.realtime = evaluateRun(*run, truth, EstimateKind::RealTime, fixed_only, label);
    c.smoothed = evaluateRun(*run, truth, EstimateKind::Smoothed, fixed_only, label);
    sweep.push_back(std::move(c));
  }
  return sweep;
}

std::string sweepTitle(EstimatorKind estimator, EstimateKind kind) {
  std::string name(estimatorName(estimator));
  for (char& ch : name) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return fmt::format("{} window sweep, {} estimates:", name, kind == EstimateKind::RealTime ? "real-time" : "smoothed");
}

std::string formatTable2(const Table2& table) {
  std::string out = formatComparison(kRealTimeTitle, table.realtime) + "\n";
  if (!table.smoothed.empty()) out += formatComparison(kSmoothedTitle, table.smoothed) + "\n" + kSmoothedNote + "\n\n";
  return out;
}

std::string formatSweep(EstimatorKind estimator, const std::vector<SweepColumn>& sweep) {
  std::vector<ComparisonColumn> rt, sm;
  for (const SweepColumn& c : sweep) {
    rt.push_back(c.realtime);
    sm.push_back(c.smoothed);
  }
  return formatComparison(sweepTitle(estimator, EstimateKind::RealTime), rt) + "\n" +
         formatComparison(sweepTitle(estimator, EstimateKind::Smoothed), sm) + "\n";
}

}  // namespace canyon

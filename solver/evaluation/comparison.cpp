#include "solver/evaluation/comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace canyon {

std::string columnLabel(const EstimatorRun& run) {
  std::string label(estimatorName(run.kind));
  if (run.adaptive_window) label += " " + adaptiveWindowLabel(*run.adaptive_window);
  else if (run.window) label += " " + run.window->label();
  return label;
}

ComparisonColumn evaluateRun(const EstimatorRun& run, const std::vector<GroundTruth>& truth, EstimateKind kind,
                             bool fixed_only, std::string label) {
  const auto& estimates = kind == EstimateKind::RealTime ? run.realtime : run.smoothed;
  std::vector<double> errors;
  for (const EpochError& e : horizontalErrors(positionsOf(estimates), truth, fixed_only)) errors.push_back(e.horizontal);
  ComparisonColumn c;
  c.label = label.empty() ? std::string(estimatorName(run.kind)) : std::move(label);
  c.stats = computeStatistics(std::move(errors));
  c.seconds = run.seconds;
  c.epochs = run.epochs;
  return c;
}

std::string formatComparison(const std::string& title, const std::vector<ComparisonColumn>& columns) {
  constexpr int kLabel = 14;
  // Cells are 14 wide, wider when a label needs it ("fgo-tc adaptive 5-30 s"), so columns stay apart.
  int cell = 14;
  for (const auto& c : columns) cell = std::max(cell, static_cast<int>(c.label.size()) + 2);
  std::string out = title + "\n";
  out += fmt::format("{:<{}}", "", kLabel);
  for (const auto& c : columns) out += fmt::format("{:>{}}", c.label, cell);
  out += "\n";
  auto row = [&](const char* name, auto value) {
    out += fmt::format("{:<{}}", name, kLabel);
    for (const auto& c : columns) out += fmt::format("{:>{}}", value(c), cell);
    out += "\n";
  };
  row("2D mean", [](const ComparisonColumn& c) { return fmt::format("{:.2f} m", c.stats.mean); });
  row("2D std", [](const ComparisonColumn& c) { return fmt::format("{:.2f} m", c.stats.std); });
  row("2D RMS", [](const ComparisonColumn& c) { return fmt::format("{:.2f} m", c.stats.rms); });
  row("2D 95%", [](const ComparisonColumn& c) { return fmt::format("{:.2f} m", c.stats.p95); });
  row("2D max", [](const ComparisonColumn& c) { return fmt::format("{:.2f} m", c.stats.max); });
  row("epochs", [](const ComparisonColumn& c) { return fmt::format("{}", c.stats.count); });
  // A recording without processing times (status.csv without processing_s) has NaN here.
  row("used time", [](const ComparisonColumn& c) {
    return std::isfinite(c.seconds) ? fmt::format("{:.3f} s", c.seconds) : std::string("n/a");
  });
  return out;
}

}  // namespace canyon

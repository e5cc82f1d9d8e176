#include "clients/eval/plot_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "clients/eval/evaluation_tables.h"
#include "solver/evaluation/error_statistics.h"

namespace canyon {
namespace {

// A CSV file written row by row; fails loudly rather than leaving a silently truncated table.
class CsvOut {
 public:
  CsvOut(const std::string& path, const std::string& header) : path_(path), out_(path, std::ios::binary) {
    if (!out_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path));
    out_ << header << "\n";
  }
  template <typename... Args>
  void row(fmt::format_string<Args...> format, Args&&... args) {
    out_ << fmt::format(format, std::forward<Args>(args)...) << "\n";
  }
  // Call once every row is written: a failure (disk full) then names the file.
  void finish() {
    out_.close();
    if (!out_) throw std::runtime_error(fmt::format("{}: write failed", path_));
  }

 private:
  std::string path_;
  std::ofstream out_;
};

struct Series {
  std::string name;
  std::string coupling;
  std::string kind;
  const std::vector<StateEstimate>* estimates;
};

// Every series a recording holds: real-time for all, smoothed for the FGOs.
std::vector<Series> seriesOf(const LoadedRecording& recording) {
  std::vector<Series> out;
  for (const EstimatorRun& r : recording.runs) {
    const std::string coupling(couplingName(couplingOf(r.kind)));
    out.push_back({columnLabel(r), coupling, "realtime", &r.realtime});
    if (isFactorGraph(r.kind)) out.push_back({columnLabel(r), coupling, "smoothed", &r.smoothed});
  }
  return out;
}

std::vector<TimedPosition> sortedPositions(const std::vector<StateEstimate>& estimates) {
  std::vector<TimedPosition> p = positionsOf(estimates);
  std::stable_sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return p;
}

std::string panelName(const ResidualMixture& m) { return std::string(systemName(m.system)); }

}  // namespace

PlotFrame plotFrameOf(const std::vector<GroundTruth>& truth, bool fixed_only) {
  PlotFrame f;
  f.fixed_only = fixed_only;
  if (truth.empty()) return f;
  const auto first = std::min_element(truth.begin(), truth.end(),
                                      [](const GroundTruth& a, const GroundTruth& b) { return a.time < b.time; });
  f.time_origin = first->time;
  f.ecef_origin = first->position;
  return f;
}

void writeTracks(const std::string& path, const std::vector<GroundTruth>& truth, const LoadedRecording& recording,
                 const PlotFrame& frame) {
  const EnuFrame enu(frame.ecef_origin);
  CsvOut out(path, "series,coupling,kind,time_s,east_m,north_m,up_m");
  for (const GroundTruth& t : truth) {
    const Vec3 p = enu.toEnu(t.position);
    out.row("truth,,truth,{},{},{},{}", secondsBetween(frame.time_origin, t.time), p.x(), p.y(), p.z());
  }
  for (const Series& s : seriesOf(recording))
    for (const TimedPosition& e : sortedPositions(*s.estimates)) {
      const Vec3 p = enu.toEnu(e.position);
      out.row("{},{},{},{},{},{},{}", s.name, s.coupling, s.kind, secondsBetween(frame.time_origin, e.time), p.x(),
              p.y(), p.z());
    }
  out.finish();
}

void writeErrors(const std::string& path, const std::vector<GroundTruth>& truth, const LoadedRecording& recording,
                 const PlotFrame& frame) {
  CsvOut out(path, "series,coupling,kind,time_s,error_m,east_m,north_m");
  for (const Series& s : seriesOf(recording))
    for (const EpochError& e : horizontalErrors(sortedPositions(*s.estimates), truth, frame.fixed_only))
      out.row("{},{},{},{},{},{},{}", s.name, s.coupling, s.kind, secondsBetween(frame.time_origin, e.time),
              e.horizontal, e.enu.x(), e.enu.y());
  out.finish();
}

void writeErrorCdf(const std::string& path, const std::vector<GroundTruth>& truth, const LoadedRecording& recording,
                   const PlotFrame& frame) {
  CsvOut out(path, "series,coupling,kind,error_m,fraction");
  for (const Series& s : seriesOf(recording)) {
    std::vector<double> errors;
    for (const EpochError& e : horizontalErrors(positionsOf(*s.estimates), truth, frame.fixed_only))
      errors.push_back(e.horizontal);
    std::sort(errors.begin(), errors.end());
    for (std::size_t i = 0; i < errors.size(); ++i)
      out.row("{},{},{},{},{}", s.name, s.coupling, s.kind, errors[i],
              static_cast<double>(i + 1) / static_cast<double>(errors.size()));
  }
  out.finish();
}

void writeSweepErrors(const std::string& path, const std::vector<GroundTruth>& truth,
                      const std::vector<LoadedRecording>& sweep, EstimatorKind estimator, const PlotFrame& frame) {
  CsvOut out(path, "window,kind,time_s,error_m");
  for (const LoadedRecording& rec : sweep) {
    const EstimatorRun* run = rec.find(estimator);
    if (!run || !run->window) continue;  // sweepTable already said why
    const std::string window = run->window->label();
    for (const auto& [kind, estimates] : {std::pair{"realtime", &run->realtime}, std::pair{"smoothed", &run->smoothed}})
      for (const EpochError& e : horizontalErrors(sortedPositions(*estimates), truth, frame.fixed_only))
        out.row("{},{},{},{}", window, kind, secondsBetween(frame.time_origin, e.time), e.horizontal);
  }
  out.finish();
}

void writeMixtureTables(const std::string& histogram_path, const std::string& curve_path,
                        const std::string& components_path, const std::vector<MixtureFigure>& figures,
                        const PlotFrame& frame) {
  CsvOut hist(histogram_path, "figure,panel,bin_lower_m,bin_upper_m,count");
  CsvOut curve(curve_path, "figure,panel,x_m,count");
  CsvOut comp(components_path,
              "figure,panel,source,window_s,start_s,end_s,samples,component,weight,mean_m,sigma_m,converged");
  for (const MixtureFigure& f : figures)
    for (const ResidualMixture& m : f.panels) {
      const std::string panel = panelName(m);
      for (std::size_t i = 0; i < m.histogram.counts.size(); ++i) {
        const int bin = static_cast<int>(i);
        hist.row("{},{},{},{},{}", f.id, panel, m.histogram.binLower(bin), m.histogram.binUpper(bin),
                 m.histogram.counts[i]);
      }
      for (const CurvePoint& p : m.curve) curve.row("{},{},{},{}", f.id, panel, p.x, p.count);
      for (std::size_t j = 0; j < m.fit.components.size(); ++j) {
        const GaussianComponent& c = m.fit.components[j];
        comp.row("{},{},{},{},{},{},{},{},{},{},{},{}", f.id, panel, m.source, m.window_s,
                 secondsBetween(frame.time_origin, m.start), secondsBetween(frame.time_origin, m.end), m.fit.samples,
                 j + 1, c.weight, c.mean, c.sigma, m.fit.converged ? 1 : 0);
      }
    }
  hist.finish();
  curve.finish();
  comp.finish();
}

}  // namespace canyon

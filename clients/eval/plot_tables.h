#pragma once
// The CSV files canyon-eval writes next to its PNGs: every number a plot shows, computed here, so
// that the plotting scripts (plots/*.py) only draw. Times are seconds after the first truth point;
// ENU is metres in the tangent frame at that point. Each function throws std::runtime_error
// naming the file when it cannot be written.
#include <string>
#include <vector>

#include "clients/eval/eval_inputs.h"
#include "clients/eval/residual_mixtures.h"
#include "solver/geodesy.h"

namespace canyon {

struct PlotFrame {
  GpsNanos time_origin = 0;
  Vec3 ecef_origin = Vec3::Zero();
  bool fixed_only = false;  // truth points marked float are not used for errors
};
PlotFrame plotFrameOf(const std::vector<GroundTruth>& truth, bool fixed_only);

// series,coupling,kind,time_s,east_m,north_m,up_m: the truth, then every estimator's real-time
// and (FGO) smoothed positions.
void writeTracks(const std::string& path, const std::vector<GroundTruth>& truth, const LoadedRecording& recording,
                 const PlotFrame& frame);
// series,coupling,kind,time_s,error_m,east_m,north_m: 2D error of every estimate matched with truth.
void writeErrors(const std::string& path, const std::vector<GroundTruth>& truth, const LoadedRecording& recording,
                 const PlotFrame& frame);
// series,coupling,kind,error_m,fraction: the empirical CDF of each series' 2D error.
void writeErrorCdf(const std::string& path, const std::vector<GroundTruth>& truth, const LoadedRecording& recording,
                   const PlotFrame& frame);
// window,kind,time_s,error_m: 2D error over time of one estimator in each sweep recording.
void writeSweepErrors(const std::string& path, const std::vector<GroundTruth>& truth,
                      const std::vector<LoadedRecording>& sweep, EstimatorKind estimator, const PlotFrame& frame);

// A residual figure (one per window length and source), one panel per constellation.
struct MixtureFigure {
  std::string id;  // e.g. "residuals_fgo-tc_30s"; also the PNG's name
  std::vector<ResidualMixture> panels;
};
// Three tables keyed by figure and panel: histogram bins, the fitted curve, the components.
void writeMixtureTables(const std::string& histogram_path, const std::string& curve_path,
                        const std::string& components_path, const std::vector<MixtureFigure>& figures,
                        const PlotFrame& frame);

}  // namespace canyon

// canyon-eval: evaluates recordings (canyon-record, canyon-offline --record) against ground truth.
// Prints the paper's Table 2 (real-time estimates; the FGOs' smoothed ones in their own table), the
// window sweep of Fig. 8 and the residual mixtures of Figs. 10-12, and with --plots writes the
// CSV tables and PNG figures. Exit status: 0 done, 1 an input is missing or malformed, 2 a bad
// command line, 3 a plot could not be made.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "clients/eval/eval_inputs.h"
#include "clients/eval/evaluation_tables.h"
#include "clients/eval/json_report.h"
#include "clients/eval/plot_runner.h"
#include "clients/eval/plot_tables.h"
#include "clients/eval/residual_mixtures.h"
#include "solver/evaluation/csv_table_reader.h"
#include "solver/evaluation/error_statistics.h"

namespace {

using namespace canyon;

constexpr int kInputError = 1, kUsageError = 2, kPlotError = 3;

struct Arguments {
  std::string recording;
  std::string truth;
  std::vector<std::string> sweep;
  std::string sweep_estimator = "fgo-tc";
  std::optional<std::string> vehicle;
  bool fixed_only = false, lenient_truth = false, json = false;
  std::string plots;
  std::string residual_estimator = "fgo-tc";
  std::optional<double> residual_epoch;
  std::vector<double> residual_windows;
  int bins = 40;
  std::string true_errors;
  PlotRunner runner = defaultPlotRunner();
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

EstimatorKind factorGraphNamed(const std::string& name, const char* option) {
  const auto k = parseEstimatorKind(name);
  if (!k || !isFactorGraph(*k)) throw UsageError(fmt::format("{}: '{}' is not fgo-lc or fgo-tc", option, name));
  return *k;
}

// The paper's epoch D is an error peak with the longest residual window behind it: the time of
// the estimator's largest real-time 2D error among epochs at least `behind_s` after its first
// one (the start, where every estimator is still converging, would win otherwise), or its last
// epoch when the run is shorter than that.
std::optional<GpsNanos> worstEpoch(const EstimatorRun& run, const std::vector<GroundTruth>& truth, bool fixed_only,
                                   double behind_s) {
  const std::vector<EpochError> errors = horizontalErrors(positionsOf(run.realtime), truth, fixed_only);
  if (errors.empty()) return std::nullopt;
  const GpsNanos first = errors.front().time;
  std::optional<GpsNanos> worst;
  double largest = -1;
  for (const EpochError& e : errors)
    if (secondsBetween(first, e.time) >= behind_s && e.horizontal > largest) {
      largest = e.horizontal;
      worst = e.time;
    }
  return worst ? worst : errors.back().time;
}

std::string figureId(const std::string& prefix, double window_s) { return fmt::format("{}_{:g}s", prefix, window_s); }

struct ResidualAnalysis {
  std::vector<MixtureFigure> figures;
  std::vector<std::pair<double, GpsNanos>> windows;  // (length, end) for the sweep plot's shading
  std::string text;
};

// Figs. 10-12: residuals of one recording and, when given, the true errors, per window length.
ResidualAnalysis analyseResiduals(const Arguments& a, const LoadedRecording& source, const std::vector<GroundTruth>& truth,
                                  const PlotFrame& frame) {
  ResidualAnalysis out;
  const EstimatorKind estimator = *parseEstimatorKind(a.residual_estimator);
  const bool asked = a.residual_epoch || !a.residual_windows.empty() || !a.true_errors.empty();
  const EstimatorRun* run = source.find(estimator);
  const std::vector<PseudorangeValue> residuals = residualValues(source.recording, source.vehicle_id, estimator);
  if (!run || residuals.empty()) {
    if (asked)
      throw EvalInputError(fmt::format("{}: no pseudorange residuals of {} for the residual histograms",
                                       source.directory, a.residual_estimator));
    return out;
  }
  const std::vector<double> windows = a.residual_windows.empty() ? std::vector<double>{30, 256} : a.residual_windows;
  GpsNanos epoch = 0;
  if (a.residual_epoch) {
    epoch = frame.time_origin + fromSeconds(*a.residual_epoch);
  } else {
    const auto worst = worstEpoch(*run, truth, a.fixed_only, *std::max_element(windows.begin(), windows.end()));
    if (!worst) return out;
    epoch = *worst;
  }
  std::vector<PseudorangeValue> true_errors;
  if (!a.true_errors.empty()) {
    try {
      true_errors = readTrueErrors(a.true_errors);
    } catch (const RecordingError& e) {
      throw EvalInputError(e.what());
    }
  }
  const std::string source_name = a.residual_estimator + " residuals";
  out.text = fmt::format("Pseudorange {} in windows ending at epoch t = {:.1f} s{}, mixtures fitted by EM "
                         "(Figs. 10-12):\n",
                         a.true_errors.empty() ? "residuals" : "errors and residuals",
                         secondsBetween(frame.time_origin, epoch),
                         a.residual_epoch ? "" : fmt::format(" (largest real-time {} error with the longest window "
                                                             "behind it)", a.residual_estimator));
  for (double w : windows) {
    MixtureRequest request;
    request.epoch = epoch;
    request.window_s = w;
    request.bins = a.bins;
    out.windows.push_back({w, epoch});
    if (!true_errors.empty()) {
      MixtureFigure f{figureId("true_errors", w), fitMixtures(true_errors, "true errors", request)};
      if (f.panels.empty())
        throw EvalInputError(fmt::format("{}: no true errors in the {:g} s up to t = {:.1f} s", a.true_errors, w,
                                         secondsBetween(frame.time_origin, epoch)));
      out.text += formatMixtures(f.panels, frame.time_origin);
      out.figures.push_back(std::move(f));
    }
    MixtureFigure f{figureId("residuals_" + a.residual_estimator, w), fitMixtures(residuals, source_name, request)};
    if (f.panels.empty())
      throw EvalInputError(fmt::format("{}: no {} in the {:g} s up to t = {:.1f} s", source.directory, source_name, w,
                                       secondsBetween(frame.time_origin, epoch)));
    out.text += formatMixtures(f.panels, frame.time_origin);
    out.figures.push_back(std::move(f));
  }
  return out;
}

std::string inPlots(const Arguments& a, const std::string& file) {
  return (std::filesystem::path(a.plots) / file).string();
}

// Writes the CSV tables and runs the plotting scripts; returns the PNGs made.
std::vector<std::string> makePlots(const Arguments& a, const std::vector<GroundTruth>& truth,
                                   const std::optional<LoadedRecording>& main_recording,
                                   const std::vector<LoadedRecording>& sweep, const ResidualAnalysis& residuals,
                                   const PlotFrame& frame) {
  std::error_code ec;
  std::filesystem::create_directories(a.plots, ec);
  if (!std::filesystem::is_directory(a.plots)) throw PlotError(fmt::format("{}: cannot create the plot directory", a.plots));
  std::vector<std::string> pngs;
  auto plot = [&](const std::string& script, std::vector<std::string> args, const std::string& png_name) {
    const std::string png = inPlots(a, png_name);
    args.push_back("--out");
    args.push_back(png);
    runPlot(a.runner, script, args, png);
    pngs.push_back(png);
  };

  if (main_recording) {
    const std::string tracks = inPlots(a, "enu_tracks.csv"), errors = inPlots(a, "errors_2d.csv"),
                      cdf = inPlots(a, "error_cdf.csv");
    writeTracks(tracks, truth, *main_recording, frame);
    writeErrors(errors, truth, *main_recording, frame);
    writeErrorCdf(cdf, truth, *main_recording, frame);
    for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
      const bool present = std::any_of(main_recording->runs.begin(), main_recording->runs.end(),
                                       [&](const EstimatorRun& r) { return couplingOf(r.kind) == c; });
      if (!present) continue;
      std::string name(couplingName(c));
      std::string lower = name == "LC" ? "lc" : "tc";
      plot("plot_trajectory.py", {"--tracks", tracks, "--errors", errors, "--coupling", name},
           "trajectory_" + lower + ".png");
    }
    plot("plot_error_cdf.py", {"--cdf", cdf}, "error_cdf.png");
  }
  if (!sweep.empty()) {
    const std::string errors = inPlots(a, "sweep_errors.csv");
    writeSweepErrors(errors, truth, sweep, factorGraphNamed(a.sweep_estimator, "--sweep-estimator"), frame);
    std::vector<std::string> args = {"--errors", errors, "--estimator", a.sweep_estimator};
    for (const auto& [w, end] : residuals.windows) {
      args.push_back("--shade");
      args.push_back(fmt::format("{},{},{:g} s window", secondsBetween(frame.time_origin, end) - w,
                                 secondsBetween(frame.time_origin, end), w));
    }
    plot("plot_window_sweep.py", args, "window_sweep.png");
  }
  if (!residuals.figures.empty()) {
    const std::string hist = inPlots(a, "residual_histograms.csv"), curve = inPlots(a, "residual_curves.csv"),
                      comp = inPlots(a, "residual_mixtures.csv");
    writeMixtureTables(hist, curve, comp, residuals.figures, frame);
    for (const MixtureFigure& f : residuals.figures)
      plot("plot_residuals.py", {"--histograms", hist, "--curves", curve, "--components", comp, "--figure", f.id},
           f.id + ".png");
  }
  return pngs;
}

int run(const Arguments& a) {
  if (a.recording.empty() && a.sweep.empty()) throw UsageError("give a recording directory, --sweep DIR..., or both");
  if (!parseEstimatorKind(a.residual_estimator) || couplingOf(*parseEstimatorKind(a.residual_estimator)) != Coupling::Tight)
    throw UsageError(fmt::format("--residual-estimator: '{}' is not ekf-tc or fgo-tc", a.residual_estimator));
  for (double w : a.residual_windows)
    if (!(w > 0)) throw UsageError(fmt::format("--residual-window: {} is not > 0 seconds", w));
  const EstimatorKind sweep_estimator = factorGraphNamed(a.sweep_estimator, "--sweep-estimator");

  std::vector<std::string> notes;
  std::vector<GroundTruth> truth;
  try {
    truth = loadTruth(a.truth, TruthOptions{a.lenient_truth}, notes);
  } catch (const EvalInputError&) {
    for (const std::string& n : notes) std::cerr << n << "\n";
    throw;
  }
  for (const std::string& n : notes) std::cerr << n << "\n";
  const PlotFrame frame = plotFrameOf(truth, a.fixed_only);

  EvalReport report;
  report.truth_path = a.truth;
  report.time_origin = frame.time_origin;
  std::string text;
  std::optional<LoadedRecording> main_recording;
  if (!a.recording.empty()) {
    main_recording = loadRecording(a.recording, a.vehicle);
    report.recording = a.recording;
    report.vehicle_id = main_recording->vehicle_id;
    report.table2 = table2(*main_recording, truth, a.fixed_only);
    for (const ComparisonColumn& c : report.table2->realtime)
      if (c.stats.count == 0)
        std::cerr << fmt::format("canyon-eval: {}: no {} estimate matches a truth point in time\n", a.recording,
                                 c.label);
    text += formatTable2(*report.table2);
  }
  std::vector<LoadedRecording> sweep;
  for (const std::string& dir : a.sweep) sweep.push_back(loadRecording(dir, a.vehicle));
  if (!sweep.empty()) {
    report.sweep_estimator = sweep_estimator;
    report.sweep = sweepTable(sweep, sweep_estimator, truth, a.fixed_only);
    text += formatSweep(sweep_estimator, report.sweep);
  }
  const LoadedRecording& residual_source = main_recording ? *main_recording : sweep.back();
  const ResidualAnalysis residuals = analyseResiduals(a, residual_source, truth, frame);
  report.mixtures = residuals.figures;
  text += residuals.text;

  if (!a.plots.empty()) {
    try {
      report.plots = makePlots(a, truth, main_recording, sweep, residuals, frame);
    } catch (const std::exception& e) {
      std::cerr << "canyon-eval: plot failed: " << e.what() << "\n";
      std::cout << (a.json ? jsonReport(report) : text);
      return kPlotError;
    }
    text += fmt::format("\nPlots ({} PNG files and their CSV tables) written to {}\n", report.plots.size(), a.plots);
  }
  std::cout << (a.json ? jsonReport(report) : text);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments a;
  CLI::App app{
      "canyon-eval: evaluate recordings of canyon's estimators against ground truth.\n"
      "Prints the paper's Table 2 (2D error in ENU: mean, std, RMS, 95%, max, epochs, used time) for the real-time\n"
      "estimates of every estimator and, separately, for the FGOs' smoothed estimates; the window sweep of Fig. 8\n"
      "(one recording per window); and three-component Gaussian mixtures fitted by EM to the pseudorange\n"
      "residuals of the W seconds up to a chosen epoch, per constellation (Figs. 10-12). With --plots it writes\n"
      "PNG figures and the CSV tables behind them. A recording is a directory of estimates.csv, residuals.csv and\n"
      "status.csv (docs/recording-format.md), written by canyon-record or canyon-offline --record.\n"
      "Exit status: 0 done, 1 an input is missing or malformed, 2 a bad command line, 3 a plot could not be made."};
  app.add_option("recording", a.recording, "recording directory for Table 2 (and the residual histograms)");
  app.add_option("-t,--truth", a.truth, "canonical log whose TRUTH records are the ground truth (docs/log-format.md)")
      ->required();
  app.add_option("--sweep", a.sweep, "recordings of one FGO at different windows, each labelled by its window (Fig. 8)")
      ->expected(1, -1);
  app.add_option("--sweep-estimator", a.sweep_estimator, "estimator compared in the sweep: fgo-tc or fgo-lc")
      ->capture_default_str();
  app.add_option("--vehicle", a.vehicle, "vehicle id to evaluate when a recording holds several");
  app.add_flag("--fixed-only", a.fixed_only, "evaluate only against truth points marked fixed (RTK fix)");
  app.add_flag("--lenient-truth", a.lenient_truth,
               "evaluate even when the truth log has rejected lines (they are listed); default: refuse");
  app.add_option("--plots", a.plots, "directory for the PNG figures and their CSV tables (created if needed)");
  app.add_option("--residual-estimator", a.residual_estimator,
                 "tightly coupled estimator whose residuals are histogrammed: fgo-tc or ekf-tc")
      ->capture_default_str();
  app.add_option("--residual-epoch", a.residual_epoch,
                 "epoch T (seconds after the first truth point) that ends the residual windows; default: the "
                 "epoch of the residual estimator's largest real-time error");
  app.add_option("--residual-window", a.residual_windows,
                 "length W in seconds of a residual window (T - W, T]; repeat for several (default: 30 and 256)")
      ->expected(1)
      ->take_all();
  app.add_option("--histogram-bins", a.bins, "bins of each residual histogram")->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--true-errors", a.true_errors,
                 "CSV of true pseudorange errors (time_ns,system,prn,error_m) for Fig. 10, e.g. of a simulated log");
  app.add_flag("--json", a.json, "print the tables as one JSON document instead of text");
  app.add_option("--python", a.runner.python, "Python interpreter with matplotlib for the plots")->capture_default_str();
  app.add_option("--plot-scripts", a.runner.script_dir, "directory of the plot_*.py scripts")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kUsageError;
  }
  try {
    return run(a);
  } catch (const UsageError& e) {
    std::cerr << "canyon-eval: " << e.what() << "\n";
    return kUsageError;
  } catch (const PlotError& e) {
    std::cerr << "canyon-eval: plot failed: " << e.what() << "\n";
    return kPlotError;
  } catch (const std::exception& e) {
    std::cerr << "canyon-eval: " << e.what() << "\n";
    return kInputError;
  }
}

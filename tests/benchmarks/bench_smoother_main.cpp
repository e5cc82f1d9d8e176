// canyon-bench-smoother: per-epoch update time of the smoothers on the same FGO-TC problem (the
// same factors, the same machine, one run), as p50 / p99 tables per window with ratios, and the
// whole-log time of a 1-hour batch run; the targets of the incremental smoother are checked and
// reported as met or missed. --quick runs a short version (well under a minute) that CI uses as a
// smoke test. docs/performance.md has the figures and how to read them.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bench_scenario.h"
#include "smoother_runs.h"
#include "strapdown_runs.h"

namespace canyon::bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string windowLabel(double w) { return Window::ofSeconds(w).label(); }  // infinity: batch

struct Cell {
  Percentiles cpu, wall;
  double gap_to_reference = std::nan("");  // m, largest window-state position gap
};

std::string loadAverage() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "n/a";
  char text[64] = {0};
  if (!std::fgets(text, sizeof text, f)) text[0] = 0;
  std::fclose(f);
  std::string s(text);
  return s.substr(0, s.find(' ', s.find(' ', s.find(' ') + 1) + 1));
}

struct RunOptions {
  bool quick = false;
  double duration_s = 900;           // of the per-epoch runs
  std::vector<double> windows;       // empty: the default set (0 or a negative value: batch)
  std::vector<std::string> solvers;  // empty: all
  bool whole_log = true;
  double wildfire_threshold = std::nan("");  // NaN: the configured one
  bool robust = false;               // the robust-update cases instead of the solver comparison
  bool ublox = false;                // issue 15's problem shape beside the 1 Hz case
  bool strapdown = false;            // issue 12's strapdown INS state at a 30 s window
};

// The robust update at a 30 s window: GPS and BeiDou, the open-sky drive at 1 Hz (about 23
// signals an epoch) and the urban drive (NLOS in the data, fewer signals) at 1 Hz and 5 Hz; and
// the u-blox shape (5 Hz, GPS + GLONASS, no IMU, about 15 signals). Each loss on the incremental
// Cholesky path; iterations per update and how many ended without converging beside the times.
int runRobust(const RunOptions& ro) {
  const double duration = ro.quick ? 60 : std::min(ro.duration_s, 300.0);
  enum class Data { OpenSky, Urban, Ublox };
  struct Case { const char* name; double rate_hz; Data data; };
  const Case cases[] = {{"1 Hz, open sky", 1, Data::OpenSky},
                        {"1 Hz, urban", 1, Data::Urban},
                        {"5 Hz, urban", 5, Data::Urban},
                        {"5 Hz, GPS+GLONASS", 5, Data::Ublox}};
  std::printf("canyon-bench-smoother --robust: FGO-TC on the bundled scenario, open sky and urban (NLOS and "
              "multipath), %g s drive, 30 s window, incremental Cholesky; load average %s\n",
              duration, loadAverage().c_str());
  std::printf("per-epoch update time, ms of thread CPU time, over the epochs after the window has filled\n\n");
  std::printf("%-20s %-8s %7s %9s %9s %9s %9s %9s %12s\n", "case", "loss", "sats", "p50", "p99", "max", "iter p50",
              "iter max", "unconverged");
  bool met = true;
  for (const Case& c : cases) {
    if (ro.ublox && c.data != Data::Ublox) continue;  // --robust --ublox: that shape only
    for (LossKind loss : {LossKind::None, LossKind::Huber, LossKind::Cauchy, LossKind::Mixture}) {
      EstimatorOptions options = c.data == Data::Ublox ? ubloxShapedOptions() : benchmarkOptions();
      options.gnss.pseudorange_loss.kind = loss;
      options.gnss.pseudorange_loss.scale = loss == LossKind::Cauchy ? 2.3849 : 1.345;
      const TcProblem problem = c.data == Data::Urban   ? urbanProblem(duration, c.rate_hz, false, options)
                                : c.data == Data::Ublox ? ubloxShapedProblem(duration, options)
                                                        : buildTcProblem(openSkyLog(duration).records, options);
      auto smoother = makeSolver(Solver::IncrementalCholesky, 30, options);
      const EpochTimes t = replay(*smoother, problem, 0, false);
      const size_t from = static_cast<size_t>(30 * c.rate_hz) + 1;
      const Percentiles p = percentiles(t.cpu_s, from), it = percentiles(t.iterations, from);
      std::printf("%-20s %-8s %7.1f %9.3f %9.3f %9.3f %9.0f %9.0f %12d\n", c.name, std::string(lossName(loss)).c_str(),
                  problem.mean_satellites, p.p50 * 1e3, p.p99 * 1e3, p.max * 1e3, it.p50, it.max, t.unconverged);
      std::fflush(stdout);
      if (loss != LossKind::None) met &= p.p50 <= 1e-3 && p.p99 <= 5e-3;
    }
  }
  if (!ro.quick) std::printf("\ntarget, robust losses: p50 <= 1 ms and p99 <= 5 ms per epoch: %s\n", met ? "met" : "MISSED");
  return 0;
}

// Issue 15's problem shape (5 Hz, GPS + GLONASS, about 15 satellites, no IMU; 1372 epochs like
// its urban log) beside today's 1 Hz open-sky case (GPS + BeiDou, IMU), the Gaussian model, at
// the windows real-time users run: p50 / p99 / max over the epochs after the window filled, and
// the total of all updates (the figure the issue compares with GTSAM's).
int runUblox(const RunOptions& ro) {
  struct Shape { const char* name; TcProblem problem; double rate_hz; };
  const double ublox_s = ro.quick ? 60 : 1372 / 5.0 - 0.1;  // 1372 epochs at 5 Hz
  const double today_s = ro.quick ? 120 : ro.duration_s;
  const Shape shapes[] = {{"1 Hz, GPS+BeiDou, IMU", openSkyProblem(today_s), 1},
                          {"5 Hz, GPS+GLONASS, no IMU", ubloxShapedProblem(ublox_s, ubloxShapedOptions()), 5}};
  std::vector<double> windows = ro.quick ? std::vector<double>{1, 30} : std::vector<double>{1, 5, 10, 30, kInf};
  if (!ro.windows.empty()) {
    windows.clear();
    for (double w : ro.windows) windows.push_back(w > 0 ? w : kInf);
  }
  std::vector<Solver> solvers;
  for (Solver s : {Solver::IncrementalCholesky, Solver::IncrementalQr})
    if (ro.solvers.empty() || std::find(ro.solvers.begin(), ro.solvers.end(), solverName(s)) != ro.solvers.end())
      solvers.push_back(s);
  std::printf("canyon-bench-smoother --ublox: FGO-TC, Gaussian model, open sky; load average %s\n", loadAverage().c_str());
  for (const Shape& shape : shapes)
    std::printf("  %-27s %5zu epochs, %.1f pseudoranges per epoch from %d constellations\n", shape.name,
                shape.problem.epochs.size(), shape.problem.mean_satellites, shape.problem.constellations);
  std::printf("per-epoch update time (update() and reading the newest estimate), ms of thread CPU time, over the "
              "epochs after the window has filled; total: all updates, s of thread CPU [wall]\n\n");
  std::printf("%-27s %-7s %-22s %9s %9s %9s %18s\n", "shape", "window", "solver", "p50", "p99", "max", "total s [wall]");
  for (const Shape& shape : shapes)
    for (double w : windows)
      for (Solver s : solvers) {
        const EstimatorOptions options = shape.rate_hz == 5 ? ubloxShapedOptions() : benchmarkOptions();
        auto smoother = makeSolver(s, w, options);
        const EpochTimes t = replay(*smoother, shape.problem, 0, false);
        const size_t from = std::isfinite(w) ? static_cast<size_t>(w * shape.rate_hz) + 1 : 0;
        const Percentiles p = percentiles(t.cpu_s, from);
        std::printf("%-27s %-7s %-22s %9.3f %9.3f %9.3f %8.3f [%7.3f]\n", shape.name, windowLabel(w).c_str(),
                    solverName(s).c_str(), p.p50 * 1e3, p.p99 * 1e3, p.max * 1e3, t.total_cpu_s, t.total_wall_s);
        std::fflush(stdout);
      }
  std::printf("\nload average at the end %s\n", loadAverage().c_str());
  return 0;
}

// Issue 12's strapdown INS state: 1 Hz states with canyon-sim's 100 Hz raw IMU preintegrated
// between them, LC (position fixes) and TC (pseudoranges), a 30 s window, both incremental paths:
// the update, the strapdown interval (strapdownInterval(): preintegration, random walks, the
// predicted state) and the preintegration alone, each p50 / p99 over the epochs after the window filled.
int runStrapdown(const RunOptions& ro) {
  const double window = 30, duration = ro.quick ? 60 : std::min(ro.duration_s, 300.0);
  std::vector<Solver> solvers;
  for (Solver s : {Solver::IncrementalCholesky, Solver::IncrementalQr})
    if (ro.solvers.empty() || std::find(ro.solvers.begin(), ro.solvers.end(), solverName(s)) != ro.solvers.end())
      solvers.push_back(s);
  std::printf("canyon-bench-smoother --strapdown: strapdown INS state, canyon-sim's raw IMU, %g s drive, 1 Hz states, "
              "%g s window; load average %s\n", duration, window, loadAverage().c_str());
  std::printf("ms of thread CPU time over the epochs after the window has filled: the update (update() and reading "
              "the newest estimate), the strapdown interval, the preintegration alone\n\n");
  std::printf("%-6s %-22s %5s %5s %9s %9s %9s %8s %8s %12s %9s %7s %12s %12s %12s\n", "layout", "solver", "dim", "imu",
              "p50", "p99", "max", "iter p50", "iter max", "unconverged", "relin p50", "refact", "interval p50",
              "interval p99", "preint p50");
  bool met = true;
  for (Coupling c : {Coupling::Loose, Coupling::Tight})
    for (Solver s : solvers) {
      const StrapdownTimes t = replayStrapdown(c, s, window, duration);
      const size_t from = static_cast<size_t>(window);
      const Percentiles u = percentiles(t.update_s, from), it = percentiles(t.iterations, from);
      const Percentiles in = percentiles(t.interval_s, from), pre = percentiles(t.preintegration_s, from);
      std::printf("%-6s %-22s %5d %5d %9.3f %9.3f %9.3f %8.0f %8.0f %12d %9.0f %7d %12.3f %12.3f %12.3f\n",
                  std::string(couplingName(c)).c_str(), solverName(s).c_str(), t.state_dimension,
                  t.imu_samples_per_interval, u.p50 * 1e3, u.p99 * 1e3, u.max * 1e3, it.p50, it.max, t.unconverged,
                  percentiles(t.relinearized, from).p50, t.refactorizations, in.p50 * 1e3, in.p99 * 1e3,
                  pre.p50 * 1e3);
      std::fflush(stdout);
      met &= u.p50 <= 0.3e-3 && u.p99 <= 1e-3;
    }
  if (!ro.quick) std::printf("\ntarget, update: p50 <= 0.3 ms and p99 <= 1 ms per epoch: %s\n", met ? "met" : "MISSED");
  return 0;
}

int run(const RunOptions& ro) {
  if (ro.strapdown) return runStrapdown(ro);
  if (ro.robust) return runRobust(ro);
  if (ro.ublox) return runUblox(ro);
  const bool quick = ro.quick;
  const double duration = quick ? 180 : ro.duration_s;
  std::vector<double> windows = quick ? std::vector<double>{1, 10, 30, kInf} : std::vector<double>{1, 5, 10, 30, 256, kInf};
  if (!ro.windows.empty()) {
    windows.clear();
    for (double w : ro.windows) windows.push_back(w > 0 ? w : kInf);
  }
  std::vector<Solver> solvers;
  for (Solver s : {Solver::Reference, Solver::IncrementalCholesky, Solver::IncrementalQr, Solver::Ceres})
    if (ro.solvers.empty() || std::find(ro.solvers.begin(), ro.solvers.end(), solverName(s)) != ro.solvers.end())
      solvers.push_back(s);
  EstimatorOptions options = benchmarkOptions();
  if (!std::isnan(ro.wildfire_threshold)) options.smoother.wildfire_threshold = ro.wildfire_threshold;
  const TcProblem problem = openSkyProblem(duration);
  std::printf("canyon-bench-smoother%s: FGO-TC on the bundled scenario with open sky, %zu epochs at 1 Hz, "
              "%.1f pseudoranges per epoch from %d constellations; wildfire threshold %g; load average %s\n",
              quick ? " --quick" : "", problem.epochs.size(), problem.mean_satellites, problem.constellations,
              options.smoother.wildfire_threshold, loadAverage().c_str());
  std::printf("per-epoch update time (update() and reading the newest estimate), ms of thread CPU time "
              "[wall time], over the epochs after the window has filled\n\n");

  std::map<std::pair<double, Solver>, Cell> cells;
  std::printf("%-7s %-22s %9s %9s %9s %16s %8s %14s %7s %7s\n", "window", "solver", "p50", "p99", "max", "p50 [p99] wall",
              "epochs", "gap to ref (m)", "swept", "refact");
  for (double w : windows) {
    EpochTimes reference;
    for (Solver s : solvers) {
      auto smoother = makeSolver(s, w, options);
      const EpochTimes t = replay(*smoother, problem, 0, true);
      // Steady state: once the window has filled (batch: every epoch).
      const size_t from = std::isfinite(w) ? static_cast<size_t>(w) + 1 : 0;
      Cell c{percentiles(t.cpu_s, from), percentiles(t.wall_s, from)};
      if (s == Solver::Reference) reference = t;
      else if (!reference.windows.empty()) c.gap_to_reference = largestPositionGap(reference, t);
      cells[{w, s}] = c;
      std::printf("%-7s %-22s %9.3f %9.3f %9.3f %8.3f [%6.3f] %8zu %14.2e", windowLabel(w).c_str(), solverName(s).c_str(),
                  c.cpu.p50 * 1e3, c.cpu.p99 * 1e3, c.cpu.max * 1e3, c.wall.p50 * 1e3, c.wall.p99 * 1e3, c.cpu.count,
                  c.gap_to_reference);
      // Incremental paths: median positions recomputed by back-substitution per update, and
      // refactorisations over the whole run.
      if (!t.swept.empty()) std::printf(" %7.0f %7d", percentiles(t.swept, from).p50, t.refactorizations);
      std::printf("\n");
      std::fflush(stdout);
    }
  }

  const bool all = solvers.size() == std::size(kAllSolvers);
  if (all) std::printf("\nratios of p50 (CPU): how many times faster the incremental Cholesky path is\n");
  if (all) std::printf("%-7s %12s %12s %12s\n", "window", "ceres/inc", "ref/inc", "qr/inc");
  for (double w : all ? windows : std::vector<double>{}) {
    const double inc = cells[{w, Solver::IncrementalCholesky}].cpu.p50;
    std::printf("%-7s %12.1f %12.1f %12.2f\n", windowLabel(w).c_str(), cells[{w, Solver::Ceres}].cpu.p50 / inc,
                cells[{w, Solver::Reference}].cpu.p50 / inc, cells[{w, Solver::IncrementalQr}].cpu.p50 / inc);
  }

  if (!ro.whole_log) return 0;
  // The whole log at batch window: an hour at 1 Hz (quick: ten minutes).
  const double log_s = quick ? 600 : 3600;
  const TcProblem hour = openSkyProblem(log_s);
  std::printf("\nwhole log, batch window, %zu epochs:\n", hour.epochs.size());
  std::map<Solver, EpochTimes> whole;
  for (Solver s : {Solver::IncrementalCholesky, Solver::IncrementalQr}) {
    auto smoother = makeSolver(s, kInf, options);
    whole[s] = replay(*smoother, hour, 0, false);
    const Percentiles p = percentiles(whole[s].cpu_s, 0);
    std::printf("  %-22s total %.3f s CPU (%.3f s wall), per epoch p50 %.3f ms p99 %.3f ms max %.3f ms, "
                "%d refactorisations\n",
                solverName(s).c_str(), whole[s].total_cpu_s, whole[s].total_wall_s, p.p50 * 1e3, p.p99 * 1e3, p.max * 1e3,
                whole[s].refactorizations);
  }

  const bool have_targets = all && std::count(windows.begin(), windows.end(), 256.0) && std::count(windows.begin(), windows.end(), 10.0);
  if (!quick && have_targets) {
    std::printf("\ntargets (incremental Cholesky):\n");
    auto report = [](const char* what, double value, bool at_least, double limit, const char* unit) {
      const bool met = at_least ? value >= limit : value <= limit;
      std::printf("  %-40s %9.3f %-3s (target %s %.3f) %s\n", what, value, unit, at_least ? ">=" : "<=", limit,
                  met ? "met" : "MISSED");
    };
    const Cell& c256 = cells[{256.0, Solver::IncrementalCholesky}];
    const Cell& c10 = cells[{10.0, Solver::IncrementalCholesky}];
    report("Ceres p50 / incremental p50 at 256 s", cells[{256.0, Solver::Ceres}].cpu.p50 / c256.cpu.p50, true, 10, "x");
    report("p50 at 256 s / p50 at 10 s", c256.cpu.p50 / c10.cpu.p50, false, 1.5, "x");
    report("p99 at 256 s", c256.cpu.p99 * 1e3, false, 1.0, "ms");
    report("1-hour batch, whole log", whole[Solver::IncrementalCholesky].total_cpu_s, false, 2.0, "s");
  }
  return 0;
}

}  // namespace
}  // namespace canyon::bench

int main(int argc, char** argv) {
  CLI::App app{"Per-epoch update time of canyon's smoothers against the reference re-solve and Ceres"};
  canyon::bench::RunOptions o;
  app.add_flag("--quick", o.quick, "short run for CI (under a minute)");
  app.add_option("--duration", o.duration_s, "seconds of the simulated drive for the per-epoch runs")->check(CLI::PositiveNumber);
  app.add_option("--windows", o.windows, "windows in seconds (0: batch); default 1 5 10 30 256 batch");
  app.add_option("--solvers", o.solvers, "incremental-cholesky, incremental-qr, reference, ceres; default all");
  app.add_option("--wildfire-threshold", o.wildfire_threshold, "incremental paths: back-substitution threshold (default: config)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--robust", o.robust, "the robust-update cases (urban drive, 30 s window, every loss)");
  app.add_flag("--ublox", o.ublox,
               "issue 15's shape (5 Hz, GPS + GLONASS, no IMU) beside the 1 Hz case, windows 1 5 10 30 batch; "
               "with --robust: only the robust cases of that shape");
  app.add_flag("--strapdown", o.strapdown,
               "issue 12's strapdown INS state (raw 100 Hz IMU, LC and TC) at a 30 s window, both incremental paths");
  bool no_whole_log = false;
  app.add_flag("--no-whole-log", no_whole_log, "skip the 1-hour batch run");
  CLI11_PARSE(app, argc, argv);
  o.whole_log = !no_whole_log;
  try {
    return canyon::bench::run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canyon-bench-smoother: %s\n", e.what());
    return 1;
  }
}

#pragma once
// Timing the smoothers on one TC problem: which solvers, how each is built for a window, and a
// replay that feeds the problem epoch by epoch and measures every update (the update itself and
// reading the newest estimate, which the server publishes each epoch) in thread CPU time and wall
// time. CPU time is what the tables report: on a shared machine it leaves out the time the
// process spent waiting for a core.
#include <memory>
#include <string>
#include <vector>

#include "solver/core/estimator_options.h"
#include "tc_problem.h"

namespace canyon::bench {

enum class Solver { IncrementalCholesky, IncrementalQr, Reference, Ceres };
constexpr Solver kAllSolvers[] = {Solver::IncrementalCholesky, Solver::IncrementalQr, Solver::Reference, Solver::Ceres};

// This thread's CPU time, s: what the tables report.
double threadCpuSeconds();

std::string solverName(Solver s);  // "incremental-cholesky", "incremental-qr", "reference", "ceres"
std::unique_ptr<Smoother> makeSolver(Solver s, double window_s, const EstimatorOptions& options);

struct EpochTimes {
  std::vector<double> cpu_s;   // per update, thread CPU time
  std::vector<double> wall_s;  // per update, wall-clock time
  double total_cpu_s = 0;
  double total_wall_s = 0;
  std::vector<double> iterations;  // per update
  int unconverged = 0;             // updates that ended other than converged
  std::vector<std::vector<Vec3>> windows;  // positions of the window's states after each update, when asked for
  // Incremental smoother only (empty for the others): per update, the positions its
  // back-substitutions recomputed, the states it relinearised, and whether it refactorised.
  std::vector<double> swept, relinearized;
  int refactorizations = 0;
};

// Replays the first `epochs` epochs (all when 0). With keep_windows, copies every window state
// after every update (for cross-checking the solvers), outside the timed part.
EpochTimes replay(Smoother& smoother, const TcProblem& problem, size_t epochs, bool keep_windows);

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  size_t count = 0;
};
// Over values[from..]: the steady state once the window has filled.
Percentiles percentiles(const std::vector<double>& values, size_t from);

// Largest position gap (m) between two runs' windows, epoch by epoch.
double largestPositionGap(const EpochTimes& a, const EpochTimes& b);

}  // namespace canyon::bench

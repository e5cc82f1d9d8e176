#include "smoother_runs.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "ceres_window_smoother.h"
#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon::bench {
double threadCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string solverName(Solver s) {
  switch (s) {
    case Solver::IncrementalCholesky: return "incremental-cholesky";
    case Solver::IncrementalQr: return "incremental-qr";
    case Solver::Reference: return "reference";
    case Solver::Ceres: return "ceres";
  }
  return "?";
}

std::unique_ptr<Smoother> makeSolver(Solver s, double window_s, const EstimatorOptions& options) {
  SmootherOptions o = options.smoother;
  o.window = Window::ofSeconds(window_s);
  switch (s) {
    case Solver::IncrementalCholesky:
      o.linear_solver = LinearSolverKind::Cholesky;
      return std::make_unique<IncrementalSmoother>(o, options.retention_s);
    case Solver::IncrementalQr:
      o.linear_solver = LinearSolverKind::QR;
      return std::make_unique<IncrementalSmoother>(o, options.retention_s);
    case Solver::Reference:
      return std::make_unique<WindowSmoother>(o, options.retention_s);
    case Solver::Ceres: {
      CeresPeerOptions c;
      c.window = o.window;
      c.max_iterations = o.max_iterations;
      return std::make_unique<CeresWindowSmoother>(c);
    }
  }
  return nullptr;
}

EpochTimes replay(Smoother& smoother, const TcProblem& problem, size_t epochs, bool keep_windows) {
  EpochTimes out;
  const size_t n = epochs == 0 ? problem.epochs.size() : std::min(epochs, problem.epochs.size());
  out.cpu_s.reserve(n);
  out.wall_s.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    addEpoch(smoother, problem.epochs[k]);
    const double cpu0 = threadCpuSeconds();
    const auto wall0 = std::chrono::steady_clock::now();
    const SmootherSummary summary = smoother.update();
    const VecX& newest = smoother.value(smoother.newestKey());
    const double cpu1 = threadCpuSeconds();
    const auto wall1 = std::chrono::steady_clock::now();
    if (!newest.allFinite()) throw std::runtime_error("a smoother produced a non-finite estimate");
    out.cpu_s.push_back(cpu1 - cpu0);
    out.wall_s.push_back(std::chrono::duration<double>(wall1 - wall0).count());
    out.total_cpu_s += out.cpu_s.back();
    out.total_wall_s += out.wall_s.back();
    out.iterations.push_back(summary.iterations);
    if (!summary.converged()) ++out.unconverged;
    smoother.takeDeparted();
    if (const auto* inc = dynamic_cast<const IncrementalSmoother*>(&smoother)) {
      const IncrementalSmoother::UpdateWork& work = inc->lastUpdateWork();
      out.swept.push_back(static_cast<double>(work.swept_positions));
      out.relinearized.push_back(work.relinearized_states);
      out.refactorizations += work.refactorized ? 1 : 0;
    }
    if (keep_windows) {
      std::vector<Vec3> w;
      for (StateKey key : smoother.activeKeys()) w.push_back(smoother.value(key).segment<3>(StateLayout::kPosition));
      out.windows.push_back(std::move(w));
    }
  }
  return out;
}

Percentiles percentiles(const std::vector<double>& values, size_t from) {
  Percentiles p;
  if (from >= values.size()) return p;
  std::vector<double> v(values.begin() + static_cast<long>(from), values.end());
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))]; };
  p.p50 = at(0.5);
  p.p99 = at(0.99);
  p.max = v.back();
  p.count = v.size();
  return p;
}

double largestPositionGap(const EpochTimes& a, const EpochTimes& b) {
  double gap = 0;
  for (size_t k = 0; k < std::min(a.windows.size(), b.windows.size()); ++k) {
    const auto& wa = a.windows[k];
    const auto& wb = b.windows[k];
    if (wa.size() != wb.size()) return std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < wa.size(); ++i)
      gap = std::max(gap, (wa[i] - wb[i]).norm());
  }
  return gap;
}

}  // namespace canyon::bench

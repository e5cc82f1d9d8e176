// Google Benchmark programs for the smoothers: one benchmark per solver and window, each
// iteration one epoch's update() in the steady state (the window already full), timed by hand
// in thread CPU time, with the p50 / p99 of the iterations as counters. The problem is the
// open-sky FGO-TC of bench_scenario.h. canyon-bench-smoother prints the same figures as tables.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bench_scenario.h"
#include "smoother_runs.h"

namespace canyon::bench {
namespace {

const TcProblem& problem() {
  static const TcProblem p = openSkyProblem(900);
  return p;
}

void updateBenchmark(benchmark::State& state, Solver solver, double window) {
  const TcProblem& p = problem();
  auto smoother = makeSolver(solver, window, benchmarkOptions());
  // Warm up until the window is full (batch: from the start).
  size_t next = std::isfinite(window) ? std::min(p.epochs.size(), static_cast<size_t>(window) + 1) : 0;
  for (size_t k = 0; k < next; ++k) {
    addEpoch(*smoother, p.epochs[k]);
    smoother->update();
    smoother->takeDeparted();
  }
  std::vector<double> times;
  for (auto _ : state) {
    if (next >= p.epochs.size()) {
      state.SkipWithError("ran out of epochs");
      break;
    }
    addEpoch(*smoother, p.epochs[next++]);
    const double t0 = threadCpuSeconds();
    smoother->update();
    benchmark::DoNotOptimize(smoother->value(smoother->newestKey()).data());
    const double t1 = threadCpuSeconds();
    smoother->takeDeparted();
    state.SetIterationTime(t1 - t0);
    times.push_back(t1 - t0);
  }
  const Percentiles q = percentiles(times, 0);
  state.counters["p50_ms"] = q.p50 * 1e3;
  state.counters["p99_ms"] = q.p99 * 1e3;
}

void registerAll() {
  const double windows[] = {1, 5, 10, 30, 256, std::numeric_limits<double>::infinity()};
  for (Solver s : kAllSolvers)
    for (double w : windows) {
      const std::string name = "Update/" + solverName(s) + "/" + (std::isfinite(w) ? std::to_string(static_cast<int>(w)) : "batch");
      // Enough steady-state epochs for a p99, within the 900 s problem.
      const int iterations = std::isfinite(w) ? std::min(600, 899 - static_cast<int>(w)) : 600;
      benchmark::RegisterBenchmark(name.c_str(), updateBenchmark, s, w)
          ->Iterations(iterations)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace
}  // namespace canyon::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  canyon::bench::registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

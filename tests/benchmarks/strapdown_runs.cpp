#include "strapdown_runs.h"

#include <stdexcept>

#include "bench_scenario.h"
#include "solver/incremental/incremental_smoother.h"
#include "solver/ins/imu_interval.h"
#include "solver/ins/imu_preintegration.h"
#include "tests/unit/ins_test_graphs.h"

namespace canyon::bench {

StrapdownTimes replayStrapdown(Coupling coupling, Solver solver, double window_s, double duration_s) {
  test::InsGraphOptions go;
  go.coupling = coupling;
  go.duration_s = duration_s;
  const test::InsGraph graph(go);
  EstimatorOptions options = benchmarkOptions();
  // A rotation is nonlinear on the scale of its error: the INS graph relinearises at 1 mm / 1 mrad
  // (docs/models.md), not at the Euclidean default of 1.
  options.smoother.relinearize_threshold = 1e-3;
  auto smoother = makeSolver(solver, window_s, options);
  graph.start(*smoother);
  smoother->update();
  StrapdownTimes out;
  out.state_dimension = StateLayout::strapdownDimension(coupling);
  for (int k = 1; k < graph.epochs(); ++k) {
    const StateKey from = smoother->newestKey();
    const double t0 = threadCpuSeconds();
    const StrapdownInterval in = graph.interval(*smoother, from, smoother->time(from), graph.key(k), graph.time(k));
    const double t1 = threadCpuSeconds();
    // The preintegration alone, of the same samples at the same biases.
    const ins::ImuIntervals imu = ins::intervalsBetween(graph.imu(), smoother->time(from), graph.time(k));
    const double t4 = threadCpuSeconds();
    ins::ImuPreintegration alone(ins::ImuBias{}, go.noise);
    alone.add(imu.intervals);
    const double t5 = threadCpuSeconds();
    if (!(alone.dt() > 0)) throw std::runtime_error("no IMU interval between two strapdown states");
    out.imu_samples_per_interval = static_cast<int>(imu.intervals.size());
    smoother->addState(graph.key(k), graph.time(k), in.predicted, graph.manifold());
    for (const FactorPtr& f : in.factors()) smoother->addFactor(f);
    for (const FactorPtr& f : graph.measurements(k)) smoother->addFactor(f);
    const double t2 = threadCpuSeconds();
    const SmootherSummary summary = smoother->update();
    const VecX& newest = smoother->value(smoother->newestKey());
    const double t3 = threadCpuSeconds();
    if (!summary.error.empty()) throw std::runtime_error("strapdown " + std::string(couplingName(coupling)) + ": " + summary.error);
    if (!newest.allFinite()) throw std::runtime_error("a smoother produced a non-finite strapdown estimate");
    out.interval_s.push_back(t1 - t0);
    out.preintegration_s.push_back(t5 - t4);
    out.update_s.push_back(t3 - t2);
    out.iterations.push_back(summary.iterations);
    if (!summary.converged()) ++out.unconverged;
    smoother->takeDeparted();
    if (const auto* inc = dynamic_cast<const IncrementalSmoother*>(smoother.get())) {
      out.relinearized.push_back(inc->lastUpdateWork().relinearized_states);
      out.refactorizations += inc->lastUpdateWork().refactorized ? 1 : 0;
    }
  }
  return out;
}

}  // namespace canyon::bench

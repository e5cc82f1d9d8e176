#include "solver/evaluation/offline_run.h"

#include <fmt/format.h>

#include <algorithm>

#include <chrono>
#include <map>
#include <memory>

#include "solver/estimation/window_policy.h"

namespace canyon {

const EstimatorRun* OfflineRun::find(EstimatorKind k) const {
  for (const EstimatorRun& r : runs)
    if (r.kind == k) return &r;
  return nullptr;
}

std::string iterationReport(const EstimatorRun& run) {
  std::vector<int> sorted = run.iterations;
  if (sorted.empty()) return fmt::format("{}: no epochs", estimatorName(run.kind));
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (int i : sorted) sum += i;
  const auto at = [&](double q) { return sorted[static_cast<size_t>(q * static_cast<double>(sorted.size() - 1))]; };
  return fmt::format("{}: iterations per epoch mean {:.2f}, median {}, p99 {}, max {}; {} of {} epochs not converged",
                     estimatorName(run.kind), sum / static_cast<double>(sorted.size()), at(0.5), at(0.99),
                     sorted.back(), run.unconverged, sorted.size());
}

std::vector<TimedPosition> positionsOf(const std::vector<StateEstimate>& estimates) {
  std::vector<TimedPosition> out;
  out.reserve(estimates.size());
  for (const StateEstimate& e : estimates) out.push_back({e.time, e.state.segment<3>(StateLayout::kPosition)});
  return out;
}

OfflineRun runOffline(const std::vector<LogRecord>& records, const EstimatorOptions& options,
                      const OfflineRunOptions& run_options, const EpochObserver& observer) {
  OfflineRun out;
  std::vector<std::unique_ptr<Estimator>> estimators;
  std::vector<int> offered;
  // Where each state's smoothed value is in its run: a window that grows back restores states
  // that had left it, and the value they leave with the second time is their final one.
  std::vector<std::map<StateKey, std::size_t>> smoothed_at(run_options.estimators.size());
  const auto keepSmoothed = [&](size_t i, const StateEstimate& s) {
    std::vector<StateEstimate>& smoothed = out.runs[i].smoothed;
    const auto [at, fresh] = smoothed_at[i].try_emplace(s.key, smoothed.size());
    if (fresh) smoothed.push_back(s);
    else smoothed[at->second] = s;
  };
  // Each factor graph's window policy (fixed, or adaptive choosing it after each epoch); none for a filter.
  std::vector<std::optional<WindowPolicy>> policies;
  const auto setWindow = [&](size_t i, Window window, const std::optional<AdaptiveWindowOptions>& bounds) {
    if (!policies[i]) return;
    if (bounds) policies[i]->setAdaptive(*bounds);
    else policies[i]->setFixed(window);
    policies[i]->applyTo(*estimators[i]);
  };
  for (EstimatorKind k : run_options.estimators) {
    estimators.push_back(Estimator::create(k, options));
    policies.emplace_back();
    if (isFactorGraph(k)) policies.back().emplace(options.smoother.window);
    const size_t i = estimators.size() - 1;
    if (run_options.adaptive_window) setWindow(i, Window::batch(), run_options.adaptive_window);
    else if (run_options.window) setWindow(i, *run_options.window, std::nullopt);
    EstimatorRun run;
    run.kind = k;
    out.runs.push_back(std::move(run));
    offered.push_back(0);
  }
  using Clock = std::chrono::steady_clock;

  auto process = [&](size_t i, const EpochResult& r) {
    EstimatorRun& run = out.runs[i];
    if (r.refusal) { run.refused.push_back(r.refusal->reason); return; }
    ++run.epochs;
    run.realtime.push_back(r.newest);
    run.degraded.push_back(r.degraded);
    run.residuals.push_back(r.residuals);
    run.iterations.push_back(r.iterations);
    if (const std::optional<Window> w = estimators[i]->window()) run.windows.push_back(*w);
    if (policies[i]) run.adaptive_windows.push_back(policies[i]->adaptiveBounds().has_value());
    if (policies[i]) policies[i]->afterEpoch(r, *estimators[i]);
    if (!r.converged) ++run.unconverged;
    for (const StateEstimate& d : r.departed) keepSmoothed(i, d);
    if (observer) observer(run.kind, r);
  };
  auto noteUpdateTime = [&](size_t i, const UpdateStopwatch& watch) {
    out.runs[i].update_times.wall_s.push_back(watch.wallSeconds());
    out.runs[i].update_times.cpu_s.push_back(watch.cpuSeconds());
  };
  auto applyChanges = [&](size_t i) {
    for (const WindowChange& c : run_options.window_changes)
      if (c.before_epoch == offered[i]) setWindow(i, c.window, c.adaptive);
  };

  for (const LogRecord& record : records) {
    if (const auto* truth = std::get_if<GroundTruth>(&record)) { out.truth.push_back(*truth); continue; }
    for (size_t i = 0; i < estimators.size(); ++i) {
      Estimator& e = *estimators[i];
      const auto start = Clock::now();
      if (const auto* imu = std::get_if<ImuSample>(&record)) {
        e.addImu(*imu);
      } else if (const auto* odometry = std::get_if<OdometrySample>(&record)) {
        e.addOdometry(*odometry);
      } else if (const auto* epoch = std::get_if<PseudorangeEpoch>(&record)) {
        if (e.coupling() == Coupling::Tight) {
          applyChanges(i);
          ++offered[i];
          const UpdateStopwatch watch;
          EpochResult result = e.addPseudoranges(*epoch);
          noteUpdateTime(i, watch);
          process(i, std::move(result));
        }
      } else if (const auto* fix = std::get_if<PositionFix>(&record)) {
        if (e.coupling() == Coupling::Loose) {
          applyChanges(i);
          ++offered[i];
          const UpdateStopwatch watch;
          EpochResult result = e.addFix(*fix);
          noteUpdateTime(i, watch);
          process(i, std::move(result));
        }
      }
      out.runs[i].seconds += std::chrono::duration<double>(Clock::now() - start).count();
    }
  }
  for (size_t i = 0; i < estimators.size(); ++i) {
    EstimatorRun& run = out.runs[i];
    run.window = estimators[i]->window();
    if (policies[i]) run.adaptive_window = policies[i]->adaptiveBounds();
    if (isFactorGraph(run.kind)) {
      for (const StateEstimate& s : estimators[i]->heldStates()) keepSmoothed(i, s);
    } else {
      run.smoothed = run.realtime;
    }
  }
  return out;
}

}  // namespace canyon

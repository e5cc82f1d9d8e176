// FGO-TC through the real estimator on the simulated urban canyon (config/scenarios/
// urban_canyon.yaml, first 150 s): with the smoother backend switched from the reference re-solve
// to the incremental smoother (either linear path), every state of the window, after every epoch,
// is within 1 mm and 1 mm/s of the reference's - at fixed windows and across runtime changes - and
// the two linear paths agree with each other to a micrometre.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <limits>
#include <map>
#include <string>

#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"
#include "solver/evaluation/offline_run.h"

namespace canyon {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const SimulatedLog& canyonDrive() {
  static const SimulatedLog log = [] {
    ScenarioOptions s = loadScenario(std::string(CANYON_CONFIG_DIR) + "/scenarios/urban_canyon.yaml");
    s.drive.duration_s = 150;
    return simulate(s);
  }();
  return log;
}

using Windows = std::map<GpsNanos, std::vector<StateEstimate>>;  // per epoch, the window after it

Windows runFgoTc(SmootherBackend backend, LinearSolverKind kind, const OfflineRunOptions& base) {
  EstimatorOptions options = loadEstimatorOptions(std::string(CANYON_CONFIG_DIR) + "/canyon.yaml");
  options.smoother.backend = backend;
  options.smoother.linear_solver = kind;
  OfflineRunOptions run = base;
  run.estimators = {EstimatorKind::FgoTc};
  Windows out;
  runOffline(canyonDrive().records, options, run, [&](EstimatorKind, const EpochResult& r) { out[r.time] = r.window; });
  return out;
}

struct Gap {
  double position = 0, velocity = 0;
  int states = 0;
};

Gap compare(const Windows& reference, const Windows& incremental) {
  Gap gap;
  EXPECT_EQ(reference.size(), incremental.size());
  for (const auto& [time, window] : reference) {
    const auto it = incremental.find(time);
    if (it == incremental.end()) { ADD_FAILURE() << "epoch " << time << " missing"; continue; }
    EXPECT_EQ(window.size(), it->second.size()) << "window size at " << time;
    for (size_t i = 0; i < std::min(window.size(), it->second.size()); ++i) {
      EXPECT_EQ(window[i].key, it->second[i].key);
      const VecX& a = window[i].state;
      const VecX& b = it->second[i].state;
      gap.position = std::max(gap.position, (a.segment<3>(StateLayout::kPosition) - b.segment<3>(StateLayout::kPosition)).norm());
      gap.velocity = std::max(gap.velocity, (a.segment<3>(StateLayout::kVelocity) - b.segment<3>(StateLayout::kVelocity)).norm());
      ++gap.states;
    }
  }
  return gap;
}

TEST(IncrementalOnTheSimulatedCanyon, EveryWindowStateMatchesTheReferenceAtWindowsOneToBatch) {
  for (double window : {1.0, 5.0, 10.0, 30.0, kInf}) {
    OfflineRunOptions run;
    run.window = Window::ofSeconds(window);
    const Windows reference = runFgoTc(SmootherBackend::Reference, LinearSolverKind::Cholesky, run);
    ASSERT_GT(reference.size(), 140u);
    std::map<LinearSolverKind, Windows> paths;
    for (LinearSolverKind kind : {LinearSolverKind::Cholesky, LinearSolverKind::QR}) {
      paths[kind] = runFgoTc(SmootherBackend::Incremental, kind, run);
      const Gap gap = compare(reference, paths[kind]);
      const std::string what = "window " + std::to_string(window) + (kind == LinearSolverKind::QR ? " QR" : " Cholesky");
      EXPECT_LT(gap.position, 1e-3) << what;
      EXPECT_LT(gap.velocity, 1e-3) << what;
      EXPECT_GT(gap.states, 140) << what;
      ::testing::Test::RecordProperty("worst_position_gap_m " + what, std::to_string(gap.position));
    }
    // The two linear paths of the incremental smoother agree with each other to a micrometre.
    const Gap paths_gap = compare(paths[LinearSolverKind::Cholesky], paths[LinearSolverKind::QR]);
    EXPECT_LT(paths_gap.position, 1e-6) << "window " << window;
    EXPECT_LT(paths_gap.velocity, 1e-6) << "window " << window;
  }
}

TEST(IncrementalOnTheSimulatedCanyon, EveryWindowStateMatchesTheReferenceAcrossRuntimeWindowChanges) {
  // 30 -> 5 -> 60 -> batch -> 10, each between two epochs; growing back restores from history.
  OfflineRunOptions run;
  run.window = Window::ofSeconds(30.0);
  run.window_changes = {{40, Window::ofSeconds(5)}, {70, Window::ofSeconds(60)}, {105, Window::batch()}, {135, Window::ofSeconds(10)}};
  const Windows reference = runFgoTc(SmootherBackend::Reference, LinearSolverKind::Cholesky, run);
  std::map<LinearSolverKind, Windows> paths;
  for (LinearSolverKind kind : {LinearSolverKind::Cholesky, LinearSolverKind::QR}) {
    paths[kind] = runFgoTc(SmootherBackend::Incremental, kind, run);
    const Gap gap = compare(reference, paths[kind]);
    EXPECT_LT(gap.position, 1e-3);
    EXPECT_LT(gap.velocity, 1e-3);
    EXPECT_GT(gap.states, 140);
  }
  const Gap paths_gap = compare(paths[LinearSolverKind::Cholesky], paths[LinearSolverKind::QR]);
  EXPECT_LT(paths_gap.position, 1e-6);
  EXPECT_LT(paths_gap.velocity, 1e-6);
}

}  // namespace
}  // namespace canyon

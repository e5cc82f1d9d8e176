// The incremental smoother reaches the reference smoother's estimate: every state in the window,
// after every update, within 1 mm and 1 mm/s, for both linear paths, at every window length and
// across runtime window changes; and the two paths agree with each other to a micrometre.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <map>

#include "incremental_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

using testing::GraphEpoch;
using testing::GraphOptions;
using testing::feedEpoch;
using testing::makeTcGraph;

constexpr double kInf = std::numeric_limits<double>::infinity();

SmootherOptions smootherOptions(double window, LinearSolverKind kind) {
  SmootherOptions o;
  o.window = Window::ofSeconds(window);
  o.linear_solver = kind;
  return o;
}

struct Gap {
  double position = 0;  // m, largest distance between the two estimates of any state
  double velocity = 0;  // m/s
  int states = 0;       // state comparisons made
  int restored = 0;     // states brought back by a growing window
};

void compareWindows(const Smoother& a, const Smoother& b, size_t epoch, Gap& gap) {
  ASSERT_EQ(a.activeKeys(), b.activeKeys()) << "epoch " << epoch;
  for (StateKey k : a.activeKeys()) {
    const VecX& x = a.value(k);
    const VecX& y = b.value(k);
    gap.position = std::max(gap.position, (x.segment<3>(StateLayout::kPosition) - y.segment<3>(StateLayout::kPosition)).norm());
    gap.velocity = std::max(gap.velocity, (x.segment<3>(StateLayout::kVelocity) - y.segment<3>(StateLayout::kVelocity)).norm());
    ++gap.states;
  }
}

// Runs a smoother pair through the graph (window changes keyed by epoch index) and returns the
// largest gap seen over all epochs and window states.
Gap runPair(Smoother& a, Smoother& b, const std::vector<GraphEpoch>& graph,
            const std::map<size_t, double>& window_changes = {}) {
  Gap gap;
  for (size_t k = 0; k < graph.size(); ++k) {
    if (auto c = window_changes.find(k); c != window_changes.end()) {
      a.setWindow(Window::ofSeconds(c->second));
      b.setWindow(Window::ofSeconds(c->second));
    }
    feedEpoch(a, graph[k]);
    feedEpoch(b, graph[k]);
    const SmootherSummary sa = a.update();
    const SmootherSummary sb = b.update();
    EXPECT_TRUE(sa.error.empty()) << sa.error;
    EXPECT_TRUE(sb.error.empty()) << sb.error;
    EXPECT_EQ(sa.marginalized, sb.marginalized) << "epoch " << k;
    EXPECT_EQ(sa.restored, sb.restored) << "epoch " << k;
    gap.restored += sb.restored;
    compareWindows(a, b, k, gap);
  }
  return gap;
}

Gap againstReference(const std::vector<GraphEpoch>& graph, SmootherOptions options, double retention,
                     const std::map<size_t, double>& window_changes = {}) {
  WindowSmoother reference(options, retention);
  IncrementalSmoother incremental(options, retention);
  return runPair(reference, incremental, graph, window_changes);
}

class IncrementalMatchesReference : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(IncrementalMatchesReference, OnRandomGraphsAtWindowsOneToBatch) {
  for (std::uint64_t seed : {1, 2}) {
    GraphOptions g;
    g.seed = seed;
    g.epochs = 50;
    const auto graph = makeTcGraph(g);
    for (double window : {1.0, 5.0, 10.0, 30.0, kInf}) {
      const Gap gap = againstReference(graph, smootherOptions(window, GetParam()), kInf);
      EXPECT_LT(gap.position, 1e-3) << "window " << window << " seed " << seed;
      EXPECT_LT(gap.velocity, 1e-3) << "window " << window << " seed " << seed;
      EXPECT_GT(gap.states, 0);
    }
  }
}

TEST_P(IncrementalMatchesReference, WithLoopFactorsSpanningSeveralStates) {
  GraphOptions g;
  g.seed = 7;
  g.epochs = 60;
  g.loop_probability = 0.3;
  const auto graph = makeTcGraph(g);
  for (double window : {5.0, 10.0, kInf}) {
    const Gap gap = againstReference(graph, smootherOptions(window, GetParam()), kInf);
    EXPECT_LT(gap.position, 1e-3) << "window " << window;
    EXPECT_LT(gap.velocity, 1e-3) << "window " << window;
  }
}

TEST_P(IncrementalMatchesReference, AcrossRuntimeWindowChanges) {
  // 30 -> 5 -> 60 -> batch -> 10, each change between two updates, with history kept.
  GraphOptions g;
  g.seed = 3;
  g.epochs = 230;
  g.satellites = 8;
  const auto graph = makeTcGraph(g);
  const std::map<size_t, double> changes{{40, 5.0}, {80, 60.0}, {140, kInf}, {190, 10.0}};
  const Gap gap = againstReference(graph, smootherOptions(30.0, GetParam()), 600.0, changes);
  EXPECT_LT(gap.position, 1e-3);
  EXPECT_LT(gap.velocity, 1e-3);
  EXPECT_GE(gap.restored, 55 + 45);  // 5 -> 60 s and 60 s -> batch both grow back from the history
}

INSTANTIATE_TEST_SUITE_P(BothPaths, IncrementalMatchesReference,
                         ::testing::Values(LinearSolverKind::Cholesky, LinearSolverKind::QR),
                         [](const auto& info) { return info.param == LinearSolverKind::QR ? "QR" : "Cholesky"; });

TEST(IncrementalPaths, CholeskyAndQrAgreeToAMicrometre) {
  GraphOptions g;
  g.seed = 5;
  g.epochs = 120;
  g.loop_probability = 0.1;
  const auto graph = makeTcGraph(g);
  for (double window : {1.0, 10.0, kInf}) {
    IncrementalSmoother cholesky(smootherOptions(window, LinearSolverKind::Cholesky), 600.0);
    IncrementalSmoother qr(smootherOptions(window, LinearSolverKind::QR), 600.0);
    const Gap gap = runPair(cholesky, qr, graph, {{60, 3.0}, {90, 40.0}});
    EXPECT_LT(gap.position, 1e-6) << "window " << window;
    EXPECT_LT(gap.velocity, 1e-6) << "window " << window;
  }
}

}  // namespace
}  // namespace canyon

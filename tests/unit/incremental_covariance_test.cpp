// Marginal covariances from the incremental smoother's factor: the newest state's (read off the
// end of the factor) and any other window state's (solved for) equal the reference smoother's,
// which inverts the window's information from scratch, for both linear paths.
#include <gtest/gtest.h>

#include "solver/window.h"

#include "incremental_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

using testing::GraphOptions;
using testing::feedEpoch;
using testing::makeTcGraph;

class IncrementalCovariance : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(IncrementalCovariance, NewestAndMiddleStatesEqualTheReferences) {
  GraphOptions g;
  g.epochs = 30;
  const auto graph = makeTcGraph(g);
  SmootherOptions o;
  o.window = Window::ofSeconds(10.0);
  o.linear_solver = GetParam();
  WindowSmoother reference(o);
  IncrementalSmoother incremental(o);
  for (const auto& e : graph) {
    feedEpoch(reference, e);
    feedEpoch(incremental, e);
    reference.update();
    incremental.update();
    const auto keys = incremental.activeKeys();
    for (StateKey k : {keys.back(), keys[keys.size() / 2], keys.front()}) {
      const MatX a = reference.marginalCovariance(k);
      const MatX b = incremental.marginalCovariance(k);
      // Position and velocity blocks, relative to their size (clocks of absent systems are huge).
      const MatX pa = a.topLeftCorner<6, 6>(), pb = b.topLeftCorner<6, 6>();
      EXPECT_LT((pa - pb).norm(), 1e-6 * pa.norm()) << "state " << k;
      EXPECT_LT((a - b).norm(), 1e-6 * a.norm()) << "state " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothPaths, IncrementalCovariance,
                         ::testing::Values(LinearSolverKind::Cholesky, LinearSolverKind::QR),
                         [](const auto& info) { return info.param == LinearSolverKind::QR ? "QR" : "Cholesky"; });

}  // namespace
}  // namespace canyon

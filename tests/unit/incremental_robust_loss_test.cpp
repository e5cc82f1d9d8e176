// Robust losses through reweighting: with Huber, Cauchy or a max-mixture on pseudoranges and NLOS-like outliers
// in the data, the incremental smoother (both paths) converges to the same estimate as the
// reference smoother, which reweights every factor at every iteration; every update converges
// inside the iteration cap, with graduated non-convexity as well; and the weights it changes are
// really taken: the robust estimate is nearer the truth than the plain one.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "solver/window.h"

#include "incremental_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

using testing::GraphOptions;
using testing::feedEpoch;
using testing::makeTcGraph;

constexpr double kInf = std::numeric_limits<double>::infinity();

GraphOptions outlierGraph(LossKind loss) {
  GraphOptions g;
  g.seed = 21;
  g.epochs = 40;
  g.satellites = 14;
  g.outlier_probability = 0.1;
  g.pseudorange_loss.kind = loss;
  g.pseudorange_loss.scale = loss == LossKind::Huber ? 1.345 : 2.3849;  // the usual 95%-efficiency constants
  if (loss == LossKind::Mixture)  // a LOS core and the 30-40 m delays at 3 m sigma, over W e
    g.pseudorange_loss.mixture = std::make_shared<const std::vector<GaussianComponent>>(
        std::vector<GaussianComponent>{{0.9, 0.0, 1.0}, {0.1, -35.0 / 3, 1.5}});
  return g;
}

// Largest position gap between two smoothers over all window states and epochs.
double runPair(Smoother& a, Smoother& b, const std::vector<testing::GraphEpoch>& graph) {
  double gap = 0;
  for (const auto& e : graph) {
    feedEpoch(a, e);
    feedEpoch(b, e);
    a.update();
    b.update();
    for (StateKey k : a.activeKeys())
      gap = std::max(gap, (a.value(k).head<3>() - b.value(k).head<3>()).norm());
  }
  return gap;
}

struct Case {
  LossKind loss;
  LinearSolverKind kind;
};

class IncrementalRobustLoss : public ::testing::TestWithParam<Case> {};

TEST_P(IncrementalRobustLoss, MatchesTheReferenceOnGraphsWithOutliers) {
  const auto graph = makeTcGraph(outlierGraph(GetParam().loss));
  for (double window : {5.0, kInf}) {
    SmootherOptions o;
    o.window = Window::ofSeconds(window);
    o.linear_solver = GetParam().kind;
    o.max_iterations = 50;  // IRLS converges linearly: let both reach the fixed point
    o.step_tolerance = 1e-7;
    WindowSmoother reference(o);
    IncrementalSmoother incremental(o);
    const double gap = runPair(reference, incremental, graph);
    EXPECT_LT(gap, 1e-3) << "window " << window;
  }
}

TEST_P(IncrementalRobustLoss, ReweightingPullsTheEstimateTowardsTheTruth) {
  GraphOptions g = outlierGraph(GetParam().loss);
  g.outlier_probability = 0.15;
  const auto robust_graph = makeTcGraph(g);
  g.pseudorange_loss = RobustLoss{};
  const auto plain_graph = makeTcGraph(g);  // same seed: same data, no loss
  SmootherOptions o;
  o.linear_solver = GetParam().kind;
  o.max_iterations = 50;
  IncrementalSmoother robust(o), plain(o);
  int reweighted = 0;
  for (size_t k = 0; k < robust_graph.size(); ++k) {
    feedEpoch(robust, robust_graph[k]);
    feedEpoch(plain, plain_graph[k]);
    reweighted += robust.update().relinearized;
    plain.update();
  }
  double robust_error = 0, plain_error = 0;
  for (const auto& e : robust_graph) {
    robust_error += (robust.value(e.key).head<3>() - e.truth.head<3>()).norm();
    plain_error += (plain.value(e.key).head<3>() - e.truth.head<3>()).norm();
  }
  EXPECT_GT(reweighted, 0);
  EXPECT_LT(robust_error, plain_error);
}

TEST_P(IncrementalRobustLoss, EveryUpdateConvergesWithinTheIterationCap) {
  // IRLS to its tolerance inside each update: no update may stop at the cap or without progress.
  const auto graph = makeTcGraph(outlierGraph(GetParam().loss));
  SmootherOptions o;
  o.window = Window::ofSeconds(10);
  o.linear_solver = GetParam().kind;
  o.max_iterations = 50;
  IncrementalSmoother incremental(o);
  int most = 0;
  for (const auto& e : graph) {
    feedEpoch(incremental, e);
    const SmootherSummary s = incremental.update();
    EXPECT_TRUE(s.converged()) << s.briefReport();
    most = std::max(most, s.iterations);
  }
  EXPECT_GT(most, 1) << "reweighting took no second iteration anywhere";
}

TEST_P(IncrementalRobustLoss, GraduatedNonConvexityMatchesTheReferenceAndConverges) {
  const auto graph = makeTcGraph(outlierGraph(GetParam().loss));
  SmootherOptions o;
  o.window = Window::ofSeconds(5);
  o.linear_solver = GetParam().kind;
  o.max_iterations = 60;
  o.step_tolerance = 1e-7;
  o.graduated_non_convexity = true;  // widened 8x, narrowed by 2 per iteration: 3 narrowings
  WindowSmoother reference(o);
  IncrementalSmoother incremental(o);
  double gap = 0;
  for (const auto& e : graph) {
    feedEpoch(reference, e);
    feedEpoch(incremental, e);
    const SmootherSummary a = reference.update(), b = incremental.update();
    EXPECT_TRUE(a.converged()) << a.briefReport();
    EXPECT_TRUE(b.converged()) << b.briefReport();
    EXPECT_GE(b.iterations, 4) << "converged before the loss was narrowed to itself";
    for (StateKey k : reference.activeKeys())
      gap = std::max(gap, (reference.value(k).head<3>() - incremental.value(k).head<3>()).norm());
  }
  EXPECT_LT(gap, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(HuberCauchyAndMixtureOnBothPaths, IncrementalRobustLoss,
                         ::testing::Values(Case{LossKind::Huber, LinearSolverKind::Cholesky},
                                           Case{LossKind::Huber, LinearSolverKind::QR},
                                           Case{LossKind::Cauchy, LinearSolverKind::Cholesky},
                                           Case{LossKind::Cauchy, LinearSolverKind::QR},
                                           Case{LossKind::Mixture, LinearSolverKind::Cholesky},
                                           Case{LossKind::Mixture, LinearSolverKind::QR}),
                         [](const auto& info) {
                           return std::string(lossName(info.param.loss)) +
                                  (info.param.kind == LinearSolverKind::QR ? "QR" : "Cholesky");
                         });

}  // namespace
}  // namespace canyon

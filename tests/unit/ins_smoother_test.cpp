// Both smoothers on strapdown INS graphs (ins_test_graphs.h): the incremental smoother equals
// the reference at every epoch through window changes and a late state (LC and TC, both linear paths),
// the estimate converges to the truth (LC and TC), and the updates are retractions (one step
// lands exactly on a rotation near pi, which x += dx misses).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <iostream>
#include <limits>
#include <map>

#include "ins_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/factors/marginal_prior_factor.h"
#include "solver/incremental/regularization_factor.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

using test::InsGap;
using test::InsGraph;
using test::InsGraphOptions;

constexpr double kInf = std::numeric_limits<double>::infinity();

SmootherOptions insSmootherOptions(double window, LinearSolverKind kind) {
  SmootherOptions o;
  o.window = Window::ofSeconds(window);
  o.linear_solver = kind;
  // A rotation is nonlinear on the scale of its error: relinearise when a state moved a
  // millimetre or 1 mrad (docs/models.md), not at the Euclidean default of 1; converge tightly,
  // so that what is compared is the two optima, not where each stopped.
  o.relinearize_threshold = 1e-3;
  o.step_tolerance = 1e-6;
  o.max_iterations = 20;
  return o;
}

struct Case {
  Coupling coupling;
  LinearSolverKind solver;
};

class InsIncrementalMatchesReference : public ::testing::TestWithParam<Case> {};

// Window 6 s, 3 s from epoch 15 (states leave), 10 s from epoch 25 (they come back); epoch 30
// arrives after epoch 32 and is inserted between 29 and 31.
TEST_P(InsIncrementalMatchesReference, AtEveryEpochThroughWindowChangesAndALateState) {
  InsGraphOptions go;
  go.coupling = GetParam().coupling;
  const InsGraph graph(go);
  const SmootherOptions options = insSmootherOptions(6, GetParam().solver);
  WindowSmoother reference(options, kInf);
  IncrementalSmoother incremental(options, kInf);
  const std::map<int, double> windows{{15, 3.0}, {25, 10.0}};
  constexpr int kLate = 30, kLateArrives = 32;
  graph.start(reference);
  graph.start(incremental);
  std::map<int, std::vector<FactorPtr>> joining;  // the strapdown factors into each epoch, per smoother
  std::map<int, std::vector<FactorPtr>> joining_inc;
  int marginalized = 0, restored = 0, compared = 0;
  for (int k = 0; k < graph.epochs(); ++k) {
    if (const auto w = windows.find(k); w != windows.end()) {
      reference.setWindow(Window::ofSeconds(w->second));
      incremental.setWindow(Window::ofSeconds(w->second));
    }
    if (k > 0 && k != kLate) {
      joining[k] = graph.feed(reference, k);
      joining_inc[k] = graph.feed(incremental, k);
    }
    if (k == kLateArrives) {
      graph.insertLate(reference, kLate, joining[kLate + 1]);
      graph.insertLate(incremental, kLate, joining_inc[kLate + 1]);
    }
    const SmootherSummary a = reference.update();
    const SmootherSummary b = incremental.update();
    ASSERT_TRUE(a.error.empty() && b.error.empty()) << a.error << b.error;
    // Converged, not stopped by its iteration limit or by damping that no longer moves it.
    EXPECT_TRUE(b.converged()) << "epoch " << k << ": " << b.briefReport();
    EXPECT_EQ(a.marginalized, b.marginalized) << "epoch " << k;
    EXPECT_EQ(a.restored, b.restored) << "epoch " << k;
    marginalized += b.marginalized;
    restored += b.restored;
    ASSERT_EQ(reference.activeKeys(), incremental.activeKeys()) << "epoch " << k;
    InsGap epoch_gap;
    for (StateKey key : reference.activeKeys()) {
      epoch_gap.include(reference.value(key), incremental.value(key), graph.coupling());
      ++compared;
    }
    EXPECT_LT(epoch_gap.position, 1e-3) << "epoch " << k;
    EXPECT_LT(epoch_gap.velocity, 1e-3) << "epoch " << k;
    EXPECT_LT(epoch_gap.attitude, 1e-4) << "epoch " << k;
  }
  EXPECT_GT(marginalized, 10);  // the window slid
  EXPECT_GT(restored, 3);       // and grew back
  EXPECT_TRUE(reference.isActive(graph.key(kLate)));
  EXPECT_GT(compared, 150);
}

INSTANTIATE_TEST_SUITE_P(Layouts, InsIncrementalMatchesReference,
                         ::testing::Values(Case{Coupling::Loose, LinearSolverKind::Cholesky},
                                           Case{Coupling::Loose, LinearSolverKind::QR},
                                           Case{Coupling::Tight, LinearSolverKind::Cholesky},
                                           Case{Coupling::Tight, LinearSolverKind::QR}),
                         [](const auto& info) {
                           return std::string(couplingName(info.param.coupling)) +
                                  (info.param.solver == LinearSolverKind::QR ? "QR" : "Cholesky");
                         });

// The newest estimate against the truth once the window holds 10 s of turns: every position,
// velocity and attitude component within 4.5 of the smoother's own marginal sigmas (a Gaussian
// exceeds that once in ~1e5 components), and those sigmas small enough for the bound to mean
// something: position (3D) below 1.5 m (LC, 1 m fixes) and 3 m (TC, 2 m pseudoranges),
// attitude below 15 deg.
TEST(InsSmoother, ConvergesToTheTruthWithinItsOwnSigmas) {
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    InsGraphOptions go;
    go.coupling = c;
    const InsGraph graph(go);
    IncrementalSmoother smoother(insSmootherOptions(10, LinearSolverKind::Cholesky), 0);
    graph.start(smoother);
    smoother.update();
    const int r = StateLayout::attitudeIndex(c);
    double worst_ratio = 0, worst_position = 0, worst_attitude = 0, largest_yaw_sigma = 0;
    for (int k = 1; k < graph.epochs(); ++k) {
      graph.feed(smoother, k);
      ASSERT_TRUE(smoother.update().error.empty());
      if (k < 15) continue;
      const StateKey key = smoother.newestKey();
      const VecX error = graph.manifold().localCoordinates(graph.truth(k), smoother.value(key));
      const MatX cov = smoother.marginalCovariance(key);
      for (int i : {0, 1, 2, 3, 4, 5, r, r + 1, r + 2}) {
        const double sigma = std::sqrt(cov(i, i));
        worst_ratio = std::max(worst_ratio, std::abs(error[i]) / sigma);
        EXPECT_LT(std::abs(error[i]), 4.5 * sigma) << couplingName(c) << " epoch " << k << " entry " << i;
      }
      worst_position = std::max(worst_position, error.head<3>().norm());
      worst_attitude = std::max(worst_attitude, error.segment<3>(r).norm());
      largest_yaw_sigma = std::max(largest_yaw_sigma, std::sqrt(cov.block<3, 3>(r, r).eigenvalues().real().maxCoeff()));
      EXPECT_LT(std::sqrt(cov.block<3, 3>(0, 0).trace()), c == Coupling::Loose ? 1.5 : 3.0) << "epoch " << k;
    }
    // Heading is seen only through the turns' accelerations: over a 10 s window it stays at ~13 deg.
    EXPECT_LT(largest_yaw_sigma, 15.0 * M_PI / 180) << couplingName(c);
    std::cout << couplingName(c) << ": worst |error| / sigma " << worst_ratio << ", position " << worst_position
              << " m, attitude " << worst_attitude * 180 / M_PI << " deg, largest attitude sigma "
              << largest_yaw_sigma * 180 / M_PI << " deg\n";
  }
}

// A rotation near pi: a prior on the attitude alone, the state started 0.1 rad away across the
// wrap of the rotation vector (|phi| = pi - 0.05 at the mean, pi + 0.05 at the start, whose
// rotation vector therefore points the other way). One Gauss-Newton step on the tangent lands on
// the mean exactly; x += dx misses it by 0.02 rad (measured), in both smoothers.
TEST(InsSmoother, OneStepLandsOnARotationNearPi) {
  const StateManifold m = StateManifold::withRotationsAt({0});
  const Vec3 axis = Vec3(1, 2, -2).normalized();
  const VecX mean = axis * (M_PI - 0.05);
  VecX start = mean;
  m.retract(start, VecX(axis * 0.1 + Vec3(0.01, 0.01, 0.01)));
  ASSERT_LT(start.dot(mean), 0);  // across the wrap: the rotation vectors point apart
  SmootherOptions o;
  o.max_iterations = 1;
  o.levenberg_marquardt = false;
  o.relinearize_threshold = 1e-6;
  WindowSmoother reference(o);
  IncrementalSmoother incremental(o);
  for (Smoother* s : std::vector<Smoother*>{&reference, &incremental}) {
    s->addState(0, 0, start, m);
    s->addFactor(std::make_shared<PriorFactor>(0, mean, MatX::Identity(3, 3) * 10.0, m));
    s->update();
    const double miss = m.localCoordinates(mean, s->value(0)).norm();
    EXPECT_LT(miss, 1e-9) << s->value(0).transpose();
  }
}

// A marginal prior (and the regularisation prior) made at a state near pi is a quadratic in the
// tangent at its linearisation point: cost(x0 (+) d) = |R d + offset|^2 / 2 for steps across the
// wrap, and its Jacobians are those of the tangent.
TEST(InsSmoother, MarginalPriorLivesOnTheTangentAtItsLinearisationPoint) {
  const StateManifold m = StateManifold::withRotationsAt({3});
  VecX x0(6);
  x0 << 1, 2, 3, Vec3(0, 0, 1) * (M_PI - 0.02);
  MatX h = MatX::Identity(6, 6) * 4.0;
  h(0, 4) = h(4, 0) = 1.0;
  const VecX gradient = (VecX(6) << 0.5, 0, 0, 0.1, 0, -0.2).finished();
  const MarginalPriorFactor prior({7}, {x0}, h, gradient, {m});
  const RegularizationFactor regularization({7}, x0, MatX::Identity(6, 6), {m});
  for (const VecX& d : {(VecX(6) << 0, 0, 0, 0, 0, 0.05).finished(), (VecX(6) << 0.3, -1, 0, 0.02, -0.03, 0.1).finished()}) {
    VecX x = x0;
    m.retract(x, d);
    const Eigen::LLT<MatX> llt(h);
    const MatX r = llt.matrixU();
    const VecX offset = r.transpose().fullPivLu().solve(gradient);
    EXPECT_NEAR(prior.cost({&x}), 0.5 * (r * d + offset).squaredNorm(), 1e-9);
    VecX e;
    regularization.evaluate({&x}, e, nullptr);
    EXPECT_LT((e - d).norm(), 1e-12);
    for (const Factor* f : std::vector<const Factor*>{&prior, &regularization}) {
      VecX error;
      std::vector<MatX> analytic;
      f->evaluate({&x}, error, &analytic);
      const MatX numeric = numericalJacobians(*f, {&x}, {m})[0];
      EXPECT_LT((analytic[0] - numeric).cwiseAbs().maxCoeff(), 1e-6) << f->type();
      if (f == &prior) {
        const Linearization lin = prior.linearize({&x});
        EXPECT_LT((lin.jacobians[0] - r * analytic[0]).cwiseAbs().maxCoeff(), 1e-9);
      }
    }
  }
}

TEST(InsSmoother, RefusesAManifoldThatDoesNotFitTheState) {
  WindowSmoother reference(SmootherOptions{});
  IncrementalSmoother incremental(SmootherOptions{});
  const StateManifold m = insStateManifold(Coupling::Tight);  // attitude at 14, beyond a 15-entry LC state
  for (Smoother* s : std::vector<Smoother*>{&reference, &incremental})
    EXPECT_THROW(s->addState(0, 0, VecX::Zero(15), m), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

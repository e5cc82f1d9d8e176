// A smoother's summary says how its update ended (the termination) and puts it on one line.
#include <gtest/gtest.h>

#include <memory>

#include "incremental_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

std::vector<std::unique_ptr<Smoother>> bothSmoothers(const SmootherOptions& o) {
  std::vector<std::unique_ptr<Smoother>> out;
  out.push_back(std::make_unique<WindowSmoother>(o));
  out.push_back(std::make_unique<IncrementalSmoother>(o));
  return out;
}

// The first epoch of a graph, its state started 100 m from the prior's mean: a few
// Gauss-Newton steps are needed to get back.
void addFarStart(Smoother& s) {
  testing::GraphOptions g;
  g.epochs = 2;
  const testing::GraphEpoch e = testing::makeTcGraph(g)[0];
  VecX start = e.prior_mean;
  start.segment<3>(StateLayout::kPosition) += Vec3(100, -60, 40);
  s.addState(e.key, e.time, start);
  s.addFactor(std::make_shared<PriorFactor>(e.key, e.prior_mean, sqrtInformationFromSigmas(e.prior_sigmas)));
  for (const FactorPtr& f : e.factors) s.addFactor(f);
}

TEST(SmootherSummary, AnEmptySmootherHadNoStatesToSolve) {
  for (auto& s : bothSmoothers(SmootherOptions{})) {
    const SmootherSummary summary = s->update();
    EXPECT_EQ(summary.termination, SmootherTermination::NoStates);
    EXPECT_FALSE(summary.converged());
    EXPECT_EQ(summary.briefReport().rfind("no states: 0 iterations", 0), 0u) << summary.briefReport();
  }
}

TEST(SmootherSummary, EnoughIterationsConvergeAndOneIsTheLimit) {
  SmootherOptions o;
  for (auto& s : bothSmoothers(o)) {
    addFarStart(*s);
    const SmootherSummary summary = s->update();
    EXPECT_EQ(summary.termination, SmootherTermination::Converged) << summary.briefReport();
    EXPECT_TRUE(summary.converged());
    EXPECT_GT(summary.iterations, 1);
    EXPECT_LT(summary.final_cost, summary.initial_cost);
    EXPECT_EQ(summary.briefReport().rfind("converged: ", 0), 0u) << summary.briefReport();
  }
  o.max_iterations = 1;
  for (auto& s : bothSmoothers(o)) {
    addFarStart(*s);
    const SmootherSummary summary = s->update();
    EXPECT_EQ(summary.termination, SmootherTermination::IterationLimit) << summary.briefReport();
    EXPECT_FALSE(summary.converged());
    EXPECT_EQ(summary.iterations, 1);
    EXPECT_EQ(summary.briefReport().rfind("iteration limit: 1 iteration, cost ", 0), 0u) << summary.briefReport();
  }
}

TEST(SmootherSummary, TheBriefReportNamesWhatTheWindowDidAndTheError) {
  SmootherSummary s;
  s.termination = SmootherTermination::SolveFailed;
  s.iterations = 2;
  s.initial_cost = 12.5;
  s.final_cost = 12.5;
  s.marginalized = 1;
  s.rank_deficiency = 3;
  s.error = "the window's Jacobian is rank deficient";
  EXPECT_EQ(s.briefReport(),
            "solve failed: 2 iterations, cost 12.5 -> 12.5, 1 marginalized, rank deficiency 3: "
            "the window's Jacobian is rank deficient");
  EXPECT_EQ(terminationName(SmootherTermination::NoProgress), "no progress");
}

}  // namespace
}  // namespace canyon

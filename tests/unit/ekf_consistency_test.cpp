// The EKF's consistency check: the chi-square quantile it tests against, and on tightly coupled
// graphs with NLOS-like delays that excluding the worst satellites while the innovations fail
// the test brings the filter nearer the truth, while clean epochs keep every satellite.
#include <gtest/gtest.h>

#include <algorithm>

#include "incremental_test_graphs.h"
#include "solver/core/chi_square.h"
#include "solver/estimation/ekf.h"

namespace canyon {
namespace {

using testing::GraphOptions;
using testing::makeTcGraph;

TEST(ChiSquare, UpperQuantilesMatchTheTables) {
  // Tabulated chi-square quantiles (dof, tail, value).
  struct Row { int dof; double tail; double value; };
  for (const Row& r : {Row{3, 1e-3, 16.266}, Row{10, 1e-3, 29.588}, Row{20, 1e-3, 45.315}, Row{10, 0.05, 18.307},
                       Row{30, 0.01, 50.892}})
    EXPECT_NEAR(chiSquareUpperQuantile(r.dof, r.tail), r.value, 0.025 * r.value) << r.dof << " " << r.tail;
  EXPECT_THROW(chiSquareUpperQuantile(0, 0.01), std::invalid_argument);
  EXPECT_THROW(chiSquareUpperQuantile(3, 1.0), std::invalid_argument);
}

struct FilterRun {
  double position_error = 0;  // summed over epochs
  int excluded = 0;
  int most_in_an_epoch = 0;
};

FilterRun runFilter(const std::vector<testing::GraphEpoch>& graph, const ConsistencyCheck& check) {
  Ekf ekf;
  FilterRun out;
  for (const auto& e : graph) {
    if (!e.transition) ekf.initialize(e.prior_mean, MatX(e.prior_sigmas.array().square().matrix().asDiagonal()));
    else ekf.predict(*e.transition);
    std::vector<FactorPtr> pseudoranges;
    for (const FactorPtr& f : e.factors)
      if (f->type() == std::string_view("pseudorange")) pseudoranges.push_back(f);
    const EkfUpdateSummary s = ekf.update(pseudoranges, check);
    EXPECT_TRUE(s.ok);
    out.excluded += s.excluded;
    out.most_in_an_epoch = std::max(out.most_in_an_epoch, s.excluded);
    out.position_error += (ekf.mean().head<3>() - e.truth.head<3>()).norm();
  }
  return out;
}

GraphOptions graph(double outliers) {
  GraphOptions g;
  g.seed = 8;
  g.epochs = 40;
  g.satellites = 14;
  g.fix_probability = 0;
  g.outlier_probability = outliers;
  return g;
}

TEST(EkfConsistency, ExcludingTheWorstSatellitesBringsTheFilterNearerTheTruth) {
  const auto delayed = makeTcGraph(graph(0.1));
  ConsistencyCheck check;
  check.enabled = true;
  const FilterRun plain = runFilter(delayed, ConsistencyCheck{});
  const FilterRun checked = runFilter(delayed, check);
  EXPECT_EQ(plain.excluded, 0);
  EXPECT_GT(checked.excluded, 20) << "about 1.4 delayed signals an epoch";
  EXPECT_LT(checked.position_error, 0.6 * plain.position_error);
}

TEST(EkfConsistency, CleanEpochsKeepEverySatellite) {
  ConsistencyCheck check;
  check.enabled = true;
  const FilterRun clean = runFilter(makeTcGraph(graph(0.0)), check);
  EXPECT_LE(clean.excluded, 1) << "false alarm 1e-3 over 40 epochs";
}

TEST(EkfConsistency, NeverExcludesBelowTheMinimumOrBeyondTheMaximum) {
  const auto delayed = makeTcGraph(graph(0.5));
  ConsistencyCheck check;
  check.enabled = true;
  check.max_exclusions = 2;
  EXPECT_EQ(runFilter(delayed, check).most_in_an_epoch, 2) << "half the signals delayed: the cap is reached";
  check.max_exclusions = 20;
  check.min_remaining = 12;  // 14 satellites: at most 2 an epoch again
  EXPECT_EQ(runFilter(delayed, check).most_in_an_epoch, 2);
  check.min_remaining = 5;
  EXPECT_GT(runFilter(delayed, check).most_in_an_epoch, 2);
}

}  // namespace
}  // namespace canyon

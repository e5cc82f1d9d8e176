// The self-tuning pseudorange error model: Gaussian until enough residuals are in; then, per
// constellation, the BIC-chosen mixture of the window's whitened residuals with its core at zero
// and the delays as positive offsets from it, whatever common offset the clock leaves; and the
// loss it hands to new factors is that mixture over W e (delays negative).
#include <gtest/gtest.h>

#include "incremental_test_graphs.h"
#include "solver/estimation/self_tuning_mixture.h"

namespace canyon {
namespace {

using testing::GraphOptions;
using testing::makeTcGraph;

// 14 satellites, 30 % of them 30-40 m late (10-13 sigma at 3 m): 7 GPS residuals an epoch.
std::vector<testing::GraphEpoch> delayedGraph() {
  GraphOptions g;
  g.seed = 4;
  g.epochs = 40;
  g.satellites = 14;
  g.outlier_probability = 0.3;
  return makeTcGraph(g);
}

void feed(SelfTuningMixture& m, const std::vector<testing::GraphEpoch>& graph, double clock_error) {
  for (const auto& e : graph) {
    VecX at = e.truth;
    at(StateLayout::clockIndex(GnssSystem::GPS)) += clock_error;
    m.setEpoch(e.time, at, e.factors);
    m.refit();
  }
}

TEST(SelfTuningMixture, IsGaussianUntilEnoughResidualsAreIn) {
  MixtureModelOptions o;
  o.min_samples = 1000;
  SelfTuningMixture m(o);
  feed(m, delayedGraph(), 0.0);
  const RobustLoss loss = m.lossFor(GnssSystem::GPS);
  EXPECT_EQ(loss.kind, LossKind::Mixture);
  ASSERT_EQ(loss.mixture->size(), 1u);
  EXPECT_EQ((*loss.mixture)[0].mean, 0.0);
  EXPECT_EQ((*loss.mixture)[0].sigma, 1.0);
  EXPECT_TRUE(m.residualModel(GnssSystem::GPS).empty());
}

TEST(SelfTuningMixture, FindsTheCoreAtZeroAndTheDelaysWhateverTheClockOffset) {
  for (double clock_error : {0.0, 25.0}) {
    SelfTuningMixture m(MixtureModelOptions{});
    feed(m, delayedGraph(), clock_error);
    const std::vector<GaussianComponent>& model = m.residualModel(GnssSystem::GPS);
    ASSERT_GE(model.size(), 2u) << "clock error " << clock_error;
    const auto core = std::find_if(model.begin(), model.end(), [](const GaussianComponent& c) { return c.mean == 0.0; });
    ASSERT_NE(core, model.end()) << "no component at zero";
    EXPECT_NEAR(core->sigma, 1.0, 0.3) << "the LOS noise is N(0, 3 m): 1 sigma";
    EXPECT_NEAR(core->weight, 0.7, 0.12);
    const GaussianComponent& delay = model.back();
    EXPECT_NEAR(delay.mean, 35.0 / 3.0, 1.5) << "the delays are 30-40 m, 3 m sigma";
    // The loss is over W e = -residual.
    const auto& loss = *m.lossFor(GnssSystem::GPS).mixture;
    ASSERT_EQ(loss.size(), model.size());
    EXPECT_EQ(loss.back().mean, -delay.mean);
  }
}

TEST(SelfTuningMixture, ForgetsResidualsOlderThanItsWindow) {
  // Fitted on clean epochs after delayed ones: a 10 s window only sees the clean ones.
  GraphOptions g;
  g.seed = 4;
  g.epochs = 40;
  g.satellites = 14;
  g.outlier_probability = 0.3;
  const auto delayed = makeTcGraph(g);
  g.outlier_probability = 0;
  g.first_epoch_s += 40;
  const auto clean = makeTcGraph(g);
  MixtureModelOptions o;
  o.fit_window_s = 10;
  o.min_samples = 30;
  SelfTuningMixture m(o);
  feed(m, delayed, 0.0);
  ASSERT_GE(m.residualModel(GnssSystem::GPS).size(), 2u);
  feed(m, clean, 0.0);
  for (const GaussianComponent& c : m.residualModel(GnssSystem::GPS)) EXPECT_LT(c.mean, 4.0);
}

TEST(SelfTuningMixture, AnEpochSetAgainReplacesItsResiduals) {
  // The delayed epochs handed in again at a state 25 m off in the GPS clock: the fit is of the
  // new residuals only (all shifted), so the model is the same as fitted at the shifted state.
  const auto graph = delayedGraph();
  SelfTuningMixture again(MixtureModelOptions{}), once(MixtureModelOptions{});
  feed(again, graph, 0.0);
  feed(again, graph, 25.0);
  feed(once, graph, 25.0);
  const auto& a = again.residualModel(GnssSystem::GPS);
  const auto& b = once.residualModel(GnssSystem::GPS);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i].mean, b[i].mean, 1e-9) << i;
}

}  // namespace
}  // namespace canyon

// Degenerate input to the incremental smoother: invalid factors and states are refused with a
// reason (std::invalid_argument) and leave the smoother as it was; minutes with fewer than four
// satellites keep every estimate finite, and the estimate recovers (to the reference's and near
// the truth) when the satellites return; a state nothing determines is held by a weak prior and reported as rank
// deficiency until data determines it.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <string>

#include "incremental_test_graphs.h"
#include "solver/estimation/window_smoother.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/prior_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

using testing::GraphOptions;
using testing::feedEpoch;
using testing::makeTcGraph;

// The message of the std::invalid_argument `f` throws (empty if it throws none).
template <typename F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

SatelliteObservation satellite(const Vec3& receiver, const Vec3& direction, double clock) {
  SatelliteObservation obs;
  obs.system = GnssSystem::GPS;
  obs.prn = 3;
  obs.cn0 = 45;
  obs.sat_position = receiver + direction.normalized() * 2.2e7;
  obs.pseudorange = (obs.sat_position - receiver).norm() + clock;
  return obs;
}

class IncrementalDegenerateInput : public ::testing::Test {
 protected:
  void SetUp() override {
    graph = makeTcGraph(GraphOptions{});
    feedEpoch(smoother, graph[0]);
    smoother.update();
  }
  std::vector<testing::GraphEpoch> graph;
  IncrementalSmoother smoother{SmootherOptions{}};
};

TEST_F(IncrementalDegenerateInput, RefusesPseudorangesWithZeroNegativeOrNanVariance) {
  const Vec3 x = smoother.value(0).head<3>();
  const SatelliteObservation obs = satellite(x, Vec3(0.3, 0.2, 1.0), 3e4);
  const size_t before = smoother.activeFactorCount();
  EXPECT_NE(refusal([&] { smoother.addFactor(std::make_shared<PseudorangeFactor>(0, obs, 0.0)); }).find("not finite"), std::string::npos);
  EXPECT_NE(refusal([&] { smoother.addFactor(std::make_shared<PseudorangeFactor>(0, obs, -4.0)); }).find("not finite"), std::string::npos);
  EXPECT_NE(refusal([&] { smoother.addFactor(std::make_shared<PseudorangeFactor>(0, obs, std::nan(""))); }).find("not finite"), std::string::npos);
  EXPECT_EQ(smoother.activeFactorCount(), before);
  EXPECT_TRUE(smoother.update().error.empty());
  EXPECT_TRUE(smoother.value(0).allFinite());
}

TEST_F(IncrementalDegenerateInput, RefusesAMeasurementThatIsNotANumber) {
  SatelliteObservation obs = satellite(smoother.value(0).head<3>(), Vec3(0.1, -0.4, 1.0), 3e4);
  obs.pseudorange = std::nan("");
  const std::string why = refusal([&] { smoother.addFactor(std::make_shared<PseudorangeFactor>(0, obs, 9.0)); });
  EXPECT_NE(why.find("pseudorange factor on state 0"), std::string::npos) << why;
  EXPECT_NE(why.find("error is not finite"), std::string::npos) << why;
}

TEST_F(IncrementalDegenerateInput, RefusesAnInfiniteVarianceAndFactorsOutsideTheWindow) {
  MatX w = MatX::Identity(14, 14);
  w(5, 5) = 0.0;  // one component with no information: an infinite variance
  EXPECT_NE(refusal([&] { smoother.addFactor(std::make_shared<PriorFactor>(0, smoother.value(0), w)); }).find("infinite variance"),
            std::string::npos);
  EXPECT_NE(refusal([&] { smoother.addFactor(std::make_shared<PriorFactor>(7, smoother.value(0), MatX::Identity(14, 14))); })
                .find("not in the window"),
            std::string::npos);
  EXPECT_NE(refusal([&] { smoother.addFactor(nullptr); }).find("null"), std::string::npos);
}

TEST_F(IncrementalDegenerateInput, FixAndTransitionNoiseThatIsZeroNegativeOrNanCannotBeBuilt) {
  // Such a factor never reaches the smoother: building it already fails, saying why.
  const Vec3 z = smoother.value(0).head<3>();
  for (double v : {0.0, -25.0, std::nan("")}) {
    const Mat3 covariance = Mat3::Identity() * v;
    EXPECT_NE(refusal([&] { PositionFixFactor(0, z, covariance); }).find("positive definite"), std::string::npos) << v;
    ProcessModel model = *graph[1].transition;
    model.sigmas(3) = v;
    EXPECT_NE(refusal([&] { TransitionFactor(0, 1, model); }).find("finite and positive"), std::string::npos) << v;
  }
  Mat3 indefinite = Mat3::Identity() * 25.0;
  indefinite(0, 1) = indefinite(1, 0) = 30.0;  // symmetric, but with a negative eigenvalue
  EXPECT_NE(refusal([&] { PositionFixFactor(0, z, indefinite); }).find("positive definite"), std::string::npos);
}

TEST_F(IncrementalDegenerateInput, RefusesStatesOutOfOrderOrNotFinite) {
  VecX bad = smoother.value(0);
  bad(2) = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal([&] { smoother.addState(1, graph[1].time, bad); }).find("not finite"), std::string::npos);
  EXPECT_NE(refusal([&] { smoother.addState(0, graph[1].time, smoother.value(0)); }).find("increasing"), std::string::npos);
  EXPECT_NE(refusal([&] { smoother.setWindow(Window::ofSeconds(-1.0)); }).find("window"), std::string::npos);
  EXPECT_NE(refusal([&] { smoother.setWindow(Window::ofSeconds(std::nan(""))); }).find("window"), std::string::npos);
}

TEST(IncrementalDegenerateOutage, MinutesWithTwoSatellitesStayFiniteAndRecover) {
  GraphOptions g;
  g.epochs = 300;
  g.seed = 9;
  auto graph = makeTcGraph(g);
  // Epochs 40 to 219: only two satellites (three minutes with fewer than four).
  for (int k = 40; k < 220; ++k) graph[k].factors.resize(2);
  SmootherOptions o;
  o.window = Window::ofSeconds(20.0);
  WindowSmoother reference(o, 600.0);
  IncrementalSmoother incremental(o, 600.0);
  double gap_with_data = 0, sigma_before = 0, sigma_outage = 0;
  for (int k = 0; k < g.epochs; ++k) {
    feedEpoch(reference, graph[k]);
    feedEpoch(incremental, graph[k]);
    reference.update();
    const SmootherSummary s = incremental.update();
    ASSERT_TRUE(s.error.empty()) << s.error;
    for (StateKey key : incremental.activeKeys()) ASSERT_TRUE(incremental.value(key).allFinite()) << "epoch " << k;
    // In the outage the cost is so flat that centimetres change it by 1e-6 (the reference stops
    // on its step tolerance where it is, and its marginal priors are made there): the two
    // optima differ there by up to decimetres. With the satellites in view (before the outage,
    // and once it has left the window) the states agree to a millimetre.
    if (k < 40 || k >= 240)
      for (StateKey key : incremental.activeKeys())
        gap_with_data = std::max(gap_with_data, (incremental.value(key).head<3>() - reference.value(key).head<3>()).norm());
    const MatX cov = incremental.marginalCovariance(incremental.newestKey());
    ASSERT_TRUE(cov.allFinite()) << "epoch " << k;
    const double sigma = std::sqrt(cov.topLeftCorner<3, 3>().trace());
    if (k == 39) sigma_before = sigma;
    if (k == 219) sigma_outage = sigma;
  }
  EXPECT_LT(gap_with_data, 1e-3);
  EXPECT_GT(sigma_outage, 3 * sigma_before) << "the outage should show in the covariance";
  // Back to full data: the newest estimate is near the truth again, and its uncertainty too.
  const auto& last = graph.back();
  EXPECT_LT((incremental.value(last.key).head<3>() - last.truth.head<3>()).norm(), 10.0);
  EXPECT_LT(std::sqrt(incremental.marginalCovariance(last.key).topLeftCorner<3, 3>().trace()), 2 * sigma_before);
}

TEST(IncrementalDegenerateRank, AStateNothingDeterminesIsRegularisedReportedAndRecovers) {
  const auto graph = makeTcGraph(GraphOptions{});
  IncrementalSmoother smoother{SmootherOptions{}};
  feedEpoch(smoother, graph[0]);
  EXPECT_EQ(smoother.update().rank_deficiency, 0);
  // A second state with two pseudoranges and no transition: 14 unknowns, 2 equations.
  const VecX guess = graph[0].truth + VecX::Constant(14, 0.5);
  smoother.addState(1, graph[1].time, guess);
  const Vec3 x = graph[1].truth.head<3>();
  for (const Vec3& d : {Vec3(0.2, 0.1, 1.0), Vec3(-0.5, 0.3, 0.8)})
    smoother.addFactor(std::make_shared<PseudorangeFactor>(1, satellite(x, d, graph[1].truth(StateLayout::clockIndex(GnssSystem::GPS))), 9.0));
  const SmootherSummary s = smoother.update();
  EXPECT_EQ(s.rank_deficiency, 12);
  EXPECT_TRUE(s.error.empty()) << s.error;
  EXPECT_TRUE(smoother.value(1).allFinite());
  EXPECT_TRUE(smoother.marginalCovariance(1).allFinite());
  // Data arrives that determines it (a transition from the first state): nothing is missing.
  smoother.addFactor(std::make_shared<TransitionFactor>(0, 1, *graph[1].transition));
  EXPECT_EQ(smoother.update().rank_deficiency, 0);
  testing::GraphEpoch next = graph[2];
  feedEpoch(smoother, next);
  EXPECT_EQ(smoother.update().rank_deficiency, 0);
  EXPECT_TRUE(smoother.value(2).allFinite());
}

}  // namespace
}  // namespace canyon

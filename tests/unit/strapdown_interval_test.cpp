// strapdownInterval(): from canyon-sim's noise-free raw IMU, the predicted state follows the
// truth and the factors vanish on it, on both layouts; bad input is refused with a reason.
#include <gtest/gtest.h>

#include "ins_test_graphs.h"
#include "solver/factors/clock_random_walk_factor.h"

namespace canyon {
namespace {

using test::InsGraph;
using test::InsGraphOptions;

StrapdownIntervalInput inputFor(const InsGraph& g, int k, const VecX& from) {
  StrapdownIntervalInput in;
  in.from = g.key(k);
  in.to = g.key(k + 1);
  in.from_time = g.time(k);
  in.to_time = g.time(k + 1);
  in.from_state = &from;
  in.imu = &g.imu();
  in.coupling = g.coupling();
  return in;
}

// Noise-free IMU from the true state: over 1 s the mechanisation's error is the millimetre level
// of strapdown_test.cpp (docs/models.md); 1 cm, 1 mm/s and 1e-5 rad leave it ten times room. The
// factors' whitened errors at the truth then stay below 0.1 sigma (position 1 cm against the
// preintegration's few-cm sigma at 1 s, clocks exactly linear).
TEST(StrapdownInterval, PredictsTheTruthAndItsFactorsVanishOnIt) {
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    InsGraphOptions go;
    go.coupling = c;
    go.duration_s = 28;
    const InsGraph g(go);
    for (int k : {5, 14, 22}) {
      const VecX from = g.truth(k), to = g.truth(k + 1);
      const OrRefusal<StrapdownInterval> in = strapdownInterval(inputFor(g, k, from));
      ASSERT_TRUE(in.ok()) << in.reason();
      const VecX d = g.manifold().localCoordinates(to, in->predicted);
      EXPECT_LT(d.head<3>().norm(), 1e-2) << couplingName(c) << " epoch " << k;
      EXPECT_LT(d.segment<3>(3).norm(), 1e-3) << couplingName(c) << " epoch " << k;
      EXPECT_LT(d.segment<3>(StateLayout::attitudeIndex(c)).norm(), 1e-5) << couplingName(c) << " epoch " << k;
      ASSERT_EQ(in->factors().size(), c == Coupling::Tight ? 3u : 2u);
      for (const FactorPtr& f : in->factors()) {
        const Linearization lin = f->linearize({&from, &to});
        EXPECT_LT(lin.residual.lpNorm<Eigen::Infinity>(), 0.1) << f->type() << " " << couplingName(c);
      }
    }
  }
}

TEST(StrapdownInterval, RefusesWithWhereAndWhy) {
  InsGraphOptions go;
  go.duration_s = 8;
  const InsGraph g(go);
  const VecX lc = g.truth(2);
  StrapdownIntervalInput in = inputFor(g, 2, lc);
  EXPECT_TRUE(strapdownInterval(in).ok());

  in.coupling = Coupling::Tight;  // an LC state where a TC one is due
  EXPECT_NE(strapdownInterval(in).reason().find("entries"), std::string::npos) << strapdownInterval(in).reason();
  in.coupling = Coupling::Loose;

  VecX bad = lc;
  bad[4] = std::nan("");
  in.from_state = &bad;
  EXPECT_NE(strapdownInterval(in).reason().find("not finite"), std::string::npos);
  in.from_state = &lc;

  in.to_time = in.from_time + fromSeconds(60);  // past the samples
  const auto beyond = strapdownInterval(in);
  ASSERT_FALSE(beyond.ok());
  EXPECT_NE(beyond.reason().find("from state 20 to 30"), std::string::npos) << beyond.reason();

  in.to_time = in.from_time + fromSeconds(0.01);  // one IMU interval
  EXPECT_EQ(strapdownInterval(in).refusal().code, RefusalCode::BadCount);
  in.to_time = g.time(3);

  in.noise.angle_random_walk = -1;
  EXPECT_NE(strapdownInterval(in).reason().find("angle_random_walk"), std::string::npos)
      << strapdownInterval(in).reason();
  in.noise = ins::ImuNoise{};
  in.process.clock_sigma = 0;
  in.coupling = Coupling::Tight;
  const VecX tc = InsGraph([&] { InsGraphOptions o = go; o.coupling = Coupling::Tight; return o; }()).truth(2);
  in.from_state = &tc;
  EXPECT_NE(strapdownInterval(in).reason().find("clock_sigma"), std::string::npos) << strapdownInterval(in).reason();
}

TEST(ClockRandomWalkFactor, ErrorAndJacobians) {
  ProcessNoise noise;
  const ClockRandomWalkFactor f(0, 1, 2.0, noise);
  VecX xi = VecX::Random(20), xj = VecX::Random(20);
  VecX error;
  std::vector<MatX> analytic;
  f.evaluate({&xi, &xj}, error, &analytic);
  EXPECT_NEAR(error(0), xj(StateLayout::kClock) - xi(StateLayout::kClock) - 2.0 * xi(StateLayout::kClockDrift), 1e-14);
  EXPECT_NEAR(error(kNumSystems), xj(StateLayout::kClockDrift) - xi(StateLayout::kClockDrift), 1e-14);
  const auto numeric = numericalJacobians(f, {&xi, &xj});
  for (int k = 0; k < 2; ++k) EXPECT_LT((analytic[k] - numeric[k]).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(f.sqrtInformation()(0, 0), 1 / (noise.clock_sigma * std::sqrt(2.0)), 1e-12);
  const VecX lc = VecX::Zero(9);
  EXPECT_THROW(f.evaluate({&lc, &lc}, error, nullptr), std::invalid_argument);
  EXPECT_THROW(ClockRandomWalkFactor(0, 1, 0.0, noise), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

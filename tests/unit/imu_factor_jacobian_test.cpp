// The IMU preintegration factor and the bias random-walk factor: zero error at the state the
// preintegration predicts, analytic Jacobians equal to central differences on the manifold
// (attitude perturbed by retraction), at biases away from the preintegration's, on both the LC
// layout [X V Ba phi Bg] and the TC layout [X V Ba clocks drift phi Bg]; the same for the
// constant-velocity factor that joins strapdown states across a gap in the IMU.
#include <gtest/gtest.h>

#include <random>

#include "ins_test_support.h"
#include "solver/core/state_manifold.h"
#include "solver/factors/bias_random_walk_factor.h"
#include "solver/factors/imu_preintegration_factor.h"
#include "solver/factors/strapdown_without_imu_factor.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

using test::SimulatedRun;

constexpr Coupling kCouplings[] = {Coupling::Loose, Coupling::Tight};

VecX insState(const ins::NavState& s, const ins::ImuBias& b, Coupling c) {
  // TC clocks and drift at values the factors must ignore.
  VecX x = VecX::Constant(StateLayout::strapdownDimension(c), 123.0);
  x.segment<3>(StateLayout::kPosition) = s.position;
  x.segment<3>(StateLayout::kVelocity) = s.velocity;
  x.segment<3>(StateLayout::kAccelBias) = b.accel;
  x.segment<3>(StateLayout::attitudeIndex(c)) = ins::logMap(s.attitude);
  x.segment<3>(StateLayout::gyroBiasIndex(c)) = b.gyro;
  return x;
}

struct Interval {
  ins::NavState i;
  ins::ImuPreintegration pim{ins::ImuBias{}, ins::ImuNoise{}};
  Vec3 gravitation;
};

Interval drivingSecond(const SimulatedRun& run, double t, const ins::ImuBias& linearization) {
  Interval out;
  out.i = run.state(t);
  const auto imu = ins::intervalsBetween(run.imu, run.at(t), run.at(t + 1));
  out.pim = ins::ImuPreintegration(linearization, ins::ImuNoise{});
  out.pim.add(imu.intervals);
  out.gravitation = ins::gravitationEcef(out.i.position);
  return out;
}

void expectJacobiansMatch(const Factor& f, const std::vector<const VecX*>& states, Coupling c) {
  VecX error;
  std::vector<MatX> analytic;
  f.evaluate(states, error, &analytic);
  const auto numeric = numericalJacobians(f, states, {insStateManifold(c), insStateManifold(c)});
  ASSERT_EQ(analytic.size(), numeric.size());
  for (std::size_t k = 0; k < numeric.size(); ++k) {
    // Block by block, so that a wrong small block is not hidden by a large one.
    for (int r = 0; r < numeric[k].rows(); r += 3) {
      for (int col = 0; col < numeric[k].cols(); col += 3) {
        const int w = std::min<int>(3, static_cast<int>(numeric[k].cols()) - col);  // TC: 20 columns
        const MatX a = analytic[k].block(r, col, 3, w), n = numeric[k].block(r, col, 3, w);
        EXPECT_LT((a - n).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, n.cwiseAbs().maxCoeff()))
            << f.type() << " " << couplingName(c) << " state " << k << " rows " << r << " cols " << col << "\nanalytic\n" << a << "\nnumeric\n" << n;
      }
    }
  }
}

TEST(ImuPreintegrationFactor, ErrorVanishesAtThePredictedState) {
  const SimulatedRun run(test::rawImu(40));
  const ins::ImuBias b{Vec3(0.03, -0.02, 0.05), Vec3(1e-3, 2e-3, -1e-3)};
  const Interval in = drivingSecond(run, 20, ins::ImuBias{});
  const ins::NavState j = ins::predict(in.i, in.pim, b, in.gravitation);
  for (Coupling c : kCouplings) {
    const ImuPreintegrationFactor f(0, 1, in.pim, in.gravitation, c);
    const VecX xi = insState(in.i, b, c), xj = insState(j, b, c);
    VecX error;
    f.evaluate({&xi, &xj}, error, nullptr);
    EXPECT_LT(error.norm(), 1e-8) << couplingName(c) << " " << error.transpose();
    // And it sees a wrong state j: 1 cm of position, 1 mm/s, 0.1 mrad.
    VecX moved = xj, d = VecX::Zero(xj.size());
    d[0] = 0.01, d[4] = 1e-3, d[StateLayout::attitudeIndex(c)] = 1e-4;
    insStateManifold(c).retract(moved, d);
    f.evaluate({&xi, &moved}, error, nullptr);
    EXPECT_GT(error.segment<3>(0).norm(), 0.9e-4) << couplingName(c);
    EXPECT_GT(error.segment<3>(3).norm(), 0.9e-3) << couplingName(c);
    EXPECT_GT(error.segment<3>(6).norm(), 0.9e-2) << couplingName(c);
  }
}

TEST(ImuPreintegrationFactor, AnalyticJacobiansMatchNumericalOnTheManifold) {
  const SimulatedRun run(test::rawImu(60));
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n;
  for (Coupling c : kCouplings) {
    for (double t : {12.0, 25.0, 40.0}) {
      const ins::ImuBias linearization{Vec3(0.01, 0.0, -0.02), Vec3(-1e-3, 0, 2e-3)};
      const Interval in = drivingSecond(run, t, linearization);
      // States off the prediction and biases off the linearisation point, as during iterations.
      const ins::ImuBias b{Vec3(0.04, -0.01, 0.02), Vec3(3e-3, -2e-3, 1e-3)};
      const ins::NavState j = ins::predict(in.i, in.pim, b, in.gravitation);
      VecX xi = insState(in.i, b, c), xj = insState(j, b, c);
      const int dim = StateLayout::strapdownDimension(c);
      VecX di(dim), dj(dim);
      for (int k = 0; k < dim; ++k) di[k] = 0.01 * n(rng), dj[k] = 0.01 * n(rng);
      insStateManifold(c).retract(xi, di);
      insStateManifold(c).retract(xj, dj);
      const ImuPreintegrationFactor f(3, 4, in.pim, in.gravitation, c);
      expectJacobiansMatch(f, {&xi, &xj}, c);
    }
  }
}

TEST(ImuPreintegrationFactor, RefusesStatesOfAnotherLayoutAndTooShortAnInterval) {
  const SimulatedRun run(test::rawImu(20));
  const Interval in = drivingSecond(run, 12, ins::ImuBias{});
  const ImuPreintegrationFactor loose(0, 1, in.pim, in.gravitation, Coupling::Loose);
  const ImuPreintegrationFactor tight(0, 1, in.pim, in.gravitation, Coupling::Tight);
  const VecX small = VecX::Zero(9), lc = VecX::Zero(15), tc = VecX::Zero(20);
  VecX error;
  EXPECT_THROW(loose.evaluate({&small, &lc}, error, nullptr), std::invalid_argument);
  // A TC state read as LC would take the clocks for the attitude, and the reverse.
  EXPECT_THROW(loose.evaluate({&tc, &tc}, error, nullptr), std::invalid_argument);
  EXPECT_THROW(tight.evaluate({&lc, &lc}, error, nullptr), std::invalid_argument);
  ins::ImuPreintegration one(ins::ImuBias{}, ins::ImuNoise{});
  one.add(ins::ImuInterval{Vec3(0, 0, 9.8), Vec3::Zero(), 0.01});  // one interval: singular covariance
  EXPECT_THROW(ImuPreintegrationFactor(0, 1, one, in.gravitation, Coupling::Loose), std::invalid_argument);
}

TEST(BiasRandomWalkFactor, ErrorJacobiansAndNoise) {
  ins::ImuNoise noise;
  for (Coupling c : kCouplings) {
    const BiasRandomWalkFactor f(0, 1, 4.0, noise, c);
    const int dim = StateLayout::strapdownDimension(c), g = StateLayout::gyroBiasIndex(c);
    VecX xi = VecX::Random(dim), xj = VecX::Random(dim);
    VecX error;
    f.evaluate({&xi, &xj}, error, nullptr);
    EXPECT_LT((error.head<3>() - (xj.segment<3>(6) - xi.segment<3>(6))).norm(), 1e-15);
    EXPECT_LT((error.tail<3>() - (xj.segment<3>(g) - xi.segment<3>(g))).norm(), 1e-15);
    expectJacobiansMatch(f, {&xi, &xj}, c);
    // sigma = q sqrt(dt): information 1 / (q^2 dt)
    EXPECT_NEAR(f.sqrtInformation()(0, 0), 1 / (noise.accelBiasRandomWalk() * 2.0), 1e-9);
    EXPECT_NEAR(f.sqrtInformation()(5, 5), 1 / (noise.gyroBiasRandomWalk() * 2.0), 1e-3);
    EXPECT_THROW(BiasRandomWalkFactor(0, 1, 0.0, noise, c), std::invalid_argument);
  }
  const VecX lc = VecX::Zero(15);
  VecX error;
  EXPECT_THROW(BiasRandomWalkFactor(0, 1, 1.0, noise, Coupling::Tight).evaluate({&lc, &lc}, error, nullptr),
               std::invalid_argument);
}

TEST(StrapdownWithoutImuFactor, ErrorJacobiansAndNoise) {
  ProcessNoise process;
  for (Coupling c : kCouplings) {
    const StrapdownWithoutImuFactor f(0, 1, 4.0, process, 0.1, c);
    const int dim = StateLayout::strapdownDimension(c), a = StateLayout::attitudeIndex(c);
    VecX xi = VecX::Random(dim), xj = VecX::Random(dim);
    xi.segment<3>(a) = Vec3(0.4, -2.1, 1.2);  // large rotation vectors: Jr differs from identity
    xj.segment<3>(a) = Vec3(0.6, -1.9, 1.0);
    VecX error;
    f.evaluate({&xi, &xj}, error, nullptr);
    const Vec3 drift = xj.head<3>() - xi.head<3>() - 4.0 * xi.segment<3>(StateLayout::kVelocity);
    EXPECT_LT((error.head<3>() - drift).norm(), 1e-12);
    const Mat3 between = ins::expMap(xi.segment<3>(a)).transpose() * ins::expMap(xj.segment<3>(a));
    EXPECT_LT((error.tail<3>() - ins::logMap(between)).norm(), 1e-12);
    expectJacobiansMatch(f, {&xi, &xj}, c);
    // sigma = q sqrt(dt): position 0.3 * 2, attitude 0.1 * 2
    EXPECT_NEAR(f.sqrtInformation()(0, 0), 1 / (process.position_sigma * 2.0), 1e-12);
    EXPECT_NEAR(f.sqrtInformation()(8, 8), 1 / (0.1 * 2.0), 1e-12);
    EXPECT_THROW(StrapdownWithoutImuFactor(0, 1, 0.0, process, 0.1, c), std::invalid_argument);
    EXPECT_THROW(StrapdownWithoutImuFactor(0, 1, 1.0, process, 0.0, c), std::invalid_argument);
  }
}

}  // namespace
}  // namespace canyon

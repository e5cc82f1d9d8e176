// The IMU preintegration factor and the bias random-walk factor: zero error at the state the
// preintegration predicts, analytic Jacobians equal to central differences on the manifold
// (attitude perturbed by retraction), at biases away from the preintegration's.
#include <gtest/gtest.h>

#include <random>

#include "ins_test_support.h"
#include "solver/core/state_manifold.h"
#include "solver/factors/bias_random_walk_factor.h"
#include "solver/factors/imu_preintegration_factor.h"
#include "solver/ins/ins_state_layout.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

using ins::InsStateLayout;
using test::SimulatedRun;

VecX insState(const ins::NavState& s, const ins::ImuBias& b) {
  VecX x(InsStateLayout::kDim);
  x.segment<3>(InsStateLayout::kPosition) = s.position;
  x.segment<3>(InsStateLayout::kVelocity) = s.velocity;
  x.segment<3>(InsStateLayout::kAccelBias) = b.accel;
  x.segment<3>(InsStateLayout::kAttitude) = ins::logMap(s.attitude);
  x.segment<3>(InsStateLayout::kGyroBias) = b.gyro;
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

void expectJacobiansMatch(const Factor& f, const std::vector<const VecX*>& states) {
  VecX error;
  std::vector<MatX> analytic;
  f.evaluate(states, error, &analytic);
  const auto numeric = numericalJacobians(f, states, {insStateManifold(), insStateManifold()});
  ASSERT_EQ(analytic.size(), numeric.size());
  for (std::size_t k = 0; k < numeric.size(); ++k) {
    // Block by block, so that a wrong small block is not hidden by a large one.
    for (int r = 0; r < numeric[k].rows(); r += 3) {
      for (int c = 0; c < numeric[k].cols(); c += 3) {
        const MatX a = analytic[k].block(r, c, 3, 3), n = numeric[k].block(r, c, 3, 3);
        EXPECT_LT((a - n).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, n.cwiseAbs().maxCoeff()))
            << f.type() << " state " << k << " rows " << r << " cols " << c << "\nanalytic\n" << a << "\nnumeric\n" << n;
      }
    }
  }
}

TEST(ImuPreintegrationFactor, ErrorVanishesAtThePredictedState) {
  const SimulatedRun run(test::rawImu(40));
  const ins::ImuBias b{Vec3(0.03, -0.02, 0.05), Vec3(1e-3, 2e-3, -1e-3)};
  const Interval in = drivingSecond(run, 20, ins::ImuBias{});
  const ins::NavState j = ins::predict(in.i, in.pim, b, in.gravitation);
  const ImuPreintegrationFactor f(0, 1, in.pim, in.gravitation);
  const VecX xi = insState(in.i, b), xj = insState(j, b);
  VecX error;
  f.evaluate({&xi, &xj}, error, nullptr);
  EXPECT_LT(error.norm(), 1e-8) << error.transpose();
  // And it sees a wrong state j: 1 cm of position, 1 mm/s, 0.1 mrad.
  VecX moved = xj;
  insStateManifold().retract(moved, (VecX(15) << 0.01, 0, 0, 0, 1e-3, 0, 0, 0, 0, 1e-4, 0, 0, 0, 0, 0).finished());
  f.evaluate({&xi, &moved}, error, nullptr);
  EXPECT_GT(error.segment<3>(0).norm(), 0.9e-4);
  EXPECT_GT(error.segment<3>(3).norm(), 0.9e-3);
  EXPECT_GT(error.segment<3>(6).norm(), 0.9e-2);
}

TEST(ImuPreintegrationFactor, AnalyticJacobiansMatchNumericalOnTheManifold) {
  const SimulatedRun run(test::rawImu(60));
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n;
  for (double t : {12.0, 25.0, 40.0}) {
    const ins::ImuBias linearization{Vec3(0.01, 0.0, -0.02), Vec3(-1e-3, 0, 2e-3)};
    const Interval in = drivingSecond(run, t, linearization);
    // States off the prediction and biases off the linearisation point, as during iterations.
    const ins::ImuBias b{Vec3(0.04, -0.01, 0.02), Vec3(3e-3, -2e-3, 1e-3)};
    const ins::NavState j = ins::predict(in.i, in.pim, b, in.gravitation);
    VecX xi = insState(in.i, b), xj = insState(j, b);
    VecX di(15), dj(15);
    for (int k = 0; k < 15; ++k) di[k] = 0.01 * n(rng), dj[k] = 0.01 * n(rng);
    insStateManifold().retract(xi, di);
    insStateManifold().retract(xj, dj);
    const ImuPreintegrationFactor f(3, 4, in.pim, in.gravitation);
    expectJacobiansMatch(f, {&xi, &xj});
  }
}

TEST(ImuPreintegrationFactor, RefusesStatesThatAreNotInsStatesAndTooShortAnInterval) {
  const SimulatedRun run(test::rawImu(20));
  const Interval in = drivingSecond(run, 12, ins::ImuBias{});
  const ImuPreintegrationFactor f(0, 1, in.pim, in.gravitation);
  const VecX small = VecX::Zero(9), full = VecX::Zero(15);
  VecX error;
  EXPECT_THROW(f.evaluate({&small, &full}, error, nullptr), std::invalid_argument);
  ins::ImuPreintegration one(ins::ImuBias{}, ins::ImuNoise{});
  one.add(ins::ImuInterval{Vec3(0, 0, 9.8), Vec3::Zero(), 0.01});  // one interval: singular covariance
  EXPECT_THROW(ImuPreintegrationFactor(0, 1, one, in.gravitation), std::invalid_argument);
}

TEST(BiasRandomWalkFactor, ErrorJacobiansAndNoise) {
  ins::ImuNoise noise;
  const BiasRandomWalkFactor f(0, 1, 4.0, noise);
  VecX xi = VecX::Random(15), xj = VecX::Random(15);
  VecX error;
  f.evaluate({&xi, &xj}, error, nullptr);
  EXPECT_LT((error.head<3>() - (xj.segment<3>(6) - xi.segment<3>(6))).norm(), 1e-15);
  EXPECT_LT((error.tail<3>() - (xj.segment<3>(12) - xi.segment<3>(12))).norm(), 1e-15);
  expectJacobiansMatch(f, {&xi, &xj});
  // sigma = q sqrt(dt): information 1 / (q^2 dt)
  EXPECT_NEAR(f.sqrtInformation()(0, 0), 1 / (noise.accelBiasRandomWalk() * 2.0), 1e-9);
  EXPECT_NEAR(f.sqrtInformation()(5, 5), 1 / (noise.gyroBiasRandomWalk() * 2.0), 1e-3);
  EXPECT_THROW(BiasRandomWalkFactor(0, 1, 0.0, noise), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

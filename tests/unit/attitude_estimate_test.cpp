// The attitude the outputs carry: roll, pitch and heading invert ins::localAttitude, the
// quaternion is R_EB with w >= 0, variances come from the state's covariance (-1 where not
// computed), and a state without an attitude (AHRS, constant velocity) has none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/estimation/attitude_estimate.h"
#include "solver/geodesy.h"
#include "solver/ins/so3.h"
#include "solver/ins/static_alignment.h"

namespace canyon {
namespace {

TEST(LocalAngles, InvertLocalAttitudeOverTheirRanges) {
  for (double roll : {-3.0, -1.2, 0.0, 0.4, 2.9})
    for (double pitch : {-1.5, -0.3, 0.0, 0.7, 1.4})
      for (double heading : {-3.1, -2.0, 0.0, 1.0, 3.1}) {
        const ins::LocalAngles a = ins::localAngles(ins::localAttitude(roll, pitch, heading));
        EXPECT_NEAR(a.roll, roll, 1e-9) << roll << " " << pitch << " " << heading;
        EXPECT_NEAR(a.pitch, pitch, 1e-9);
        EXPECT_NEAR(a.heading, heading, 1e-9);
      }
}

TEST(LocalAngles, StraightUpPutsTheTurnIntoTheHeading) {
  for (double pitch : {M_PI / 2, -M_PI / 2}) {
    const Mat3 r = ins::localAttitude(0.0, pitch, 0.8);
    const ins::LocalAngles a = ins::localAngles(r);
    EXPECT_EQ(a.roll, 0.0);
    EXPECT_NEAR(a.pitch, pitch, 1e-7);
    EXPECT_LT((ins::localAttitude(a.roll, a.pitch, a.heading) - r).norm(), 1e-7);
  }
}

StateEstimate strapdownState(Coupling c, const Mat3& r_eb, const Vec3& position) {
  StateEstimate e;
  e.state = VecX::Zero(StateLayout::strapdownDimension(c));
  e.state.segment<3>(StateLayout::kPosition) = position;
  e.state.segment<3>(StateLayout::attitudeIndex(c)) = ins::logMap(r_eb);
  e.state.segment<3>(StateLayout::gyroBiasIndex(c)) = Vec3(1e-3, -2e-3, 3e-4);
  return e;
}

TEST(AttitudeEstimate, CarriesTheStrapdownStateInBothCouplings) {
  const Vec3 position = geodeticToEcef({0.39, 1.99, 30});
  const Mat3 r_lb = ins::localAttitude(0.05, -0.1, 2.5);
  const Mat3 r_eb = enuToEcefRotation(position) * r_lb;
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    StateEstimate e = strapdownState(c, r_eb, position);
    e.attitude_covariance = Vec3(1e-4, 2e-4, 3e-3).asDiagonal();
    const auto a = attitudeOf(e, c);
    ASSERT_TRUE(a) << couplingName(c);
    EXPECT_GE(a->body_to_ecef.w(), 0.0);
    EXPECT_LT((a->body_to_ecef.toRotationMatrix() - r_eb).norm(), 1e-12);
    EXPECT_NEAR(a->local.roll, 0.05, 1e-12);
    EXPECT_NEAR(a->local.pitch, -0.1, 1e-12);
    EXPECT_NEAR(a->local.heading, 2.5, 1e-12);
    EXPECT_EQ(a->attitude_variance, Vec3(1e-4, 2e-4, 3e-3));
    EXPECT_EQ(a->gyro_bias, Vec3(1e-3, -2e-3, 3e-4));
    EXPECT_EQ(a->gyro_bias_variance, Vec3::Constant(-1)) << "NaN covariance: not computed";
  }
}

TEST(AttitudeEstimate, QuaternionOfANearHalfTurnHasWNonNegative) {
  // Near a half turn the matrix's trace is negative and Eigen picks the sign of z, not of w: a
  // turn of -(pi - 0.01) about z comes out with w < 0 unless flipped.
  const Mat3 r = ins::expMap(Vec3(0, 0, -(M_PI - 0.01)));
  const Eigen::Quaterniond q = bodyToEcefQuaternion(r);
  EXPECT_GE(q.w(), 0.0);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_LT((q.toRotationMatrix() - r).norm(), 1e-12);
}

TEST(AttitudeEstimate, NoneWithoutAnAttitudeState) {
  for (Coupling c : {Coupling::Loose, Coupling::Tight}) {
    StateEstimate e;
    e.state = VecX::Zero(StateLayout::dimension(c));
    EXPECT_FALSE(attitudeOf(e, c)) << couplingName(c);
  }
  // A loosely coupled strapdown state (15) is not a tightly coupled one (20).
  StateEstimate lc;
  lc.state = VecX::Zero(StateLayout::strapdownDimension(Coupling::Loose));
  EXPECT_FALSE(attitudeOf(lc, Coupling::Tight));
}

}  // namespace
}  // namespace canyon

#pragma once
// An output sample's attitude fields (Estimate or WindowState) against the offline runner's state:
// bit for bit what attitudeOf gives, or has_attitude false when the state has no attitude.
#include <gtest/gtest.h>

#include "solver/estimation/attitude_estimate.h"

namespace canyon::test {

template <class Wire>
void expectAttitudeOf(const Wire& got, const StateEstimate& offline, Coupling coupling) {
  const std::optional<AttitudeEstimate> want = attitudeOf(offline, coupling);
  ASSERT_EQ(got.has_attitude, want.has_value());
  if (!want) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(got.attitude_wxyz[i], 0.0) << "no attitude: the fields stay zero";
    return;
  }
  const Eigen::Quaterniond& q = want->body_to_ecef;
  EXPECT_EQ(got.attitude_wxyz[0], q.w());
  EXPECT_EQ(got.attitude_wxyz[1], q.x());
  EXPECT_EQ(got.attitude_wxyz[2], q.y());
  EXPECT_EQ(got.attitude_wxyz[3], q.z());
  EXPECT_EQ(got.roll_pitch_yaw_rad[0], want->local.roll);
  EXPECT_EQ(got.roll_pitch_yaw_rad[1], want->local.pitch);
  EXPECT_EQ(got.roll_pitch_yaw_rad[2], want->local.heading);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got.gyro_bias[i], want->gyro_bias[i]);
    EXPECT_EQ(got.attitude_variance[i], want->attitude_variance[i]);
    EXPECT_EQ(got.gyro_bias_variance[i], want->gyro_bias_variance[i]);
  }
}

}  // namespace canyon::test

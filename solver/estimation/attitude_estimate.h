#pragma once
// The strapdown INS's attitude and gyro bias of one state, in the forms the outputs carry
// (docs/dds.md, docs/recording-format.md): R_EB as a unit quaternion, the roll, pitch and heading
// in the local ENU frame at the state's position, the gyro bias, and their variances. The server,
// the recorder and the offline runner all take them from here, so that they agree bit for bit.
#include <Eigen/Geometry>
#include <optional>

#include "solver/estimation/estimator.h"
#include "solver/ins/local_angles.h"

namespace canyon {

struct AttitudeEstimate {
  Eigen::Quaterniond body_to_ecef = Eigen::Quaterniond::Identity();  // R_EB, w >= 0
  ins::LocalAngles local;                // roll, pitch, heading of R_LB at the position
  Vec3 attitude_variance = Vec3::Constant(-1);   // rad^2 on the body-frame tangent (right perturbation); -1: not computed
  Vec3 gyro_bias = Vec3::Zero();                 // rad/s, body frame
  Vec3 gyro_bias_variance = Vec3::Constant(-1);  // (rad/s)^2; -1: not computed
};

// nullopt when the state has no attitude (AHRS mode, constant velocity: the GNSS layout only).
std::optional<AttitudeEstimate> attitudeOf(const StateEstimate& estimate, Coupling coupling);

// Sets the estimate's position covariance, and its attitude and gyro-bias covariances when the
// state is a strapdown one, from the state's full marginal covariance (the EKF's and the factor
// graph's newest state, so that both report the same blocks).
void setCovarianceBlocks(StateEstimate& estimate, const MatX& covariance, Coupling coupling);

// The body -> ECEF rotation as a quaternion with w >= 0 (q and -q are the same rotation).
Eigen::Quaterniond bodyToEcefQuaternion(const Mat3& r_eb);

}  // namespace canyon

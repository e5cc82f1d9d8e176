#pragma once
// IMU preintegration between two epochs i and j on the manifold (Forster, Carlone, Dellaert,
// Scaramuzza, "On-Manifold Preintegration for Real-Time Visual-Inertial Odometry", 2017), with the
// Earth's rotation handled exactly by writing the relations in the inertial frame that coincides
// with ECEF at t_i (docs/models.md, "IMU preintegration"). The body-frame deltas
//   dR_ij = prod Exp((w_k - bg) dt),  dv_ij = sum dR_ik a_k dt,  dp_ij = sum dv_ik dt + dR_ik a_k dt^2/2
// (a_k the bias-corrected force of interval k in its start frame, strapdown.h) depend only on the
// IMU and the bias, not on the states, so the states may move without re-integration; a bias
// change is applied to first order through the Jacobians of the deltas w.r.t. the biases.
#include <Eigen/Core>
#include <vector>

#include "solver/ins/imu_interval.h"
#include "solver/ins/imu_noise.h"
#include "solver/ins/nav_state.h"

namespace canyon::ins {

using Mat9 = Eigen::Matrix<double, 9, 9>;

struct PreintegratedDeltas {
  Mat3 rotation = Mat3::Identity();  // dR_ij
  Vec3 velocity = Vec3::Zero();      // dv_ij, body frame at i, m/s
  Vec3 position = Vec3::Zero();      // dp_ij, body frame at i, m
};

class ImuPreintegration {
 public:
  // Integrates with the biases fixed at `bias` (the linearisation point of the correction).
  // Throws std::invalid_argument for invalid noise.
  ImuPreintegration(const ImuBias& bias, const ImuNoise& noise);

  void add(const ImuInterval& imu);
  void add(const std::vector<ImuInterval>& imu);

  double dt() const { return dt_; }
  const ImuBias& bias() const { return bias_; }
  const PreintegratedDeltas& deltas() const { return deltas_; }
  // Covariance of the deltas' errors, order [rotation, velocity, position].
  const Mat9& covariance() const { return covariance_; }

  // The deltas at another bias, to first order in bias - bias().
  PreintegratedDeltas corrected(const ImuBias& bias) const;

  // Jacobians of the deltas w.r.t. the biases (rotation: of Log(dR(b)) on the right).
  const Mat3& rotationByGyro() const { return rotation_gyro_; }
  const Mat3& velocityByAccel() const { return velocity_accel_; }
  const Mat3& velocityByGyro() const { return velocity_gyro_; }
  const Mat3& positionByAccel() const { return position_accel_; }
  const Mat3& positionByGyro() const { return position_gyro_; }

 private:
  ImuBias bias_;
  double accel_density_, gyro_density_;
  double dt_ = 0;
  PreintegratedDeltas deltas_;
  Mat9 covariance_ = Mat9::Zero();
  Mat3 rotation_gyro_ = Mat3::Zero(), velocity_accel_ = Mat3::Zero(), velocity_gyro_ = Mat3::Zero(),
       position_accel_ = Mat3::Zero(), position_gyro_ = Mat3::Zero();
};

// Gravitation (normal gravity without the centrifugal part) at an ECEF position, m/s^2: the field
// the inertial-frame relations need.
Vec3 gravitationEcef(const Vec3& position);

// The Earth's terms of the relations over dt for a constant gravitation in ECEF: the velocity and
// position that gravitation adds in the inertial frame of t_i while the Earth turns under it.
struct EarthTerms {
  Mat3 rotation;            // W = Exp(w_ie dt): ECEF axes at t_j seen in the frame of t_i
  Vec3 gravity_velocity;    // G_v = int_0^dt Exp(w_ie t) gamma dt
  Vec3 gravity_position;    // G_p = int_0^dt int_0^s Exp(w_ie u) gamma du ds
};
EarthTerms earthTerms(double dt, const Vec3& gravitation);

// State j from state i, the deltas at `bias` and the gravitation held over the interval.
NavState predict(const NavState& i, const ImuPreintegration& pim, const ImuBias& bias, const Vec3& gravitation);

}  // namespace canyon::ins

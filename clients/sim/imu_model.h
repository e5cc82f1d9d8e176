#pragma once
// The simulated AHRS-grade IMU. Given the true specific force and angular rate (body frame) and the
// true attitude (body -> local ENU), it adds per axis
//   accelerometer: turn-on bias ~ N(0, sigma_b^2) + random walk q sqrt(dt) + white noise
//                  density * sqrt(rate) per sample;
//   gyro:          the same structure with the gyro parameters;
//   attitude:      roll, pitch and heading errors, each a Gauss-Markov process (slowly varying) with
//                  the configured standard deviation; heading error about the local vertical.
#include <Eigen/Geometry>
#include <random>

#include "clients/sim/gauss_markov.h"
#include "clients/sim/scenario.h"
#include "solver/measurements.h"

namespace canyon::sim {

class ImuModel {
 public:
  // Draws everything from its own random stream `rng`.
  ImuModel(const ImuOptions& options, std::mt19937_64 rng);

  // One sample; call once per sample time, in order (the biases and attitude errors evolve).
  ImuSample measure(GpsNanos time, const Vec3& specific_force, const Vec3& angular_rate,
                    const Eigen::Quaterniond& attitude_body_to_enu);

  const Vec3& accelBias() const { return accel_bias_; }
  const Vec3& gyroBias() const { return gyro_bias_; }

 private:
  ImuOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Vec3 accel_bias_ = Vec3::Zero(), gyro_bias_ = Vec3::Zero();
  GaussMarkov roll_error_, pitch_error_, yaw_error_;
  double step_s_;
};

}  // namespace canyon::sim

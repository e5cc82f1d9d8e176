#pragma once
// The simulated AHRS-grade IMU. Given the true specific force and angular rate (body frame) and the
// true attitude (body -> local ENU), it adds per axis
//   accelerometer: turn-on bias ~ N(0, sigma_b^2) + random walk q sqrt(dt) + white noise
//                  density * sqrt(rate) per sample;
//   gyro:          the same structure with the gyro parameters;
//   both:          a per-axis scale-factor error (1 + s) on the true value, s ~ N(0, sigma_ppm^2)
//                  drawn once from its own stream (so a zero sigma leaves every other draw as it was);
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
  // Draws the noise, biases and attitude errors from `rng`, the scale factors from `scale_rng`.
  ImuModel(const ImuOptions& options, std::mt19937_64 rng, std::mt19937_64 scale_rng);

  // One sample; call once per sample time, in order (the biases and attitude errors evolve).
  ImuSample measure(GpsNanos time, const Vec3& specific_force, const Vec3& angular_rate,
                    const Eigen::Quaterniond& attitude_body_to_enu);

  const Vec3& accelBias() const { return accel_bias_; }
  const Vec3& gyroBias() const { return gyro_bias_; }
  const Vec3& accelScaleFactor() const { return accel_scale_; }  // s per axis (0.001 = 1000 ppm)
  const Vec3& gyroScaleFactor() const { return gyro_scale_; }

 private:
  ImuOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  Vec3 accel_bias_ = Vec3::Zero(), gyro_bias_ = Vec3::Zero();
  Vec3 accel_scale_ = Vec3::Zero(), gyro_scale_ = Vec3::Zero();
  GaussMarkov roll_error_, pitch_error_, yaw_error_;
  double step_s_;
};

}  // namespace canyon::sim

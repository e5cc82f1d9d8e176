#include "clients/sim/imu_model.h"

#include <cmath>

namespace canyon::sim {
namespace {
constexpr double kDeg = M_PI / 180;
}

ImuModel::ImuModel(const ImuOptions& options, std::mt19937_64 rng, std::mt19937_64 scale_rng)
    : options_(options), rng_(rng), step_s_(1.0 / options.rate_hz) {
  std::normal_distribution<double> scale_normal;
  for (int i = 0; i < 3; ++i) accel_scale_[i] = options.accel_scale_factor_sigma_ppm * 1e-6 * scale_normal(scale_rng);
  for (int i = 0; i < 3; ++i) gyro_scale_[i] = options.gyro_scale_factor_sigma_ppm * 1e-6 * scale_normal(scale_rng);
  for (int i = 0; i < 3; ++i) accel_bias_[i] = options.accel_bias_sigma_mps2 * normal_(rng_);
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = options.gyro_bias_sigma_dps * kDeg * normal_(rng_);
  roll_error_ = GaussMarkov(options.attitude_correlation_s, step_s_, rng_);
  pitch_error_ = GaussMarkov(options.attitude_correlation_s, step_s_, rng_);
  yaw_error_ = GaussMarkov(options.attitude_correlation_s, step_s_, rng_);
}

ImuSample ImuModel::measure(GpsNanos time, const Vec3& specific_force, const Vec3& angular_rate,
                            const Eigen::Quaterniond& attitude) {
  const double root_rate = std::sqrt(options_.rate_hz);
  const double root_step = std::sqrt(step_s_);
  ImuSample s;
  s.time = time;
  for (int i = 0; i < 3; ++i) {
    s.specific_force[i] = (1 + accel_scale_[i]) * specific_force[i] + accel_bias_[i] +
                          options_.accel_noise_density * root_rate * normal_(rng_);
    s.angular_rate[i] = (1 + gyro_scale_[i]) * angular_rate[i] + gyro_bias_[i] +
                        options_.gyro_noise_density_dps * kDeg * root_rate * normal_(rng_);
  }
  const double roll = options_.attitude_roll_pitch_sigma_deg * kDeg * roll_error_.step(rng_);
  const double pitch = options_.attitude_roll_pitch_sigma_deg * kDeg * pitch_error_.step(rng_);
  const double yaw = options_.attitude_yaw_sigma_deg * kDeg * yaw_error_.step(rng_);
  if (options_.orientation) {
    // Heading error about the local vertical (left), tilt errors about the body axes (right).
    Eigen::Quaterniond reported = Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * attitude *
                                  Eigen::AngleAxisd(-pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX());
    reported.normalize();
    if (reported.w() < 0) reported.coeffs() = -reported.coeffs();  // one sign, for a stable log
    s.orientation = reported;
  }
  // The biases walk after the sample: the first sample carries the turn-on bias.
  for (int i = 0; i < 3; ++i) {
    accel_bias_[i] += options_.accel_bias_random_walk * root_step * normal_(rng_);
    gyro_bias_[i] += options_.gyro_bias_random_walk_dps * kDeg * root_step * normal_(rng_);
  }
  return s;
}

}  // namespace canyon::sim

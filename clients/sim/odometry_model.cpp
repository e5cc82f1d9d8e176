#include "clients/sim/odometry_model.h"

#include <cmath>

namespace canyon::sim {
namespace {
constexpr double kDeg = M_PI / 180;

double quantise(double value, double quantum) { return quantum > 0 ? quantum * std::round(value / quantum) : value; }
double statedVariance(double noise, double quantum) { return noise * noise + quantum * quantum / 12.0; }
}  // namespace

OdometryModel::OdometryModel(const WheelOdometryOptions& options, std::mt19937_64 rng)
    : options_(options), rng_(std::move(rng)) {}

OdometrySample OdometryModel::measure(GpsNanos time, double speed, double yaw_rate) {
  const WheelOdometryOptions& o = options_;
  OdometrySample s;
  s.time = time;
  const double measured_speed = (1 + o.speed_scale_error) * speed + o.speed_bias_mps + o.speed_noise_mps * normal_(rng_);
  const double measured_rate = yaw_rate + (o.yaw_rate_bias_dps + o.yaw_rate_noise_dps * normal_(rng_)) * kDeg;
  s.speed = quantise(measured_speed, o.speed_quantum_mps);
  s.yaw_rate = quantise(measured_rate, o.yaw_rate_quantum_dps * kDeg);
  s.speed_variance = statedVariance(o.speed_noise_mps, o.speed_quantum_mps);
  s.yaw_rate_variance = statedVariance(o.yaw_rate_noise_dps * kDeg, o.yaw_rate_quantum_dps * kDeg);
  return s;
}

}  // namespace canyon::sim

#pragma once
// The simulated wheel odometry. Given the true forward speed and yaw rate it reports
//   speed    = round_q((1 + scale_error) * v + bias + white noise)
//   yaw rate = round_q(omega + bias + white noise)
// with round_q the sensor's quantisation, and states the variance a receiver of the sample is
// told: noise^2 + q^2 / 12 (scale error and biases are unknown to it, as on a real vehicle bus).
#include <random>

#include "clients/sim/scenario.h"
#include "solver/measurements.h"

namespace canyon::sim {

class OdometryModel {
 public:
  OdometryModel(const WheelOdometryOptions& options, std::mt19937_64 rng);
  OdometrySample measure(GpsNanos time, double speed, double yaw_rate);

 private:
  WheelOdometryOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

}  // namespace canyon::sim

#include "solver/ins/imu_noise.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace canyon::ins {
namespace {
constexpr double kDeg = M_PI / 180;
constexpr double kRootHour = 60.0;  // sqrt(3600 s)
constexpr double kHour = 3600.0;
constexpr double kMilliG = 9.80665e-3;  // m/s^2

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0)
    throw std::invalid_argument(std::string("IMU noise ") + field + " must be finite and positive, not " +
                                std::to_string(value));
}
}  // namespace

void ImuNoise::validate() const {
  requirePositive(velocity_random_walk, "velocity_random_walk (m/s/sqrt(h))");
  requirePositive(angle_random_walk, "angle_random_walk (deg/sqrt(h))");
  requirePositive(accel_bias_instability, "accel_bias_instability (mg)");
  requirePositive(gyro_bias_instability, "gyro_bias_instability (deg/h)");
  requirePositive(bias_correlation_s, "bias_correlation_s (s)");
}

double ImuNoise::accelNoiseDensity() const { return velocity_random_walk / kRootHour; }
double ImuNoise::gyroNoiseDensity() const { return angle_random_walk * kDeg / kRootHour; }
// A random walk q grows to q sqrt(T) over T: q = instability / sqrt(T).
double ImuNoise::accelBiasRandomWalk() const { return accel_bias_instability * kMilliG / std::sqrt(bias_correlation_s); }
double ImuNoise::gyroBiasRandomWalk() const {
  return gyro_bias_instability * kDeg / kHour / std::sqrt(bias_correlation_s);
}

}  // namespace canyon::ins

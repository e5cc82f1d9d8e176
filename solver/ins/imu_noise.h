#pragma once
// The noise of one IMU, in the units of a datasheet, and its conversion to the continuous-time
// densities the preintegration and the bias random-walk factor use. Defaults: a consumer MEMS IMU
// (smartphone / automotive-grade class, e.g. Bosch BMI0xx, TDK ICM-4xxxx datasheets):
//   velocity random walk 0.1 m/s/sqrt(h)    (accelerometer white noise ~170 ug/sqrt(Hz))
//   angle random walk    0.3 deg/sqrt(h)    (gyro white noise 0.005 deg/s/sqrt(Hz))
//   accelerometer bias instability 0.1 mg, gyro bias instability 10 deg/h,
//   both modelled as random walks reaching that size over bias_correlation_s.
namespace canyon::ins {

struct ImuNoise {
  double velocity_random_walk = 0.1;     // m/s/sqrt(h)
  double angle_random_walk = 0.3;        // deg/sqrt(h)
  double accel_bias_instability = 0.1;   // mg
  double gyro_bias_instability = 10.0;   // deg/h
  double bias_correlation_s = 300.0;     // s, the time over which a bias wanders by its instability

  // Throws std::invalid_argument naming the field when a value is not finite and positive.
  void validate() const;

  // Continuous-time densities in SI units.
  double accelNoiseDensity() const;      // m/s^2/sqrt(Hz) = m/s/sqrt(s)
  double gyroNoiseDensity() const;       // rad/s/sqrt(Hz) = rad/sqrt(s)
  double accelBiasRandomWalk() const;    // m/s^2/sqrt(s)
  double gyroBiasRandomWalk() const;     // rad/s/sqrt(s)
};

}  // namespace canyon::ins

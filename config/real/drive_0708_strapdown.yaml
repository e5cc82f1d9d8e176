# drive_0708 (docs/results.md, "drive_0708: GNSS outages"): the error-state EKF on fixes made from
# the RTK track (canyon-ubx2log --fix-source track), weighted by their own covariance. The IMU
# noise is this IMU's as measured in the first 32 s at rest with the engine running: accelerometer
# 0.005 g per 100 Hz sample (0.3 m/s/sqrt(h)), gyro up to 2.3 deg/s per sample (vibration, 14-16
# deg/sqrt(h)); the biases' stability between the three standstills: under 0.01 deg/s on z, 1 mg.
gnss:
  use_fix_covariance: true
imu:
  mechanisation: strapdown
  noise:
    velocity_random_walk: 0.3
    angle_random_walk: 16
    accel_bias_instability: 1
    gyro_bias_instability: 50

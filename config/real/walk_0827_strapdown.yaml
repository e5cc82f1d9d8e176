# walk_0827 (docs/results.md, "walk_0827"): ES-EKF-TC with the raw IMU as a strapdown INS beside
# the constant-velocity run. The IMU noise is this sensor's as measured in the recording: at rest
# (the first 2 s and 116-128 s) the gyro's spread per sample is 0.02-0.04 deg/s and the
# accelerometer's 0.5-1.4 mg; walking, the hand's motion dominates both.
imu:
  mechanisation: strapdown

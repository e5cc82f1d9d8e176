# walk_0827 (docs/results.md, "walk_0827 with the raw IMU"): ES-EKF-TC with the raw IMU as a
# strapdown INS, beside the constant-velocity run; the IMU noise stays the consumer default. With
# this recording the INS does not align (the walk is too slow for the GNSS-track heading).
imu:
  mechanisation: strapdown

# drive_0708 (docs/results.md, "drive_0708: GNSS outages"): the same fixes with the
# constant-velocity model only, for comparison.
use_imu: false
gnss:
  use_fix_covariance: true

# walk_0827 (docs/results.md, "walk_0827 with the raw IMU"): the raw IMU as a strapdown INS, beside
# the constant-velocity run; the IMU noise stays the consumer default. A walker is slower than the
# car the alignment's defaults suit: its heading is taken over 20 s of GNSS track at 0.5 m/s or more
# (over 5 s the walk covers about 4 m, well under four sigmas of two single-point positions).
imu:
  mechanisation: strapdown
  alignment:
    heading_baseline_s: 20
    min_speed: 0.5
# The incremental smoother's Levenberg-Marquardt test rejects the steps of this walk (docs/results.md,
# "walk_0827 with the raw IMU"): a state left within the relinearisation threshold keeps its old
# linearisation point, the tight preintegration factor's model there disagrees with its cost, and
# no damping of the relinearised states removes that disagreement, so the update ends without the
# epoch's GNSS. Plain Gauss-Newton converges on every epoch and follows the ES-EKF.
smoother:
  levenberg_marquardt: false

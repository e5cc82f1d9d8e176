# canyon estimator configuration. Every key is optional; the values below are the defaults, which
# are the paper's (Wen et al., Table 1, (11), (24), (29)) where the paper gives one.
# Process noise is per sqrt(second): at the paper's 1 Hz epochs the per-epoch sigma is the paper's.

use_imu: true                 # false: constant-velocity motion model only
retention_s: 600              # marginalised history kept so that the window can grow back

process:
  position_sigma: 0.3         # m/sqrt(s), motion model (24)
  accel_bias_sigma: 0.01      # m/s^2/sqrt(s), accelerometer bias random walk (24)
  ins_velocity_sigma: 0.15    # m/s/sqrt(s), INS factor (29)
  no_imu_velocity_sigma: 1.0  # m/s/sqrt(s), constant velocity when no IMU is usable
  clock_sigma: 1.0            # m/sqrt(s), receiver clock bias random walk (per constellation)
  clock_drift_sigma: 0.5      # m/s/sqrt(s), common receiver clock drift random walk

initial:
  position_sigma: 30          # m, around the first GNSS solution
  velocity_sigma: 10          # m/s, around zero
  accel_bias_sigma: 0.1       # m/s^2
  clock_sigma: 100            # m, around the first single-point clocks
  absent_clock_sigma: 1000    # m, a constellation not seen in the first epoch
  clock_drift_sigma: 100      # m/s

gnss:
  s_uere: 10                  # m, (11): R = (HDOP * s_UERE)^2 I
  use_fix_covariance: false   # true: a fix's own covariance replaces (11) when it has one
  min_elevation_deg: 0        # pseudoranges below are not used
  pseudorange_loss: {kind: none, scale: 1.345}   # none | huber | cauchy | mixture, scale in sigma units
  pseudorange_mixture:        # kind mixture: self-tuning max-mixture per constellation (docs/models.md)
    max_components: 3         # BIC chooses 1..max_components from the residuals
    fit_window_s: 60          # s of whitened residuals each fit uses
    min_samples: 40           # residuals of a constellation before the first fit (Gaussian until then)
    min_sigma: 0.3            # sigma units: floor on every component's sigma
    core_min_share: 0.2       # the LOS core: least-mean component holding at least this share
    em_iterations: 200        # EM iterations per fit
  fix_loss: {kind: none, scale: 1.345}
  weighting:                  # (17) with Table 1, as a variance factor: sigma^2 = sigma0^2 f(el, C/N0)
    enabled: true
    sigma0: 1.0               # m
    T: 45                     # dB-Hz
    F: 10                     # dB-Hz
    A: 30
    a: 32
    min_elevation_deg: 5      # elevations below are clamped here in f (keeps 1/sin^2 finite)

ekf_consistency:              # EKF innovation chi-square test with RAIM-style exclusion
  enabled: false
  false_alarm: 1.0e-3         # probability that a consistent epoch fails the test
  max_exclusions: 6           # measurements excluded per epoch at most, worst first
  min_remaining: 5            # never fewer measurements than this

odometry:                     # vehicle odometry (docs/models.md, "Odometry")
  enabled: true               # false: odometry samples are accepted and ignored
  max_age_s: 0.2              # a speed older than this at an epoch is not used
  max_gap_s: 0.5              # a longer stretch without samples drops that interval's yaw-rate factor
  min_speed: 1.0              # m/s, below it the velocity direction is not used (no yaw-rate factor)
  non_holonomic: false        # constrain the lateral (with an AHRS heading) and vertical velocity to the odometer's
  non_holonomic_sigma: 0.1    # m/s

imu:
  max_gap_s: 0.1              # a longer stretch without IMU samples falls back to constant velocity
  mechanisation: ahrs         # ahrs: each sample's attitude (the paper); strapdown: raw IMU, attitude and gyro bias as states
  lever_arm: [0, 0, 0]        # m, GNSS antenna from the IMU in the body frame (x forward, y left, z up)
  noise:                      # raw IMU for the strapdown INS; defaults: a consumer MEMS IMU
    velocity_random_walk: 0.1   # m/s/sqrt(h), accelerometer white noise (~170 ug/sqrt(Hz))
    angle_random_walk: 0.3      # deg/sqrt(h), gyro white noise (0.005 deg/s/sqrt(Hz))
    accel_bias_instability: 0.1 # mg
    gyro_bias_instability: 10   # deg/h
    bias_correlation_s: 300     # s, time over which a bias wanders by its instability (random walk)
  vehicle_noise: {}           # per vehicle id, the keys of imu.noise that differ: {car1: {angle_random_walk: 0.1}}
  alignment:                  # strapdown only: before the first state (docs/models.md, "Alignment"); the defaults suit a car
    standstill_s: 1.0         # s of IMU at rest that make a standstill (roll, pitch and gyro bias from it)
    max_force_drift: 0.05     # m/s^2 the mean force may move within a standstill
    heading_baseline_s: 5.0   # s of GNSS track the heading is taken over (a walker: about 20)
    min_speed: 1.0            # m/s over the baseline (a walker: about 0.5)
    min_distance: 5.0         # m over the baseline, and at least
    min_distance_sigmas: 4    # this many sigmas of the difference of its end positions
    level_sigma_rest: 0.02    # rad, roll and pitch after a standstill
    level_sigma_unknown: 0.2  # rad, roll and pitch taken level without one
    gyro_bias_sigma_rest: 2.0e-4    # rad/s, gyro bias after a standstill
    gyro_bias_sigma_unknown: 0.01   # rad/s, without one
    min_heading_sigma: 0.05   # rad, floor of the heading's sigma (crab angle, slip)

smoother:
  window: batch               # seconds, batch (unbounded), or adaptive (chosen online within adaptive_window)
  adaptive_window:            # window: adaptive (docs/models.md, "Adaptive window"); canyon-offline and
                              # canyon-server read it (also the bounds of canyon-ctl set-window adaptive)
    min_s: 5                  # the shortest window
    max_s: 30                 # the longest (and the start)
    step_s: 5                 # candidate lengths max_s, max_s - step_s, ..., min_s
    recent_s: 2               # the newest epochs whose residuals are tested against the older part
    false_alarm: 1.0e-3       # probability that residuals of one error model fail the test
  max_iterations: 10          # Gauss-Newton / Levenberg-Marquardt iterations per epoch
  levenberg_marquardt: true
  initial_lambda: 1.0e-5
  step_tolerance: 1.0e-4
  linear_solver: cholesky     # cholesky (CHOLMOD) | qr (SPQR)
  backend: incremental        # incremental (canyon's own, kept across epochs) | reference (re-solve each epoch)
  # Incremental backend only (docs/performance.md, "How the incremental solver works"):
  relinearize_threshold: 1.0  # a state is relinearised when max |x - x_lin| exceeds this (m, m/s, ...)
  refactor_every: 500         # updates between full refactorisations while states leave the window
  wildfire_threshold: 1.0e-5  # back-substitution stops where the solution moves by less (0: full)
  reweight_tolerance: 1.0e-4  # relative change of a robust weight that re-enters its factor
  # Both backends: graduated non-convexity for robust factors (start widened, narrow per iteration)
  graduated_non_convexity: false
  gnc_initial_widening: 8     # a new robust factor's loss scale (a mixture's sigmas) starts this wide
  gnc_step: 2                 # and narrows by this factor per iteration down to the loss itself

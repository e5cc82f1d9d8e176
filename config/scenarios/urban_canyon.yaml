# canyon-sim bundled scenario: a five-minute car drive through a Manhattan-like street grid near
# Hong Kong, GPS + BeiDou with line-of-sight noise, multipath and NLOS, an AHRS-grade IMU at 100 Hz.
# Every key is listed with its default value (this file IS the built-in default); keys left out of a
# scenario file keep these values; unknown keys are errors. docs/simulator.md explains the models.
#   canyon-sim --scenario config/scenarios/urban_canyon.yaml -o urban_canyon.log

seed: 1                        # all randomness: std::mt19937_64 streams of this seed
origin_latitude_deg: 22.3      # start of the drive and origin of the street grid
origin_longitude_deg: 114.17
origin_height_m: 10            # above the WGS84 ellipsoid
start_gps_week: 2200
start_time_of_week_s: 280800   # Wednesday 06:00 GPS = about 13:40 local time (ionosphere near its peak)
gnss_rate_hz: 1
position_fixes: true           # FIX lines: weighted SPP of every epoch
output: canyon-sim.log         # "-" writes to standard output

drive:
  duration_s: 300
  initial_rest_s: 10           # standing still at the start
  max_speed_mps: 15            # cruise speed of each stretch drawn in [cruise_speed_min, max_speed]
  cruise_speed_min_mps: 8
  turn_speed_mps: 4
  acceleration_mps2: 1.5       # peak of the smooth (sin^2) acceleration pulses
  braking_mps2: 2.0
  turn_length_m: 25            # arc length of each 90-degree turn
  blocks_per_leg_min: 1        # blocks driven straight between turns
  blocks_per_leg_max: 3
  stop_probability: 0.25       # red light at an intersection crossed straight
  stop_duration_min_s: 5
  stop_duration_max_s: 15
  area_half_size_m: 800        # the route heads back towards the start outside this square
  terrain_amplitude_m: 1.5     # gentle hills, grades up to about 2.4 %
  terrain_wavelength_m: 400
  roll_per_lateral_acceleration_deg: 0.5
  pitch_per_longitudinal_acceleration_deg: 0.2

city:
  buildings: true              # false = open sky (only LOS signals)
  grid_bearing_deg: 29         # first street axis, clockwise from north
  block_length_m: 120          # street centre to street centre
  street_width_min_m: 20
  street_width_max_m: 30
  lots_per_block_side: 3       # 9 buildings per block
  building_height_min_m: 20
  building_height_max_m: 80
  gap_probability: 0.15        # open lots between buildings
  antenna_height_m: 1.5

constellation:
  gps: true                    # 24 nominal slots of the GPS SPS Performance Standard
  beidou: true                 # MEO Walker 24/3/1
  beidou_geo_igso: true        # plus 5 GEO and 3 IGSO
  glonass: false               # 24 slots in three planes at 64.8 deg
  elevation_mask_deg: 10
  satellite_clock_max_s: 0.001 # satellite clock offsets uniform in +-1 ms (reported)
  satellite_clock_drift_max: 1e-11

atmosphere:
  iono_night_vertical_m: 1.5   # Klobuchar-like, GPS L1 (BeiDou B1I scaled by 1/f^2)
  iono_day_amplitude_m: 4
  iono_period_s: 86400
  relative_humidity: 0.7       # Saastamoinen wet delay
  iono_residual_fraction: 0    # reported corrections are exact: the mixture below is the whole error
  tropo_residual_fraction: 0

# The pseudorange error mixture, fixed from the paper's Fig. 10 before any estimator was run.
signal:
  cn0_horizon_dbhz: 30         # C/N0 = 30 + 18 sin(el) dB-Hz (+ 1 dB noise)
  cn0_zenith_dbhz: 48
  cn0_noise_db: 1
  los_sigma0_m: 1              # LOS: N(0, sigma0^2 f(el, C/N0)), f of the paper's (17) with Table 1
  multipath: true
  multipath_margin_deg: 15     # LOS within 15 deg above the skyline: multipath with probability 0.5
  multipath_probability: 0.5
  multipath_mean_m: 4          # multipath: N(4, 3^2)
  multipath_sigma_m: 3
  multipath_cn0_loss_db: 3
  nlos: true
  nlos_probability: 0.7        # a signal just below the skyline is received by reflection with 0.7,
  nlos_depth_scale_deg: 20     # ... times exp(-(skyline - el) / 20 deg) deeper in the shadow
  nlos_mean_gps_m: 38.76       # NLOS: |N(mean, 10^2)|, means from the paper's text
  nlos_mean_beidou_m: 32.62
  nlos_sigma_m: 10
  nlos_cn0_loss_min_db: 6
  nlos_cn0_loss_max_db: 10
  multipath_correlation_s: 2   # Gauss-Markov correlation times; LOS errors are white
  nlos_correlation_s: 5
  reception_correlation_s: 10
  doppler_noise_mps: 0.1

clock:
  initial_bias_max_m: 100000   # common receiver clock bias, uniform in +-100 km (0.33 ms)
  initial_drift_sigma_mps: 3
  bias_random_walk_m: 0.05     # m/sqrt(s)
  drift_random_walk_mps: 0.01  # m/s/sqrt(s)
  inter_system_bias_sigma_m: 10  # BeiDou minus GPS

imu:
  enabled: true
  rate_hz: 100
  orientation: true            # AHRS quaternion (body -> local ENU) with every sample; false: raw IMU only
  accel_noise_density: 0.0008  # m/s^2/sqrt(Hz), i.e. 0.008 m/s^2 per sample at 100 Hz
  accel_bias_sigma_mps2: 0.03  # turn-on bias per axis (about 3 mg)
  accel_bias_random_walk: 0.0002  # m/s^2/sqrt(s)
  gyro_noise_density_dps: 0.03 # deg/s/sqrt(Hz)
  gyro_bias_sigma_dps: 0.1
  gyro_bias_random_walk_dps: 0.001  # deg/s/sqrt(s)
  accel_scale_factor_sigma_ppm: 0  # per-axis scale-factor error, fixed per run (raw IMU studies)
  gyro_scale_factor_sigma_ppm: 0
  attitude_roll_pitch_sigma_deg: 0.2
  attitude_yaw_sigma_deg: 1
  attitude_correlation_s: 60

odometry:                      # wheel odometry (vehicle bus); off so the documented GNSS/IMU figures hold
  enabled: false               # --set odometry.enabled=true adds ODOM records
  rate_hz: 10
  speed_scale_error: 0.01      # constant fractional scale-factor error (tyre radius)
  speed_bias_mps: 0.02         # constant offset
  speed_noise_mps: 0.05        # white, per sample
  speed_quantum_mps: 0.01      # resolution of the reported speed
  yaw_rate_bias_dps: 0.05      # constant gyro offset
  yaw_rate_noise_dps: 0.1      # white, per sample
  yaw_rate_quantum_dps: 0.01   # resolution of the reported yaw rate

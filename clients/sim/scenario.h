#pragma once
// Every parameter of a simulated urban-canyon scenario, with its default. The defaults are the
// bundled scenario config/scenarios/urban_canyon.yaml; docs/simulator.md explains each model.
// Angles are degrees here (they are typed by people); the simulator converts them.
//
// The pseudorange error mixture (SignalOptions) was fixed once, from the paper's Fig. 10, before
// any estimator ran on simulated data. It is not a tuning knob for making an estimator look good.
#include <cstdint>
#include <string>

namespace canyon {

// The car's drive: straight streets joined by 90-degree turns, with smooth speed changes.
struct DriveOptions {
  double duration_s = 300;               // length of the simulated run
  double initial_rest_s = 10;            // the car stands still first (static IMU, settled receiver)
  double max_speed_mps = 15;             // cruise speeds are drawn in [cruise_speed_min, max_speed]
  double cruise_speed_min_mps = 8;
  double turn_speed_mps = 4;             // constant speed through every turn
  double acceleration_mps2 = 1.5;        // peak of each smooth speed-up
  double braking_mps2 = 2.0;             // peak of each smooth slow-down
  double turn_length_m = 25;             // arc length of a 90-degree turn
  int blocks_per_leg_min = 1;            // blocks driven straight between turns, drawn uniformly
  int blocks_per_leg_max = 3;
  double stop_probability = 0.25;        // chance of a stop (red light) at an intersection crossed straight
  double stop_duration_min_s = 5;
  double stop_duration_max_s = 15;
  double area_half_size_m = 800;         // outside this square around the start, turns head back
  double terrain_amplitude_m = 1.5;      // gentle hills: h = A (sin(k u) + sin(k v)), k = 2 pi / wavelength
  double terrain_wavelength_m = 400;
  double roll_per_lateral_acceleration_deg = 0.5;       // body roll per m/s^2 of cornering
  double pitch_per_longitudinal_acceleration_deg = 0.2;  // squat and dive per m/s^2
};

// The city: a Manhattan-like grid of streets with buildings on every block.
struct CityOptions {
  bool buildings = true;                 // false: open sky (no buildings, hence no multipath or NLOS)
  double grid_bearing_deg = 29;          // direction of the first street axis, clockwise from north
  double block_length_m = 120;           // street centre to street centre
  double street_width_min_m = 20;        // each street's width is drawn in [min, max]
  double street_width_max_m = 30;
  int lots_per_block_side = 3;           // a block holds lots^2 buildings
  double building_height_min_m = 20;     // each building's height is drawn in [min, max]
  double building_height_max_m = 80;
  double gap_probability = 0.15;         // chance that a lot is open (no building)
  double antenna_height_m = 1.5;         // above the street
};

// Nominal constellations (circular Keplerian orbits, no perturbations).
struct ConstellationOptions {
  bool gps = true;                       // the 24 nominal slots of the GPS SPS performance standard
  bool beidou = true;                    // BeiDou MEO: Walker 24/3/1 at 55 deg
  bool beidou_geo_igso = true;           // plus 5 GEO and 3 IGSO satellites (visible from East Asia)
  bool glonass = false;                  // 24 nominal slots in three planes at 64.8 deg
  double elevation_mask_deg = 10;        // satellites below are not tracked
  double satellite_clock_max_s = 1e-3;   // each satellite clock offset is uniform in +-max
  double satellite_clock_drift_max = 1e-11;  // s/s, uniform in +-max
};

// Atmospheric delays. The simulator reports exactly what it applied unless a residual is set.
struct AtmosphereOptions {
  double iono_night_vertical_m = 1.5;    // Klobuchar-like vertical delay on GPS L1 at night
  double iono_day_amplitude_m = 4.0;     // extra vertical delay at the 14:00 local-time peak
  double iono_period_s = 86400;          // width of the daytime cosine (Klobuchar's period)
  double relative_humidity = 0.7;        // for the Saastamoinen wet delay (standard atmosphere)
  double iono_residual_fraction = 0;     // per-satellite relative error of the reported iono (sigma)
  double tropo_residual_fraction = 0;    // per-satellite relative error of the reported tropo (sigma)
};

// Signal strength and the three-component pseudorange error mixture (paper Fig. 10).
struct SignalOptions {
  double cn0_horizon_dbhz = 30;          // C/N0 = horizon + (zenith - horizon) sin(el) + noise
  double cn0_zenith_dbhz = 48;
  double cn0_noise_db = 1.0;
  double los_sigma0_m = 1.0;             // LOS: N(0, sigma0^2 f(el, C/N0)), f of the paper's (17)
  bool multipath = true;
  double multipath_margin_deg = 15;      // LOS signals less than this above the skyline may be
  double multipath_probability = 0.5;    // ... multipath-affected, with this probability
  double multipath_mean_m = 4.0;         // multipath: N(mean, sigma^2), a small positive bias
  double multipath_sigma_m = 3.0;
  double multipath_cn0_loss_db = 3;
  bool nlos = true;                      // false: blocked signals are never received
  double nlos_probability = 0.7;         // chance that a signal just below the skyline is received
  double nlos_depth_scale_deg = 20;      // ... falling as exp(-(skyline - elevation) / scale) deeper down
  double nlos_mean_gps_m = 38.76;        // NLOS: |N(mean, sigma^2)|, means from the paper's text (GPS's for GLONASS too)
  double nlos_mean_beidou_m = 32.62;
  double nlos_sigma_m = 10.0;
  double nlos_cn0_loss_min_db = 6;       // NLOS signals are weaker by a loss drawn in [min, max]
  double nlos_cn0_loss_max_db = 10;
  double multipath_correlation_s = 2;    // correlation times of the multipath and NLOS errors and of
  double nlos_correlation_s = 5;         // the reception decisions (first-order Gauss-Markov);
  double reception_correlation_s = 10;   // LOS errors are white
  double doppler_noise_mps = 0.1;        // range-rate noise behind the reported Doppler
};

// Receiver clock: a common bias with drift (random walks) plus a constant BeiDou-GPS bias.
struct ReceiverClockOptions {
  double initial_bias_max_m = 1e5;       // initial common bias uniform in +-max (1e5 m = 0.33 ms)
  double initial_drift_sigma_mps = 3;    // initial drift ~ N(0, sigma^2)
  double bias_random_walk_m = 0.05;      // m / sqrt(s)
  double drift_random_walk_mps = 0.01;   // m/s / sqrt(s)
  double inter_system_bias_sigma_m = 10; // BeiDou minus GPS, constant, ~ N(0, sigma^2)
};

// An AHRS-grade MEMS IMU (Xsens MTi-10/30 class) with an orientation output.
struct ImuOptions {
  bool enabled = true;
  double rate_hz = 100;
  bool orientation = true;                    // report the AHRS attitude with each sample
  double accel_noise_density = 8e-4;          // m/s^2/sqrt(Hz) (80 ug/sqrt(Hz))
  double accel_bias_sigma_mps2 = 0.03;        // turn-on bias per axis ~ N(0, sigma^2) (~3 mg)
  double accel_bias_random_walk = 2e-4;       // m/s^2/sqrt(s)
  double gyro_noise_density_dps = 0.03;       // deg/s/sqrt(Hz)
  double gyro_bias_sigma_dps = 0.1;           // turn-on bias per axis, deg/s
  double gyro_bias_random_walk_dps = 1e-3;    // deg/s/sqrt(s)
  double accel_scale_factor_sigma_ppm = 0;    // per-axis scale-factor error ~ N(0, sigma^2), fixed per run
  double gyro_scale_factor_sigma_ppm = 0;
  double attitude_roll_pitch_sigma_deg = 0.2; // AHRS attitude error, slowly varying
  double attitude_yaw_sigma_deg = 1.0;
  double attitude_correlation_s = 60;
};

// Wheel odometry (wheel-speed sensors and a yaw-rate gyro on the vehicle bus). Off in the bundled
// scenario so that its documented GNSS/IMU figures stay as they are; --set odometry.enabled=true.
struct WheelOdometryOptions {
  bool enabled = false;
  double rate_hz = 10;
  double speed_scale_error = 0.01;      // constant fractional scale-factor error (tyre radius)
  double speed_bias_mps = 0.02;         // constant offset
  double speed_noise_mps = 0.05;        // white, per sample
  double speed_quantum_mps = 0.01;      // resolution of the reported speed
  double yaw_rate_bias_dps = 0.05;      // constant gyro offset
  double yaw_rate_noise_dps = 0.1;      // white, per sample
  double yaw_rate_quantum_dps = 0.01;   // resolution of the reported yaw rate
};

struct ScenarioOptions {
  std::uint64_t seed = 1;                // everything random comes from std::mt19937_64 streams of it
  double origin_latitude_deg = 22.3;     // start of the drive (Hong Kong)
  double origin_longitude_deg = 114.17;
  double origin_height_m = 10;
  int start_gps_week = 2200;
  double start_time_of_week_s = 280800;  // Wednesday 06:00 GPS, about 13:40 local time
  double gnss_rate_hz = 1;
  bool position_fixes = true;            // write the SPP fix of every epoch (FIX lines)
  std::string output = "canyon-sim.log"; // used by canyon-sim; "-" is standard output

  DriveOptions drive;
  CityOptions city;
  ConstellationOptions constellation;
  AtmosphereOptions atmosphere;
  SignalOptions signal;
  ReceiverClockOptions clock;
  ImuOptions imu;
  WheelOdometryOptions odometry;
};

// Throws std::runtime_error naming the first offending key ("drive.duration_s: ...") and why.
void validateScenario(const ScenarioOptions& options);

}  // namespace canyon

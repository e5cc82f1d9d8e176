#include "clients/sim/scenario.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "clients/sim/city_model.h"
#include "clients/sim/drive.h"
#include "clients/sim/scenario_fields.h"
#include "clients/sim/speed_profile.h"
#include "clients/sim/street_route.h"

namespace canyon {
namespace {

// Bounds that keep a run in memory: every record is held until the log is written.
constexpr double kMaxDurationS = 86400;
constexpr double kMaxRecords = 2e7;
// Bound on the building lots the city holds (8 bytes each).
constexpr double kMaxLots = 2e7;

[[noreturn]] void reject(const std::string& key, double value, const std::string& why) {
  throw std::runtime_error(fmt::format("{} = {}: {}", key, value, why));
}

void requireRange(const std::string& key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) reject(key, value, fmt::format("must be in [{}, {}]", lo, hi));
}
void requireNonNegative(const std::string& key, double value) {
  if (!(value >= 0)) reject(key, value, "must not be negative");
}
void requireProbability(const std::string& key, double value) { requireRange(key, value, 0, 1); }
void requireOrdered(const std::string& low_key, double low, const std::string& high_key, double high) {
  if (!(low <= high)) reject(low_key, low, fmt::format("must not exceed {} = {}", high_key, high));
}

void validateTop(const ScenarioOptions& o) {
  requireRange("origin_latitude_deg", o.origin_latitude_deg, -85, 85);
  requireRange("origin_longitude_deg", o.origin_longitude_deg, -180, 360);
  requireRange("origin_height_m", o.origin_height_m, -500, 9000);
  requireRange("start_gps_week", o.start_gps_week, 0, 10000);
  if (!(o.start_time_of_week_s >= 0 && o.start_time_of_week_s < 604800)) {
    reject("start_time_of_week_s", o.start_time_of_week_s, "must be in [0, 604800)");
  }
  requireRange("gnss_rate_hz", o.gnss_rate_hz, 0.01, 100);
  if (o.output.empty()) throw std::runtime_error("output: must not be empty (\"-\" is standard output)");
}

void validateDrive(const ScenarioOptions& o) {
  const DriveOptions& d = o.drive;
  requireRange("drive.duration_s", d.duration_s, 1e-3, kMaxDurationS);
  requireRange("drive.initial_rest_s", d.initial_rest_s, 0, kMaxDurationS);
  requireRange("drive.max_speed_mps", d.max_speed_mps, 0.1, 60);
  requireRange("drive.cruise_speed_min_mps", d.cruise_speed_min_mps, 0.1, 60);
  requireRange("drive.turn_speed_mps", d.turn_speed_mps, 0.1, 60);
  requireOrdered("drive.turn_speed_mps", d.turn_speed_mps, "drive.cruise_speed_min_mps", d.cruise_speed_min_mps);
  requireOrdered("drive.cruise_speed_min_mps", d.cruise_speed_min_mps, "drive.max_speed_mps", d.max_speed_mps);
  requireRange("drive.acceleration_mps2", d.acceleration_mps2, 0.05, 10);
  requireRange("drive.braking_mps2", d.braking_mps2, 0.05, 10);
  requireRange("drive.turn_length_m", d.turn_length_m, 1, 200);
  requireRange("drive.blocks_per_leg_min", d.blocks_per_leg_min, 1, 100);
  requireRange("drive.blocks_per_leg_max", d.blocks_per_leg_max, 1, 100);
  requireOrdered("drive.blocks_per_leg_min", d.blocks_per_leg_min, "drive.blocks_per_leg_max", d.blocks_per_leg_max);
  requireProbability("drive.stop_probability", d.stop_probability);
  requireRange("drive.stop_duration_min_s", d.stop_duration_min_s, 0, 3600);
  requireRange("drive.stop_duration_max_s", d.stop_duration_max_s, 0, 3600);
  requireOrdered("drive.stop_duration_min_s", d.stop_duration_min_s, "drive.stop_duration_max_s", d.stop_duration_max_s);
  requireRange("drive.area_half_size_m", d.area_half_size_m, 1, 20000);
  requireRange("drive.terrain_amplitude_m", d.terrain_amplitude_m, 0, 100);
  requireRange("drive.terrain_wavelength_m", d.terrain_wavelength_m, 10, 1e5);
  if (2 * M_PI * d.terrain_amplitude_m / d.terrain_wavelength_m > 0.15) {
    reject("drive.terrain_amplitude_m", d.terrain_amplitude_m,
           "with drive.terrain_wavelength_m this makes slopes steeper than 15 %");
  }
  requireRange("drive.roll_per_lateral_acceleration_deg", d.roll_per_lateral_acceleration_deg, -5, 5);
  requireRange("drive.pitch_per_longitudinal_acceleration_deg", d.pitch_per_longitudinal_acceleration_deg, -5, 5);
}

void validateCity(const ScenarioOptions& o) {
  const CityOptions& c = o.city;
  requireRange("city.grid_bearing_deg", c.grid_bearing_deg, -360, 360);
  requireRange("city.block_length_m", c.block_length_m, 30, 2000);
  requireRange("city.street_width_min_m", c.street_width_min_m, 3, 200);
  requireRange("city.street_width_max_m", c.street_width_max_m, 3, 200);
  requireOrdered("city.street_width_min_m", c.street_width_min_m, "city.street_width_max_m", c.street_width_max_m);
  if (c.block_length_m - c.street_width_max_m < 10) {
    reject("city.street_width_max_m", c.street_width_max_m, "leaves blocks shorter than 10 m between streets");
  }
  requireRange("city.lots_per_block_side", c.lots_per_block_side, 1, 20);
  requireRange("city.building_height_min_m", c.building_height_min_m, 0, 1000);
  requireRange("city.building_height_max_m", c.building_height_max_m, 0, 1000);
  requireOrdered("city.building_height_min_m", c.building_height_min_m, "city.building_height_max_m",
                 c.building_height_max_m);
  requireProbability("city.gap_probability", c.gap_probability);
  requireRange("city.antenna_height_m", c.antenna_height_m, 0, 10);
}

// The street geometry must leave room for every manoeuvre the planner can ask for.
void validateDriveFitsStreets(const ScenarioOptions& o) {
  const DriveOptions& d = o.drive;
  const CityOptions& c = o.city;
  const double extent = sim::StreetRoute::turnExtent(d.turn_length_m);
  if (extent > c.street_width_min_m) {
    reject("drive.turn_length_m", d.turn_length_m,
           fmt::format("a turn this long reaches {:.1f} m from the intersection and would cut through the "
                       "corner building (city.street_width_min_m = {})", extent, c.street_width_min_m));
  }
  if (c.block_length_m - 2 * extent < 1) {
    reject("city.block_length_m", c.block_length_m,
           fmt::format("too short for two turns of {:.1f} m reach each (drive.turn_length_m = {})", extent,
                       d.turn_length_m));
  }
  const double stop_offset = sim::stopLineOffset(c);
  const double to_stop = c.block_length_m - extent - stop_offset;
  const double braking = sim::SpeedProfile::changeDistance(d.turn_speed_mps, 0, d.braking_mps2);
  if (to_stop < braking) {
    reject("city.block_length_m", c.block_length_m,
           fmt::format("too short: after a turn the car needs {:.1f} m to stop but has {:.1f} m before the "
                       "next stop line", braking, to_stop));
  }
}

// The city covers every lot a trace from the drive can reach; keep that in memory bounds.
void validateCitySize(const ScenarioOptions& o) {
  const CityOptions& c = o.city;
  if (!c.buildings) return;
  const double reach = o.drive.area_half_size_m + (o.drive.blocks_per_leg_max + 1) * c.block_length_m +
                       std::max(0.0, c.building_height_max_m - c.antenna_height_m) /
                           std::tan(sim::CityModel::kMinRelevantElevation);
  const double blocks = 2 * (std::ceil(reach / c.block_length_m) + 1);
  const double lots = blocks * blocks * c.lots_per_block_side * c.lots_per_block_side;
  if (lots > kMaxLots) {
    reject("drive.area_half_size_m", o.drive.area_half_size_m,
           fmt::format("the city for this area would hold {:.3g} building lots (limit {:.3g}); use a smaller area, "
                       "longer blocks or fewer city.lots_per_block_side", lots, kMaxLots));
  }
}

void validateSky(const ScenarioOptions& o) {
  const ConstellationOptions& k = o.constellation;
  if (!k.gps && !k.beidou && !k.glonass)
    throw std::runtime_error("constellation: enable at least one of gps, beidou and glonass");
  requireRange("constellation.elevation_mask_deg", k.elevation_mask_deg, 0, 60);
  requireRange("constellation.satellite_clock_max_s", k.satellite_clock_max_s, 0, 1e-2);
  requireRange("constellation.satellite_clock_drift_max", k.satellite_clock_drift_max, 0, 1e-8);

  const AtmosphereOptions& a = o.atmosphere;
  requireRange("atmosphere.iono_night_vertical_m", a.iono_night_vertical_m, 0, 50);
  requireRange("atmosphere.iono_day_amplitude_m", a.iono_day_amplitude_m, 0, 100);
  requireRange("atmosphere.iono_period_s", a.iono_period_s, 3600, 200000);
  requireProbability("atmosphere.relative_humidity", a.relative_humidity);
  requireRange("atmosphere.iono_residual_fraction", a.iono_residual_fraction, 0, 1);
  requireRange("atmosphere.tropo_residual_fraction", a.tropo_residual_fraction, 0, 1);

  const SignalOptions& s = o.signal;
  requireRange("signal.cn0_horizon_dbhz", s.cn0_horizon_dbhz, 15, 55);
  requireRange("signal.cn0_zenith_dbhz", s.cn0_zenith_dbhz, 15, 55);
  requireOrdered("signal.cn0_horizon_dbhz", s.cn0_horizon_dbhz, "signal.cn0_zenith_dbhz", s.cn0_zenith_dbhz);
  requireRange("signal.cn0_noise_db", s.cn0_noise_db, 0, 10);
  requireRange("signal.los_sigma0_m", s.los_sigma0_m, 1e-3, 100);
  requireRange("signal.multipath_margin_deg", s.multipath_margin_deg, 0, 90);
  requireProbability("signal.multipath_probability", s.multipath_probability);
  requireRange("signal.multipath_mean_m", s.multipath_mean_m, -100, 100);
  requireRange("signal.multipath_sigma_m", s.multipath_sigma_m, 0, 100);
  requireRange("signal.multipath_cn0_loss_db", s.multipath_cn0_loss_db, 0, 30);
  requireProbability("signal.nlos_probability", s.nlos_probability);
  requireRange("signal.nlos_depth_scale_deg", s.nlos_depth_scale_deg, 0.1, 1e6);
  requireRange("signal.nlos_mean_gps_m", s.nlos_mean_gps_m, 0, 1000);
  requireRange("signal.nlos_mean_beidou_m", s.nlos_mean_beidou_m, 0, 1000);
  requireRange("signal.nlos_sigma_m", s.nlos_sigma_m, 0, 1000);
  requireRange("signal.nlos_cn0_loss_min_db", s.nlos_cn0_loss_min_db, 0, 30);
  requireRange("signal.nlos_cn0_loss_max_db", s.nlos_cn0_loss_max_db, 0, 30);
  requireOrdered("signal.nlos_cn0_loss_min_db", s.nlos_cn0_loss_min_db, "signal.nlos_cn0_loss_max_db",
                 s.nlos_cn0_loss_max_db);
  requireRange("signal.multipath_correlation_s", s.multipath_correlation_s, 0, 3600);
  requireRange("signal.nlos_correlation_s", s.nlos_correlation_s, 0, 3600);
  requireRange("signal.reception_correlation_s", s.reception_correlation_s, 0, 3600);
  requireRange("signal.doppler_noise_mps", s.doppler_noise_mps, 0, 100);

  const ReceiverClockOptions& r = o.clock;
  requireRange("clock.initial_bias_max_m", r.initial_bias_max_m, 0, 1e6);
  requireRange("clock.initial_drift_sigma_mps", r.initial_drift_sigma_mps, 0, 1000);
  requireRange("clock.bias_random_walk_m", r.bias_random_walk_m, 0, 100);
  requireRange("clock.drift_random_walk_mps", r.drift_random_walk_mps, 0, 100);
  requireRange("clock.inter_system_bias_sigma_m", r.inter_system_bias_sigma_m, 0, 1e4);
}

void validateImu(const ScenarioOptions& o) {
  const ImuOptions& i = o.imu;
  requireRange("imu.rate_hz", i.rate_hz, 1, 2000);
  requireNonNegative("imu.accel_noise_density", i.accel_noise_density);
  requireNonNegative("imu.accel_bias_sigma_mps2", i.accel_bias_sigma_mps2);
  requireNonNegative("imu.accel_bias_random_walk", i.accel_bias_random_walk);
  requireNonNegative("imu.gyro_noise_density_dps", i.gyro_noise_density_dps);
  requireNonNegative("imu.gyro_bias_sigma_dps", i.gyro_bias_sigma_dps);
  requireNonNegative("imu.gyro_bias_random_walk_dps", i.gyro_bias_random_walk_dps);
  requireRange("imu.accel_scale_factor_sigma_ppm", i.accel_scale_factor_sigma_ppm, 0, 1e5);
  requireRange("imu.gyro_scale_factor_sigma_ppm", i.gyro_scale_factor_sigma_ppm, 0, 1e5);
  requireRange("imu.attitude_roll_pitch_sigma_deg", i.attitude_roll_pitch_sigma_deg, 0, 30);
  requireRange("imu.attitude_yaw_sigma_deg", i.attitude_yaw_sigma_deg, 0, 90);
  requireRange("imu.attitude_correlation_s", i.attitude_correlation_s, 0, 86400);
  const double records = o.drive.duration_s * ((i.enabled ? i.rate_hz : 0) + 3 * o.gnss_rate_hz);
  if (records > kMaxRecords) {
    reject("drive.duration_s", o.drive.duration_s,
           fmt::format("with these rates the run would hold {:.3g} records in memory (limit {:.3g}); "
                       "shorten it or lower imu.rate_hz / gnss_rate_hz", records, kMaxRecords));
  }
}

void validateOdometry(const ScenarioOptions& o) {
  const WheelOdometryOptions& w = o.odometry;
  requireRange("odometry.rate_hz", w.rate_hz, 1, 1000);
  requireRange("odometry.speed_scale_error", w.speed_scale_error, -0.5, 0.5);
  requireRange("odometry.speed_bias_mps", w.speed_bias_mps, -10, 10);
  requireRange("odometry.speed_noise_mps", w.speed_noise_mps, 0, 10);
  requireRange("odometry.speed_quantum_mps", w.speed_quantum_mps, 0, 10);
  requireRange("odometry.yaw_rate_bias_dps", w.yaw_rate_bias_dps, -90, 90);
  requireRange("odometry.yaw_rate_noise_dps", w.yaw_rate_noise_dps, 0, 90);
  requireRange("odometry.yaw_rate_quantum_dps", w.yaw_rate_quantum_dps, 0, 90);
  // The log states a positive variance; white noise or the quantisation must give one.
  if (w.speed_noise_mps == 0 && w.speed_quantum_mps == 0)
    reject("odometry.speed_noise_mps", 0, "and odometry.speed_quantum_mps cannot both be 0 (no stated variance)");
  if (w.yaw_rate_noise_dps == 0 && w.yaw_rate_quantum_dps == 0)
    reject("odometry.yaw_rate_noise_dps", 0, "and odometry.yaw_rate_quantum_dps cannot both be 0 (no stated variance)");
}

}  // namespace

void validateScenario(const ScenarioOptions& options) {
  // Every number first: the range checks below assume finite values.
  ScenarioOptions copy = options;
  for (const ScenarioField& f : scenarioFields(copy)) {
    if (auto* d = std::get_if<double*>(&f.value); d && !std::isfinite(**d)) reject(f.key, **d, "must be finite");
  }
  validateTop(options);
  validateDrive(options);
  validateCity(options);
  validateDriveFitsStreets(options);
  validateCitySize(options);
  validateSky(options);
  validateImu(options);
  validateOdometry(options);
}

}  // namespace canyon

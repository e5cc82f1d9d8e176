#include "clients/sim/scenario_fields.h"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

namespace canyon {
namespace {

double parseDouble(const std::string& key, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw std::runtime_error(fmt::format("{}: '{}' is not a finite number", key, text));
  }
  return v;
}

int parseInt(const std::string& key, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || v < INT32_MIN || v > INT32_MAX) {
    throw std::runtime_error(fmt::format("{}: '{}' is not an integer", key, text));
  }
  return static_cast<int>(v);
}

std::uint64_t parseUnsigned(const std::string& key, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(begin, &end, 10);
  if (text.empty() || text[0] == '-' || end == begin || *end != '\0' || errno == ERANGE) {
    throw std::runtime_error(fmt::format("{}: '{}' is not a non-negative integer", key, text));
  }
  return static_cast<std::uint64_t>(v);
}

bool parseBool(const std::string& key, const std::string& text) {
  std::string lower = text;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == "true" || lower == "on" || lower == "yes") return true;
  if (lower == "false" || lower == "off" || lower == "no") return false;
  throw std::runtime_error(fmt::format("{}: '{}' is not a boolean (true or false)", key, text));
}

}  // namespace

std::vector<ScenarioField> scenarioFields(ScenarioOptions& o) {
  auto& d = o.drive;
  auto& c = o.city;
  auto& k = o.constellation;
  auto& a = o.atmosphere;
  auto& s = o.signal;
  auto& r = o.clock;
  auto& i = o.imu;
  auto& w = o.odometry;
  return {
      {"seed", &o.seed},
      {"origin_latitude_deg", &o.origin_latitude_deg},
      {"origin_longitude_deg", &o.origin_longitude_deg},
      {"origin_height_m", &o.origin_height_m},
      {"start_gps_week", &o.start_gps_week},
      {"start_time_of_week_s", &o.start_time_of_week_s},
      {"gnss_rate_hz", &o.gnss_rate_hz},
      {"position_fixes", &o.position_fixes},
      {"output", &o.output},

      {"drive.duration_s", &d.duration_s},
      {"drive.initial_rest_s", &d.initial_rest_s},
      {"drive.max_speed_mps", &d.max_speed_mps},
      {"drive.cruise_speed_min_mps", &d.cruise_speed_min_mps},
      {"drive.turn_speed_mps", &d.turn_speed_mps},
      {"drive.acceleration_mps2", &d.acceleration_mps2},
      {"drive.braking_mps2", &d.braking_mps2},
      {"drive.turn_length_m", &d.turn_length_m},
      {"drive.blocks_per_leg_min", &d.blocks_per_leg_min},
      {"drive.blocks_per_leg_max", &d.blocks_per_leg_max},
      {"drive.stop_probability", &d.stop_probability},
      {"drive.stop_duration_min_s", &d.stop_duration_min_s},
      {"drive.stop_duration_max_s", &d.stop_duration_max_s},
      {"drive.area_half_size_m", &d.area_half_size_m},
      {"drive.terrain_amplitude_m", &d.terrain_amplitude_m},
      {"drive.terrain_wavelength_m", &d.terrain_wavelength_m},
      {"drive.roll_per_lateral_acceleration_deg", &d.roll_per_lateral_acceleration_deg},
      {"drive.pitch_per_longitudinal_acceleration_deg", &d.pitch_per_longitudinal_acceleration_deg},

      {"city.buildings", &c.buildings},
      {"city.grid_bearing_deg", &c.grid_bearing_deg},
      {"city.block_length_m", &c.block_length_m},
      {"city.street_width_min_m", &c.street_width_min_m},
      {"city.street_width_max_m", &c.street_width_max_m},
      {"city.lots_per_block_side", &c.lots_per_block_side},
      {"city.building_height_min_m", &c.building_height_min_m},
      {"city.building_height_max_m", &c.building_height_max_m},
      {"city.gap_probability", &c.gap_probability},
      {"city.antenna_height_m", &c.antenna_height_m},

      {"constellation.gps", &k.gps},
      {"constellation.beidou", &k.beidou},
      {"constellation.beidou_geo_igso", &k.beidou_geo_igso},
      {"constellation.glonass", &k.glonass},
      {"constellation.elevation_mask_deg", &k.elevation_mask_deg},
      {"constellation.satellite_clock_max_s", &k.satellite_clock_max_s},
      {"constellation.satellite_clock_drift_max", &k.satellite_clock_drift_max},

      {"atmosphere.iono_night_vertical_m", &a.iono_night_vertical_m},
      {"atmosphere.iono_day_amplitude_m", &a.iono_day_amplitude_m},
      {"atmosphere.iono_period_s", &a.iono_period_s},
      {"atmosphere.relative_humidity", &a.relative_humidity},
      {"atmosphere.iono_residual_fraction", &a.iono_residual_fraction},
      {"atmosphere.tropo_residual_fraction", &a.tropo_residual_fraction},

      {"signal.cn0_horizon_dbhz", &s.cn0_horizon_dbhz},
      {"signal.cn0_zenith_dbhz", &s.cn0_zenith_dbhz},
      {"signal.cn0_noise_db", &s.cn0_noise_db},
      {"signal.los_sigma0_m", &s.los_sigma0_m},
      {"signal.multipath", &s.multipath},
      {"signal.multipath_margin_deg", &s.multipath_margin_deg},
      {"signal.multipath_probability", &s.multipath_probability},
      {"signal.multipath_mean_m", &s.multipath_mean_m},
      {"signal.multipath_sigma_m", &s.multipath_sigma_m},
      {"signal.multipath_cn0_loss_db", &s.multipath_cn0_loss_db},
      {"signal.nlos", &s.nlos},
      {"signal.nlos_probability", &s.nlos_probability},
      {"signal.nlos_depth_scale_deg", &s.nlos_depth_scale_deg},
      {"signal.nlos_mean_gps_m", &s.nlos_mean_gps_m},
      {"signal.nlos_mean_beidou_m", &s.nlos_mean_beidou_m},
      {"signal.nlos_sigma_m", &s.nlos_sigma_m},
      {"signal.nlos_cn0_loss_min_db", &s.nlos_cn0_loss_min_db},
      {"signal.nlos_cn0_loss_max_db", &s.nlos_cn0_loss_max_db},
      {"signal.multipath_correlation_s", &s.multipath_correlation_s},
      {"signal.nlos_correlation_s", &s.nlos_correlation_s},
      {"signal.reception_correlation_s", &s.reception_correlation_s},
      {"signal.doppler_noise_mps", &s.doppler_noise_mps},

      {"clock.initial_bias_max_m", &r.initial_bias_max_m},
      {"clock.initial_drift_sigma_mps", &r.initial_drift_sigma_mps},
      {"clock.bias_random_walk_m", &r.bias_random_walk_m},
      {"clock.drift_random_walk_mps", &r.drift_random_walk_mps},
      {"clock.inter_system_bias_sigma_m", &r.inter_system_bias_sigma_m},

      {"imu.enabled", &i.enabled},
      {"imu.rate_hz", &i.rate_hz},
      {"imu.orientation", &i.orientation},
      {"imu.accel_noise_density", &i.accel_noise_density},
      {"imu.accel_bias_sigma_mps2", &i.accel_bias_sigma_mps2},
      {"imu.accel_bias_random_walk", &i.accel_bias_random_walk},
      {"imu.gyro_noise_density_dps", &i.gyro_noise_density_dps},
      {"imu.gyro_bias_sigma_dps", &i.gyro_bias_sigma_dps},
      {"imu.gyro_bias_random_walk_dps", &i.gyro_bias_random_walk_dps},
      {"imu.accel_scale_factor_sigma_ppm", &i.accel_scale_factor_sigma_ppm},
      {"imu.gyro_scale_factor_sigma_ppm", &i.gyro_scale_factor_sigma_ppm},
      {"imu.attitude_roll_pitch_sigma_deg", &i.attitude_roll_pitch_sigma_deg},
      {"imu.attitude_yaw_sigma_deg", &i.attitude_yaw_sigma_deg},
      {"imu.attitude_correlation_s", &i.attitude_correlation_s},

      {"odometry.enabled", &w.enabled},
      {"odometry.rate_hz", &w.rate_hz},
      {"odometry.speed_scale_error", &w.speed_scale_error},
      {"odometry.speed_bias_mps", &w.speed_bias_mps},
      {"odometry.speed_noise_mps", &w.speed_noise_mps},
      {"odometry.speed_quantum_mps", &w.speed_quantum_mps},
      {"odometry.yaw_rate_bias_dps", &w.yaw_rate_bias_dps},
      {"odometry.yaw_rate_noise_dps", &w.yaw_rate_noise_dps},
      {"odometry.yaw_rate_quantum_dps", &w.yaw_rate_quantum_dps},
  };
}

void setScenarioValue(ScenarioOptions& options, const std::string& key, const std::string& text) {
  for (auto& field : scenarioFields(options)) {
    if (field.key != key) continue;
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          if constexpr (std::is_same_v<T, double>) {
            *target = parseDouble(key, text);
          } else if constexpr (std::is_same_v<T, int>) {
            *target = parseInt(key, text);
          } else if constexpr (std::is_same_v<T, bool>) {
            *target = parseBool(key, text);
          } else if constexpr (std::is_same_v<T, std::uint64_t>) {
            *target = parseUnsigned(key, text);
          } else {
            *target = text;
          }
        },
        field.value);
    return;
  }
  throw std::runtime_error(fmt::format("unknown scenario key '{}'", key));
}

std::string scenarioValueText(const ScenarioField& field) {
  return std::visit(
      [](auto* target) -> std::string {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, double>) {
          return fmt::format("{}", *target);  // shortest text that reads back exactly
        } else if constexpr (std::is_same_v<T, bool>) {
          return *target ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return *target;
        } else {
          return fmt::format("{}", *target);
        }
      },
      field.value);
}

}  // namespace canyon

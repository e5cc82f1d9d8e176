#include "solver/core/estimator_options.h"

#include <gtest/gtest.h>

#include "solver/window.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

namespace canyon {
namespace {

// Every option the YAML config sets: its key, another valid value, and the field it sets (as a
// number). One list drives the checks below, so a new option is compared once it is listed, and
// the bundled config cannot hold a key the list lacks.
struct Option {
  std::string key;        // dotted YAML path
  std::string other;      // a valid value that differs from the default
  std::function<double(const EstimatorOptions&)> field;
};

const std::vector<Option>& everyOption() {
  using O = const EstimatorOptions&;
  static const std::vector<Option> list = {
      {"use_imu", "false", [](O o) { return o.use_imu; }},
      {"retention_s", "300", [](O o) { return o.retention_s; }},
      {"process.position_sigma", "0.7", [](O o) { return o.process.position_sigma; }},
      {"process.accel_bias_sigma", "0.7", [](O o) { return o.process.accel_bias_sigma; }},
      {"process.ins_velocity_sigma", "0.7", [](O o) { return o.process.ins_velocity_sigma; }},
      {"process.no_imu_velocity_sigma", "0.7", [](O o) { return o.process.no_imu_velocity_sigma; }},
      {"process.clock_sigma", "0.7", [](O o) { return o.process.clock_sigma; }},
      {"process.clock_drift_sigma", "0.7", [](O o) { return o.process.clock_drift_sigma; }},
      {"initial.position_sigma", "7", [](O o) { return o.initial.position_sigma; }},
      {"initial.velocity_sigma", "7", [](O o) { return o.initial.velocity_sigma; }},
      {"initial.accel_bias_sigma", "7", [](O o) { return o.initial.accel_bias_sigma; }},
      {"initial.clock_sigma", "7", [](O o) { return o.initial.clock_sigma; }},
      {"initial.absent_clock_sigma", "7", [](O o) { return o.initial.absent_clock_sigma; }},
      {"initial.clock_drift_sigma", "7", [](O o) { return o.initial.clock_drift_sigma; }},
      {"gnss.s_uere", "7", [](O o) { return o.gnss.s_uere; }},
      {"gnss.use_fix_covariance", "true", [](O o) { return o.gnss.use_fix_covariance; }},
      {"gnss.min_elevation_deg", "10", [](O o) { return o.gnss.min_elevation; }},
      {"gnss.pseudorange_loss.kind", "huber", [](O o) { return static_cast<int>(o.gnss.pseudorange_loss.kind); }},
      {"gnss.pseudorange_loss.scale", "2", [](O o) { return o.gnss.pseudorange_loss.scale; }},
      {"gnss.pseudorange_mixture.max_components", "2", [](O o) { return o.gnss.pseudorange_mixture.max_components; }},
      {"gnss.pseudorange_mixture.fit_window_s", "10", [](O o) { return o.gnss.pseudorange_mixture.fit_window_s; }},
      {"gnss.pseudorange_mixture.min_samples", "20", [](O o) { return o.gnss.pseudorange_mixture.min_samples; }},
      {"gnss.pseudorange_mixture.min_sigma", "0.5", [](O o) { return o.gnss.pseudorange_mixture.min_sigma; }},
      {"gnss.pseudorange_mixture.core_min_share", "0.3", [](O o) { return o.gnss.pseudorange_mixture.core_min_share; }},
      {"gnss.pseudorange_mixture.em_iterations", "50", [](O o) { return o.gnss.pseudorange_mixture.em_iterations; }},
      {"gnss.fix_loss.kind", "cauchy", [](O o) { return static_cast<int>(o.gnss.fix_loss.kind); }},
      {"gnss.fix_loss.scale", "2", [](O o) { return o.gnss.fix_loss.scale; }},
      {"gnss.weighting.enabled", "false", [](O o) { return o.gnss.pseudorange.enabled; }},
      {"gnss.weighting.sigma0", "2", [](O o) { return o.gnss.pseudorange.sigma0; }},
      {"gnss.weighting.T", "40", [](O o) { return o.gnss.pseudorange.threshold_T; }},
      {"gnss.weighting.F", "12", [](O o) { return o.gnss.pseudorange.F; }},
      {"gnss.weighting.A", "31", [](O o) { return o.gnss.pseudorange.A; }},
      {"gnss.weighting.a", "30", [](O o) { return o.gnss.pseudorange.a; }},
      {"gnss.weighting.min_elevation_deg", "10", [](O o) { return o.gnss.pseudorange.min_elevation; }},
      {"ekf_consistency.enabled", "true", [](O o) { return o.ekf_consistency.enabled; }},
      {"ekf_consistency.false_alarm", "0.01", [](O o) { return o.ekf_consistency.false_alarm; }},
      {"ekf_consistency.max_exclusions", "2", [](O o) { return o.ekf_consistency.max_exclusions; }},
      {"ekf_consistency.min_remaining", "6", [](O o) { return o.ekf_consistency.min_remaining; }},
      {"imu.max_gap_s", "0.2", [](O o) { return o.imu.max_gap_s; }},
      {"imu.mechanisation", "strapdown", [](O o) { return static_cast<int>(o.imu.mechanisation); }},
      {"imu.lever_arm", "[0.5, -0.2, 1.2]", [](O o) { return o.imu.lever_arm.norm(); }},
      {"imu.noise.velocity_random_walk", "0.05", [](O o) { return o.imu_noise.velocity_random_walk; }},
      {"imu.noise.angle_random_walk", "0.15", [](O o) { return o.imu_noise.angle_random_walk; }},
      {"imu.noise.accel_bias_instability", "0.05", [](O o) { return o.imu_noise.accel_bias_instability; }},
      {"imu.noise.gyro_bias_instability", "5", [](O o) { return o.imu_noise.gyro_bias_instability; }},
      {"imu.noise.bias_correlation_s", "100", [](O o) { return o.imu_noise.bias_correlation_s; }},
      {"imu.alignment.standstill_s", "2", [](O o) { return o.alignment.standstill_s; }},
      {"imu.alignment.max_force_drift", "0.1", [](O o) { return o.alignment.max_force_drift; }},
      {"imu.alignment.heading_baseline_s", "20", [](O o) { return o.alignment.heading_baseline_s; }},
      {"imu.alignment.min_speed", "0.5", [](O o) { return o.alignment.min_speed; }},
      {"imu.alignment.min_distance", "8", [](O o) { return o.alignment.min_distance; }},
      {"imu.alignment.min_distance_sigmas", "3", [](O o) { return o.alignment.min_distance_sigmas; }},
      {"imu.alignment.level_sigma_rest", "0.03", [](O o) { return o.alignment.level_sigma_rest; }},
      {"imu.alignment.level_sigma_unknown", "0.3", [](O o) { return o.alignment.level_sigma_unknown; }},
      {"imu.alignment.gyro_bias_sigma_rest", "3.0e-4", [](O o) { return o.alignment.gyro_bias_sigma_rest; }},
      {"imu.alignment.gyro_bias_sigma_unknown", "0.02", [](O o) { return o.alignment.gyro_bias_sigma_unknown; }},
      {"imu.alignment.min_heading_sigma", "0.1", [](O o) { return o.alignment.min_heading_sigma; }},
      {"odometry.enabled", "false", [](O o) { return o.odometry.enabled; }},
      {"odometry.max_age_s", "0.5", [](O o) { return o.odometry.max_age_s; }},
      {"odometry.max_gap_s", "1", [](O o) { return o.odometry.max_gap_s; }},
      {"odometry.min_speed", "2", [](O o) { return o.odometry.min_speed; }},
      {"odometry.non_holonomic", "true", [](O o) { return o.odometry.non_holonomic; }},
      {"odometry.non_holonomic_sigma", "0.3", [](O o) { return o.odometry.non_holonomic_sigma; }},
      {"smoother.window", "30", [](O o) { return o.smoother.window.seconds(); }},
      {"smoother.max_iterations", "3", [](O o) { return o.smoother.max_iterations; }},
      {"smoother.levenberg_marquardt", "false", [](O o) { return o.smoother.levenberg_marquardt; }},
      {"smoother.initial_lambda", "1e-3", [](O o) { return o.smoother.initial_lambda; }},
      {"smoother.step_tolerance", "1e-3", [](O o) { return o.smoother.step_tolerance; }},
      {"smoother.linear_solver", "qr", [](O o) { return static_cast<int>(o.smoother.linear_solver); }},
      {"smoother.backend", "reference", [](O o) { return static_cast<int>(o.smoother.backend); }},
      {"smoother.relinearize_threshold", "0.5", [](O o) { return o.smoother.relinearize_threshold; }},
      {"smoother.refactor_every", "100", [](O o) { return o.smoother.refactor_every; }},
      {"smoother.wildfire_threshold", "0", [](O o) { return o.smoother.wildfire_threshold; }},
      {"smoother.reweight_tolerance", "1e-3", [](O o) { return o.smoother.reweight_tolerance; }},
      {"smoother.graduated_non_convexity", "true", [](O o) { return o.smoother.graduated_non_convexity; }},
      {"smoother.gnc_initial_widening", "4", [](O o) { return o.smoother.gnc_initial_widening; }},
      {"smoother.gnc_step", "3", [](O o) { return o.smoother.gnc_step; }},
  };
  return list;
}

// "a.b.c" and v as YAML: "{a: {b: {c: v}}}".
std::string nested(const std::string& key, const std::string& value) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return "{" + key + ": " + value + "}";
  return "{" + key.substr(0, dot) + ": " + nested(key.substr(dot + 1), value) + "}";
}

// The dotted paths of every scalar in a YAML map.
void leafKeys(const YAML::Node& node, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) leafKeys(kv.second, key + ".", out);
    else out.insert(key);
  }
}

TEST(EstimatorOptions, BundledConfigEqualsTheBuiltInDefaults) {
  const std::string path = std::string(CANYON_CONFIG_DIR) + "/canyon.yaml";
  const EstimatorOptions file = loadEstimatorOptions(path);
  const EstimatorOptions d;
  std::set<std::string> listed;
  for (const Option& option : everyOption()) {
    listed.insert(option.key);
    EXPECT_EQ(option.field(file), option.field(d)) << option.key;
  }
  std::set<std::string> in_file;
  leafKeys(YAML::LoadFile(path), "", in_file);
  // The adaptive window's keys are the window policy's (tests/unit/adaptive_window_test.cpp).
  for (auto it = in_file.begin(); it != in_file.end();)
    it = it->rfind("smoother.adaptive_window.", 0) == 0 ? in_file.erase(it) : std::next(it);
  EXPECT_EQ(in_file, listed) << "config/canyon.yaml and the option list name different keys";
}

TEST(EstimatorOptions, EveryListedKeySetsItsOwnFieldAndNoOther) {
  const EstimatorOptions d;
  for (const Option& option : everyOption()) {
    const EstimatorOptions o = parseEstimatorOptions(nested(option.key, option.other), "test");
    for (const Option& other : everyOption())
      if (other.key == option.key) EXPECT_NE(other.field(o), other.field(d)) << option.key << " did not change";
      else EXPECT_EQ(other.field(o), other.field(d)) << option.key << " changed " << other.key;
  }
}

TEST(EstimatorOptions, ValuesOverrideDefaults) {
  const EstimatorOptions o = parseEstimatorOptions(
      "smoother: {window: 30, linear_solver: qr}\ngnss: {pseudorange_loss: {kind: huber, scale: 2}}\n", "test");
  EXPECT_EQ(o.smoother.window, Window::ofSeconds(30));
  EXPECT_EQ(o.smoother.linear_solver, LinearSolverKind::QR);
  EXPECT_EQ(o.gnss.pseudorange_loss.kind, LossKind::Huber);
  EXPECT_EQ(o.gnss.pseudorange_loss.scale, 2.0);
}

TEST(EstimatorOptions, BadInputNamesTheKeyAndReason) {
  auto message = [](const std::string& yaml) {
    try {
      parseEstimatorOptions(yaml, "cfg.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("process: {position_sigmaa: 1}"), "cfg.yaml: process.position_sigmaa: unknown key");
  EXPECT_EQ(message("process: {position_sigma: -1}"), "cfg.yaml: process.position_sigma: must be positive");
  EXPECT_EQ(message("process: {position_sigma: abc}"), "cfg.yaml: process.position_sigma: must be a number");
  EXPECT_EQ(message("smoother: {window: -3}"),
            "cfg.yaml: smoother.window: must be a number of seconds >= 0 or \"batch\"");
  EXPECT_EQ(message("smoother: {window: adaptive}"),
            "cfg.yaml: smoother.window: adaptive is read by the window policy (canyon-offline, canyon-server); here: "
            "seconds >= 0 or \"batch\"");
  EXPECT_EQ(message("gnss: {pseudorange_loss: {kind: tukey}}"),
            "cfg.yaml: gnss.pseudorange_loss.kind: must be none, huber, cauchy or mixture");
  EXPECT_EQ(message("gnss: {fix_loss: {kind: mixture}}"), "cfg.yaml: gnss.fix_loss.kind: must be none, huber or cauchy");
  EXPECT_EQ(message("gnss: {pseudorange_mixture: {core_min_share: 1.5}}"),
            "cfg.yaml: gnss.pseudorange_mixture.core_min_share: must be at most 1");
  EXPECT_EQ(message("smoother: {gnc_step: 1}"), "cfg.yaml: smoother.gnc_step: must be greater than 1");
  EXPECT_EQ(message("ekf_consistency: {false_alarm: 1}"),
            "cfg.yaml: ekf_consistency.false_alarm: must be a probability below 1");
  EXPECT_EQ(message("imu: {mechanisation: raw}"), "cfg.yaml: imu.mechanisation: must be ahrs or strapdown, not \"raw\"");
  EXPECT_EQ(message("imu: {lever_arm: [1, 2]}"), "cfg.yaml: imu.lever_arm: must be three numbers [x, y, z] in metres");
  EXPECT_EQ(message("imu: {lever_arm: [1, 2, x]}"), "cfg.yaml: imu.lever_arm: must be three numbers [x, y, z] in metres");
  EXPECT_EQ(message("imu: {lever_arm: [1, 2, 1e9]}"), "cfg.yaml: imu.lever_arm: each entry must be finite and within 100 m");
  EXPECT_NE(message("smoother: [1, 2"), "accepted");
}

}  // namespace
}  // namespace canyon

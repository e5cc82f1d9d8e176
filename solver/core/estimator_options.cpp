#include "solver/core/estimator_options.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "solver/window.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Reads the keys of one YAML map into fields; anything not listed is an error naming the key.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, const std::string& source)
      : node_(node), path_(std::move(path)), source_(source) {
    // An absent key (undefined) or an empty value (null) leaves every default in place.
    present_ = node_.IsDefined() && !node_.IsNull();
    if (present_ && !node_.IsMap()) fail(path_, "must be a map");
  }
  ~Section() noexcept(false) {
    if (!present_ || std::uncaught_exceptions() > 0) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!known_.count(key)) fail(path_ + key, "unknown key");
    }
  }
  void number(const std::string& key, double& out, double scale = 1.0, bool positive = false) {
    known_[key] = true;
    if (!has(key)) return;
    double v;
    try { v = lookup(key).as<double>(); } catch (const YAML::Exception&) { fail(path_ + key, "must be a number"); }
    if (!std::isfinite(v) && !(key == "window_s" && v > 0)) fail(path_ + key, "must be finite");
    if (positive && !(v > 0)) fail(path_ + key, "must be positive");
    out = v * scale;
  }
  void integer(const std::string& key, int& out) {
    known_[key] = true;
    if (!has(key)) return;
    try { out = lookup(key).as<int>(); } catch (const YAML::Exception&) { fail(path_ + key, "must be an integer"); }
    if (out < 1) fail(path_ + key, "must be at least 1");
  }
  void boolean(const std::string& key, bool& out) {
    known_[key] = true;
    if (!has(key)) return;
    try { out = lookup(key).as<bool>(); } catch (const YAML::Exception&) { fail(path_ + key, "must be true or false"); }
  }
  std::string text(const std::string& key) {
    known_[key] = true;
    if (!has(key)) return {};
    try { return lookup(key).as<std::string>(); } catch (const YAML::Exception&) { fail(path_ + key, "must be a string"); }
    return {};
  }
  YAML::Node child(const std::string& key) {
    known_[key] = true;
    return has(key) ? lookup(key) : YAML::Node(YAML::NodeType::Undefined);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw std::runtime_error(source_ + ": " + key + ": " + why);
  }
  const std::string& path() const { return path_; }

 private:
  bool has(const std::string& key) const { return present_ && lookup(key).IsDefined(); }
  // Const lookup: a non-const operator[] would insert the key.
  YAML::Node lookup(const std::string& key) const { return static_cast<const YAML::Node&>(node_)[key]; }

  YAML::Node node_;
  bool present_ = false;
  std::string path_;
  const std::string& source_;
  std::map<std::string, bool> known_;
};

// allow_mixture: the self-tuning mixture is for scalar factors (pseudoranges) only.
void readLoss(Section& parent, const std::string& key, RobustLoss& loss, const std::string& source,
              bool allow_mixture) {
  Section s(parent.child(key), parent.path() + key + ".", source);
  const std::string kind = s.text("kind");
  if (!kind.empty()) {
    const auto k = parseLossKind(kind);
    if (!k || (*k == LossKind::Mixture && !allow_mixture))
      s.fail(s.path() + "kind", allow_mixture ? "must be none, huber, cauchy or mixture" : "must be none, huber or cauchy");
    loss.kind = *k;
  }
  s.number("scale", loss.scale, 1.0, true);
}

// The keys of one IMU's noise (ins/imu_noise.h), each positive, in a datasheet's units.
void readImuNoise(Section& s, ins::ImuNoise& noise) {
  s.number("velocity_random_walk", noise.velocity_random_walk, 1.0, true);
  s.number("angle_random_walk", noise.angle_random_walk, 1.0, true);
  s.number("accel_bias_instability", noise.accel_bias_instability, 1.0, true);
  s.number("gyro_bias_instability", noise.gyro_bias_instability, 1.0, true);
  s.number("bias_correlation_s", noise.bias_correlation_s, 1.0, true);
}

void readMixture(Section& parent, MixtureModelOptions& m, const std::string& source) {
  Section s(parent.child("pseudorange_mixture"), parent.path() + "pseudorange_mixture.", source);
  s.integer("max_components", m.max_components);
  s.number("fit_window_s", m.fit_window_s, 1.0, true);
  s.integer("min_samples", m.min_samples);
  s.number("min_sigma", m.min_sigma, 1.0, true);
  s.number("core_min_share", m.core_min_share, 1.0, true);
  if (m.core_min_share > 1) s.fail(s.path() + "core_min_share", "must be at most 1");
  s.integer("em_iterations", m.em_iterations);
}

}  // namespace

const ins::ImuNoise& EstimatorOptions::imuNoiseFor(const std::string& vehicle) const {
  const auto it = vehicle_imu_noise.find(vehicle);
  return it == vehicle_imu_noise.end() ? imu_noise : it->second;
}

EstimatorOptions parseEstimatorOptions(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(source + ": not valid YAML: " + e.what());
  }
  EstimatorOptions o;
  if (root.IsNull()) return o;
  Section top(root, "", source);
  top.boolean("use_imu", o.use_imu);
  top.number("retention_s", o.retention_s, 1.0, true);
  {
    Section s(top.child("process"), "process.", source);
    s.number("position_sigma", o.process.position_sigma, 1.0, true);
    s.number("accel_bias_sigma", o.process.accel_bias_sigma, 1.0, true);
    s.number("ins_velocity_sigma", o.process.ins_velocity_sigma, 1.0, true);
    s.number("no_imu_velocity_sigma", o.process.no_imu_velocity_sigma, 1.0, true);
    s.number("clock_sigma", o.process.clock_sigma, 1.0, true);
    s.number("clock_drift_sigma", o.process.clock_drift_sigma, 1.0, true);
  }
  {
    Section s(top.child("initial"), "initial.", source);
    s.number("position_sigma", o.initial.position_sigma, 1.0, true);
    s.number("velocity_sigma", o.initial.velocity_sigma, 1.0, true);
    s.number("accel_bias_sigma", o.initial.accel_bias_sigma, 1.0, true);
    s.number("clock_sigma", o.initial.clock_sigma, 1.0, true);
    s.number("absent_clock_sigma", o.initial.absent_clock_sigma, 1.0, true);
    s.number("clock_drift_sigma", o.initial.clock_drift_sigma, 1.0, true);
  }
  {
    Section s(top.child("gnss"), "gnss.", source);
    s.number("s_uere", o.gnss.s_uere, 1.0, true);
    s.boolean("use_fix_covariance", o.gnss.use_fix_covariance);
    s.number("min_elevation_deg", o.gnss.min_elevation, kDeg);
    readLoss(s, "pseudorange_loss", o.gnss.pseudorange_loss, source, true);
    readLoss(s, "fix_loss", o.gnss.fix_loss, source, false);
    readMixture(s, o.gnss.pseudorange_mixture, source);
    Section w(s.child("weighting"), "gnss.weighting.", source);
    w.boolean("enabled", o.gnss.pseudorange.enabled);
    w.number("sigma0", o.gnss.pseudorange.sigma0, 1.0, true);
    w.number("T", o.gnss.pseudorange.threshold_T);
    w.number("F", o.gnss.pseudorange.F);
    w.number("A", o.gnss.pseudorange.A, 1.0, true);
    w.number("a", o.gnss.pseudorange.a, 1.0, true);
    w.number("min_elevation_deg", o.gnss.pseudorange.min_elevation, kDeg, true);
  }
  {
    Section s(top.child("ekf_consistency"), "ekf_consistency.", source);
    s.boolean("enabled", o.ekf_consistency.enabled);
    s.number("false_alarm", o.ekf_consistency.false_alarm, 1.0, true);
    if (o.ekf_consistency.false_alarm >= 1) s.fail("ekf_consistency.false_alarm", "must be a probability below 1");
    s.integer("max_exclusions", o.ekf_consistency.max_exclusions);
    s.integer("min_remaining", o.ekf_consistency.min_remaining);
  }
  {
    Section s(top.child("odometry"), "odometry.", source);
    s.boolean("enabled", o.odometry.enabled);
    s.number("max_age_s", o.odometry.max_age_s, 1.0, true);
    s.number("max_gap_s", o.odometry.max_gap_s, 1.0, true);
    s.number("min_speed", o.odometry.min_speed, 1.0, true);
    s.boolean("non_holonomic", o.odometry.non_holonomic);
    s.number("non_holonomic_sigma", o.odometry.non_holonomic_sigma, 1.0, true);
  }
  {
    Section s(top.child("imu"), "imu.", source);
    s.number("max_gap_s", o.imu.max_gap_s, 1.0, true);
    const std::string mechanisation = s.text("mechanisation");
    if (mechanisation == "strapdown") o.imu.mechanisation = ImuMechanisation::Strapdown;
    else if (mechanisation == "ahrs") o.imu.mechanisation = ImuMechanisation::Ahrs;
    else if (!mechanisation.empty()) s.fail("imu.mechanisation", "must be ahrs or strapdown, not \"" + mechanisation + "\"");
    const YAML::Node lever = s.child("lever_arm");
    if (lever.IsDefined() && !lever.IsNull()) {
      if (!lever.IsSequence() || lever.size() != 3) s.fail("imu.lever_arm", "must be three numbers [x, y, z] in metres");
      for (int i = 0; i < 3; ++i) {
        double v;
        try { v = lever[i].as<double>(); } catch (const YAML::Exception&) { s.fail("imu.lever_arm", "must be three numbers [x, y, z] in metres"); }
        if (!std::isfinite(v) || std::abs(v) > 100) s.fail("imu.lever_arm", "each entry must be finite and within 100 m");
        o.imu.lever_arm(i) = v;
      }
    }
    {
      Section noise(s.child("noise"), "imu.noise.", source);
      readImuNoise(noise, o.imu_noise);
    }
    {
      // The strapdown alignment's thresholds and first sigmas, each positive (alignment_options.h).
      Section a(s.child("alignment"), "imu.alignment.", source);
      StrapdownAlignmentOptions& al = o.alignment;
      a.number("standstill_s", al.standstill_s, 1.0, true);
      a.number("max_force_drift", al.max_force_drift, 1.0, true);
      a.number("heading_baseline_s", al.heading_baseline_s, 1.0, true);
      a.number("min_speed", al.min_speed, 1.0, true);
      a.number("min_distance", al.min_distance, 1.0, true);
      a.number("min_distance_sigmas", al.min_distance_sigmas, 1.0, true);
      a.number("level_sigma_rest", al.level_sigma_rest, 1.0, true);
      a.number("level_sigma_unknown", al.level_sigma_unknown, 1.0, true);
      a.number("gyro_bias_sigma_rest", al.gyro_bias_sigma_rest, 1.0, true);
      a.number("gyro_bias_sigma_unknown", al.gyro_bias_sigma_unknown, 1.0, true);
      a.number("min_heading_sigma", al.min_heading_sigma, 1.0, true);
    }
    // Per vehicle: the keys given override imu.noise for that vehicle id.
    const YAML::Node vehicles = s.child("vehicle_noise");
    if (vehicles.IsDefined() && !vehicles.IsNull()) {
      if (!vehicles.IsMap()) s.fail("imu.vehicle_noise", "must be a map of vehicle id to noise keys");
      for (const auto& kv : vehicles) {
        const std::string id = kv.first.as<std::string>();
        if (id.empty()) s.fail("imu.vehicle_noise", "a vehicle id must not be empty");
        ins::ImuNoise noise = o.imu_noise;
        Section v(kv.second, "imu.vehicle_noise." + id + ".", source);
        readImuNoise(v, noise);
        o.vehicle_imu_noise[id] = noise;
      }
    }
  }
  {
    Section s(top.child("smoother"), "smoother.", source);
    const std::string window = s.text("window");
    // An adaptive window and its adaptive_window bounds are the window policy's
    // (solver/estimation/window_config.h): loadEstimatorConfig reads them and hands the rest here.
    s.child("adaptive_window");
    if (window == "adaptive")
      s.fail("smoother.window",
             "adaptive is read by the window policy (canyon-offline, canyon-server); here: seconds >= 0 or \"batch\"");
    if (!window.empty()) {
      try {
        o.smoother.window = Window::parse(window);
      } catch (const std::invalid_argument&) {
        s.fail("smoother.window", "must be a number of seconds >= 0 or \"batch\"");
      }
    }
    const std::string backend = s.text("backend");
    if (backend == "reference") o.smoother.backend = SmootherBackend::Reference;
    else if (backend == "incremental") o.smoother.backend = SmootherBackend::Incremental;
    else if (!backend.empty()) s.fail("smoother.backend", "must be reference or incremental");
    s.integer("max_iterations", o.smoother.max_iterations);
    s.boolean("levenberg_marquardt", o.smoother.levenberg_marquardt);
    s.number("initial_lambda", o.smoother.initial_lambda, 1.0, true);
    s.number("step_tolerance", o.smoother.step_tolerance, 1.0, true);
    s.number("relinearize_threshold", o.smoother.relinearize_threshold, 1.0, true);
    s.integer("refactor_every", o.smoother.refactor_every);
    s.number("wildfire_threshold", o.smoother.wildfire_threshold);
    if (o.smoother.wildfire_threshold < 0) s.fail("smoother.wildfire_threshold", "must be >= 0 (0: full back-substitution)");
    s.number("reweight_tolerance", o.smoother.reweight_tolerance, 1.0, true);
    s.boolean("graduated_non_convexity", o.smoother.graduated_non_convexity);
    s.number("gnc_initial_widening", o.smoother.gnc_initial_widening, 1.0, true);
    if (o.smoother.gnc_initial_widening < 1) s.fail("smoother.gnc_initial_widening", "must be at least 1");
    s.number("gnc_step", o.smoother.gnc_step, 1.0, true);
    if (!(o.smoother.gnc_step > 1)) s.fail("smoother.gnc_step", "must be greater than 1");
    const std::string solver = s.text("linear_solver");
    if (solver == "qr") o.smoother.linear_solver = LinearSolverKind::QR;
    else if (solver == "cholesky" || solver.empty()) o.smoother.linear_solver = LinearSolverKind::Cholesky;
    else s.fail("smoother.linear_solver", "must be cholesky or qr");
  }
  return o;
}

EstimatorOptions loadEstimatorOptions(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  return parseEstimatorOptions(text.str(), path);
}

}  // namespace canyon

#include "solver/evaluation/recording.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "solver/geodesy.h"
#include "solver/ins/local_angles.h"
#include "solver/ins/so3.h"
#include "solver/ins/static_alignment.h"

namespace canyon {
namespace {

// Geodetic cells that disagree with x, y, z by more than this are a writer's mistake (swapped
// columns, degrees written as radians); a round trip through text moves them by nanometres.
constexpr double kGeodeticTolerance_m = 0.01;
// The same for the attitude: a quaternion written with 17 digits is unit to 1e-15; angles that
// disagree with it by more than 1e-6 rad are columns mixed up, not rounding.
constexpr double kUnitQuaternionTolerance = 1e-9;
constexpr double kAngleTolerance_rad = 1e-6;
constexpr double kDegreesPerRadian = 180.0 / M_PI;

bool finite(const Vec3& v) { return v.allFinite(); }

// Only a factor graph has a window; a filter's none is written as 0, which reads back as none.
std::optional<std::string> windowProblem(EstimatorKind estimator, const std::optional<Window>& window) {
  if (isFactorGraph(estimator) && !window) return fmt::format("{} has a window: window_s is missing", estimatorName(estimator));
  if (!isFactorGraph(estimator) && window)
    return fmt::format("{} is a filter: it has no window (window_s {})", estimatorName(estimator), window->label());
  return std::nullopt;
}

std::optional<std::string> varianceProblem(const std::optional<Vec3>& v, std::string_view name) {
  if (v && !(v->allFinite() && v->minCoeff() >= 0)) return fmt::format("{} must be finite and >= 0", name);
  return std::nullopt;
}

// The angles are the quaternion's in the frame at the position (text rounds them by far less).
std::optional<std::string> attitudeProblem(const RecordedAttitude& a, const Vec3& position) {
  const Eigen::Quaterniond& q = a.body_to_ecef;
  if (!q.coeffs().allFinite()) return "qw, qx, qy, qz must be finite";
  if (std::abs(q.norm() - 1) > kUnitQuaternionTolerance)
    return fmt::format("qw, qx, qy, qz are not a unit quaternion (norm {})", q.norm());
  if (a.roll_pitch_yaw) {
    if (!a.roll_pitch_yaw->allFinite()) return "roll_deg, pitch_deg, yaw_deg must be finite";
    const Mat3 from_angles =
        ins::localAttitude((*a.roll_pitch_yaw)[0], (*a.roll_pitch_yaw)[1], (*a.roll_pitch_yaw)[2]);
    const Mat3 from_q = enuToEcefRotation(position).transpose() * q.toRotationMatrix();
    const double apart = ins::logMap(ins::orthonormalize(from_angles.transpose() * from_q)).norm();
    if (apart > kAngleTolerance_rad)
      return fmt::format("roll_deg, pitch_deg, yaw_deg are {:.3g} deg away from the attitude qw, qx, qy, qz",
                         apart * 180 / M_PI);
  }
  if (!a.gyro_bias.allFinite()) return "bgx, bgy, bgz must be finite";
  if (auto v = varianceProblem(a.attitude_variance, "att_var_x, att_var_y, att_var_z")) return v;
  return varianceProblem(a.gyro_bias_variance, "bg_var_x, bg_var_y, bg_var_z");
}

}  // namespace

std::string_view estimateRowKindName(EstimateRowKind kind) {
  return kind == EstimateRowKind::RealTime ? "realtime" : "final";
}

std::optional<EstimateRowKind> parseEstimateRowKind(std::string_view name) {
  if (name == "realtime") return EstimateRowKind::RealTime;
  if (name == "final") return EstimateRowKind::Final;
  return std::nullopt;
}

const std::vector<std::string_view>& estimateColumns() {
  static const std::vector<std::string_view> kColumns = {
      "vehicle_id", "estimator", "kind", "time_ns", "x", "y", "z", "vx", "vy", "vz",
      "latitude_deg", "longitude_deg", "height_m", "clock_gps_m", "clock_glonass_m", "clock_galileo_m",
      "clock_beidou_m", "clock_drift_mps", "cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz", "cov_zz",
      "window_s", "qw", "qx", "qy", "qz", "roll_deg", "pitch_deg", "yaw_deg", "att_var_x", "att_var_y",
      "att_var_z", "bgx", "bgy", "bgz", "bg_var_x", "bg_var_y", "bg_var_z", "adaptive_window", "degraded_reasons"};
  return kColumns;
}

std::vector<std::optional<double>> attitudeCells(const RecordedEstimate& e) {
  std::vector<std::optional<double>> cells;
  auto put = [&](const std::optional<Vec3>& v, double scale) {
    for (int i = 0; i < 3; ++i) cells.push_back(v ? std::optional<double>((*v)[i] * scale) : std::nullopt);
  };
  if (!e.attitude) {
    cells.assign(16, std::nullopt);
    return cells;
  }
  const RecordedAttitude& a = *e.attitude;
  const Eigen::Quaterniond& q = a.body_to_ecef;
  for (double c : {q.w(), q.x(), q.y(), q.z()}) cells.push_back(c);
  put(a.roll_pitch_yaw ? *a.roll_pitch_yaw : rollPitchYawOf(a.body_to_ecef, e.position), kDegreesPerRadian);
  put(a.attitude_variance, 1.0);
  put(a.gyro_bias, 1.0);
  put(a.gyro_bias_variance, 1.0);
  return cells;
}

const std::vector<std::string_view>& residualColumns() {
  static const std::vector<std::string_view> kColumns = {
      "vehicle_id", "estimator", "time_ns", "system", "prn", "residual_m", "sigma_m", "weight"};
  return kColumns;
}

const std::vector<std::string_view>& statusColumns() {
  static const std::vector<std::string_view> kColumns = {
      "vehicle_id", "time_ns", "estimator", "window_s", "states", "factors", "received_imu",
      "received_gnss", "received_fix", "rejected", "latency_p50_us", "latency_p99_us", "memory_bytes",
      "processing_s"};
  return kColumns;
}

bool isOptionalColumn(std::string_view table_file, std::string_view column) {
  if (table_file == kStatusFile) return column == "processing_s";
  if (table_file != kEstimatesFile) return false;
  // The attitude columns (after window_s) came with the strapdown INS, adaptive_window and degraded_reasons after them.
  const auto& all = estimateColumns();
  const auto window = std::find(all.begin(), all.end(), "window_s");
  return std::find(window + 1, all.end(), column) != all.end();
}

Vec3 rollPitchYawOf(const Eigen::Quaterniond& body_to_ecef, const Vec3& position) {
  const ins::LocalAngles a = ins::localAnglesAt(body_to_ecef.toRotationMatrix(), position);
  return Vec3(a.roll, a.pitch, a.heading);
}

double windowToFile(const std::optional<Window>& window) {
  if (!window) return 0.0;
  return window->isBatch() ? -1.0 : window->seconds();
}

std::optional<std::string> problemWith(const RecordedEstimate& e) {
  if (e.vehicle_id.empty()) return "vehicle_id is empty";
  if (e.time < 0) return fmt::format("time_ns {} is negative", e.time);
  if (!finite(e.position)) return "x, y, z must be finite";
  if (e.velocity && !finite(*e.velocity)) return "vx, vy, vz must be finite";
  for (int s = 0; s < kNumSystems; ++s)
    if (e.clock[s] && !std::isfinite(*e.clock[s]))
      return fmt::format("the {} clock must be finite", systemName(kAllSystems[s]));
  if (e.clock_drift && !std::isfinite(*e.clock_drift)) return "clock_drift_mps must be finite";
  if (e.position_covariance) {
    const Mat3& c = *e.position_covariance;
    if (!c.allFinite()) return "the position covariance must be finite";
    if (c(0, 0) < 0 || c(1, 1) < 0 || c(2, 2) < 0) return "the position covariance has a negative variance";
  }
  if (e.attitude)
    if (auto a = attitudeProblem(*e.attitude, e.position)) return a;
  if (auto w = windowProblem(e.estimator, e.window)) return w;
  if (e.kind == EstimateRowKind::Final && e.degraded_reasons)
    return "degraded_reasons belongs to realtime rows (a final state has none)";
  if (e.kind == EstimateRowKind::Final && !isFactorGraph(e.estimator))
    return fmt::format("kind final belongs to a factor graph estimator, not {}", estimatorName(e.estimator));
  if (e.geodetic) {
    const Geodetic& g = *e.geodetic;
    if (!std::isfinite(g.latitude) || !std::isfinite(g.longitude) || !std::isfinite(g.height))
      return "latitude_deg, longitude_deg, height_m must be finite";
    const double apart = (geodeticToEcef(g) - e.position).norm();
    if (apart > kGeodeticTolerance_m)
      return fmt::format("latitude_deg, longitude_deg, height_m are {:.3f} m away from x, y, z", apart);
  }
  return std::nullopt;
}

std::optional<std::string> problemWith(const RecordedResidual& r) {
  if (r.vehicle_id.empty()) return "vehicle_id is empty";
  if (r.time < 0) return fmt::format("time_ns {} is negative", r.time);
  if (r.system) {
    if (couplingOf(r.estimator) != Coupling::Tight)
      return fmt::format("{} is loosely coupled: its residuals are axes (system L)", estimatorName(r.estimator));
    if (r.prn < 1 || r.prn > 255) return fmt::format("prn {} is not in 1..255", r.prn);
  } else {
    if (couplingOf(r.estimator) != Coupling::Loose)
      return fmt::format("{} is tightly coupled: system L (an axis) belongs to LC estimators",
                         estimatorName(r.estimator));
    if (r.prn < 0 || r.prn > 2) return fmt::format("axis {} is not 0, 1 or 2 (x, y, z)", r.prn);
  }
  if (!std::isfinite(r.residual)) return "residual_m must be finite";
  if (r.sigma && !(std::isfinite(*r.sigma) && *r.sigma > 0)) return "sigma_m must be finite and > 0";
  if (r.weight && !(std::isfinite(*r.weight) && *r.weight >= 0)) return "weight must be finite and >= 0";
  return std::nullopt;
}

std::optional<std::string> problemWith(const RecordedStatus& s) {
  if (s.vehicle_id.empty()) return "vehicle_id is empty";
  if (s.time < 0) return fmt::format("time_ns {} is negative", s.time);
  if (auto w = windowProblem(s.estimator, s.window)) return w;
  for (const auto* v : {&s.latency_p50_us, &s.latency_p99_us, &s.processing_s})
    if (*v && !(std::isfinite(**v) && **v >= 0)) return "latencies and processing_s must be finite and >= 0";
  return std::nullopt;
}

}  // namespace canyon

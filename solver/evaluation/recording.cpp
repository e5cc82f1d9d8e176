#include "solver/evaluation/recording.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/geodesy.h"

namespace canyon {
namespace {

// Geodetic cells that disagree with x, y, z by more than this are a writer's mistake (swapped
// columns, degrees written as radians); a round trip through text moves them by nanometres.
constexpr double kGeodeticTolerance_m = 0.01;

bool finite(const Vec3& v) { return v.allFinite(); }

// Only a factor graph has a window; a filter's none is written as 0, which reads back as none.
std::optional<std::string> windowProblem(EstimatorKind estimator, const std::optional<Window>& window) {
  if (isFactorGraph(estimator) && !window) return fmt::format("{} has a window: window_s is missing", estimatorName(estimator));
  if (!isFactorGraph(estimator) && window)
    return fmt::format("{} is a filter: it has no window (window_s {})", estimatorName(estimator), window->label());
  return std::nullopt;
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
      "window_s"};
  return kColumns;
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
  return table_file == kStatusFile && column == "processing_s";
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
  if (auto w = windowProblem(e.estimator, e.window)) return w;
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

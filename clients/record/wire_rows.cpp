#include "clients/record/wire_rows.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/system_code.h"
#include "idl/conversions/window.h"

namespace canyon {
namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;

EstimatorKind estimatorKind(std::uint8_t code, const char* topic) {
  const auto e = wire::estimatorFromCode(code);
  if (!e) throw std::invalid_argument(fmt::format("{}: unknown estimator code {}", topic, code));
  const auto kind = parseEstimatorKind(wire::estimatorName(*e));
  if (!kind) throw std::invalid_argument(fmt::format("{}: estimator {} has no recording name", topic, code));
  return *kind;
}

// An EKF has no window, whatever the fields hold.
std::optional<Window> windowOf(EstimatorKind estimator, bool batch, double window_s, const char* topic) {
  if (!isFactorGraph(estimator)) return std::nullopt;
  const auto window = wire::windowFromWire(batch, window_s);
  if (!window) throw std::invalid_argument(fmt::format("{}: window_s {} is not >= 0 or batch", topic, window_s));
  return window;
}

std::string vehicleOf(const char (&id)[33], const char* topic) {
  std::string v(boundedView(id));
  if (v.empty()) throw std::invalid_argument(fmt::format("{}: empty vehicle_id", topic));
  return v;
}

void setClocks(RecordedEstimate& row, std::uint8_t mask, const double (&clock)[canyon_v1_NUM_SYSTEMS]) {
  for (int s = 0; s < kNumSystems; ++s)
    if (mask & (1u << s)) row.clock[s] = clock[s];
}

// -1 on the wire: not computed.
std::optional<Vec3> variancesOf(const double (&v)[3]) {
  if (v[0] < 0 || v[1] < 0 || v[2] < 0) return std::nullopt;
  return Vec3(v[0], v[1], v[2]);
}

// Estimate and WindowState carry the attitude alike.
template <class Wire>
std::optional<RecordedAttitude> recordedAttitude(const Wire& s) {
  if (!s.has_attitude) return std::nullopt;
  RecordedAttitude a;
  a.body_to_ecef = Eigen::Quaterniond(s.attitude_wxyz[0], s.attitude_wxyz[1], s.attitude_wxyz[2], s.attitude_wxyz[3]);
  a.roll_pitch_yaw = Vec3(s.roll_pitch_yaw_rad[0], s.roll_pitch_yaw_rad[1], s.roll_pitch_yaw_rad[2]);
  a.attitude_variance = variancesOf(s.attitude_variance);
  a.gyro_bias = Vec3(s.gyro_bias[0], s.gyro_bias[1], s.gyro_bias[2]);
  a.gyro_bias_variance = variancesOf(s.gyro_bias_variance);
  return a;
}

template <typename T>
T checked(T row) {
  if (auto why = problemWith(row)) throw std::invalid_argument(*why);
  return row;
}

}  // namespace

RecordedEstimate estimateRow(const canyon_v1_Estimate& s) {
  RecordedEstimate row;
  row.vehicle_id = vehicleOf(s.vehicle_id, "Estimate");
  row.estimator = estimatorKind(s.estimator, "Estimate");
  row.kind = EstimateRowKind::RealTime;
  row.time = s.time_ns;
  row.position = Vec3(s.position[0], s.position[1], s.position[2]);
  row.velocity = Vec3(s.velocity[0], s.velocity[1], s.velocity[2]);
  row.geodetic = Geodetic{s.latitude_deg * kRadiansPerDegree, s.longitude_deg * kRadiansPerDegree, s.height_m};
  setClocks(row, s.clock_mask, s.clock_bias_m);
  if (s.has_clock_drift) row.clock_drift = s.clock_drift_mps;
  Mat3 cov;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) cov(i, j) = s.position_covariance[3 * i + j];
  if (cov.allFinite()) row.position_covariance = cov;  // NaN on the wire: not computed
  row.window = windowOf(row.estimator, s.batch, s.window_s, "Estimate");
  row.adaptive_window = row.window && s.adaptive_window;
  row.attitude = recordedAttitude(s);
  row.degraded_reasons = s.degraded_reasons;
  return checked(std::move(row));
}

RecordedEstimate finalStateRow(const canyon_v1_FinalState& s, const std::optional<Window>& last_published) {
  RecordedEstimate row;
  row.vehicle_id = vehicleOf(s.vehicle_id, "FinalState");
  row.estimator = estimatorKind(s.estimator, "FinalState");
  row.kind = EstimateRowKind::Final;
  row.time = s.time_ns;
  const canyon_v1_WindowState& w = s.state;
  row.position = Vec3(w.position[0], w.position[1], w.position[2]);
  row.velocity = Vec3(w.velocity[0], w.velocity[1], w.velocity[2]);
  setClocks(row, w.clock_mask, w.clock_bias_m);
  if (w.clock_mask != 0) row.clock_drift = w.clock_drift_mps;
  row.window = last_published.value_or(Window::ofSeconds(0));
  row.attitude = recordedAttitude(w);
  return checked(std::move(row));
}

bool needsFrame(const canyon_v1_Residuals& s) {
  const auto e = wire::estimatorFromCode(s.estimator);
  return s.has_position_residual && e && (*e == wire::Estimator::EkfLc || *e == wire::Estimator::FgoLc);
}

std::vector<RecordedResidual> residualRows(const canyon_v1_Residuals& s, const Geodetic& frame) {
  const std::string vehicle = vehicleOf(s.vehicle_id, "Residuals");
  const EstimatorKind estimator = estimatorKind(s.estimator, "Residuals");
  std::vector<RecordedResidual> rows;
  if (couplingOf(estimator) == Coupling::Tight) {
    for (std::uint32_t i = 0; i < s.satellites._length; ++i) {
      const canyon_v1_SatelliteResidual& r = s.satellites._buffer[i];
      const auto system = wire::systemFromCode(r.system);
      if (!system) throw std::invalid_argument(fmt::format("Residuals: satellite {}: unknown system code {}", i, r.system));
      RecordedResidual row{vehicle, estimator, s.time_ns, *system, r.prn, r.residual_m, std::nullopt, std::nullopt};
      if (r.sigma_m > 0) row.sigma = r.sigma_m;
      rows.push_back(checked(std::move(row)));
    }
  } else if (s.has_position_residual) {
    const Vec3 enu(s.position_residual_enu[0], s.position_residual_enu[1], s.position_residual_enu[2]);
    const Vec3 ecef = enuToEcefRotation(frame.latitude, frame.longitude) * enu;
    for (int axis = 0; axis < 3; ++axis)
      rows.push_back(checked(RecordedResidual{vehicle, estimator, s.time_ns, std::nullopt, axis, ecef[axis],
                                              std::nullopt, std::nullopt}));
  }
  return rows;
}

std::vector<RecordedStatus> statusRows(const canyon_v1_Status& s) {
  const std::string vehicle = vehicleOf(s.vehicle_id, "Status");
  std::vector<RecordedStatus> rows;
  for (std::uint32_t i = 0; i < s.estimators._length; ++i) {
    const canyon_v1_EstimatorStatus& e = s.estimators._buffer[i];
    RecordedStatus row;
    row.vehicle_id = vehicle;
    row.time = s.time_ns;
    row.estimator = estimatorKind(e.estimator, "Status");
    row.window = windowOf(row.estimator, e.batch, e.window_s, "Status");
    row.states = e.states;
    row.factors = e.factors;
    row.received_imu = s.imu.received;
    row.received_gnss = s.pseudorange_epoch.received;
    row.received_fix = s.position_fix.received;
    row.rejected = s.imu.rejected + s.pseudorange_epoch.rejected + s.position_fix.rejected + s.odometry.rejected;
    row.latency_p50_us = e.latency_p50_us;
    row.latency_p99_us = e.latency_p99_us;
    row.memory_bytes = s.memory_bytes;
    rows.push_back(checked(std::move(row)));
  }
  return rows;
}

}  // namespace canyon

#include "server/wire_outputs.h"

#include <algorithm>
#include <cmath>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/system_code.h"
#include "idl/conversions/window.h"
#include "server/estimator_codes.h"
#include "solver/estimation/attitude_estimate.h"
#include "solver/estimation/degraded.h"
#include "solver/geodesy.h"

namespace canyon {
namespace {

static_assert(canyon_v1_DEGRADED_FEW_SATELLITES == degraded::kFewSatellites);
static_assert(canyon_v1_DEGRADED_GNSS_GAP == degraded::kGnssGap);
static_assert(canyon_v1_DEGRADED_MEASUREMENTS_REJECTED == degraded::kMeasurementsRejected);
static_assert(canyon_v1_DEGRADED_IMU_STUCK == degraded::kImuStuck);
static_assert(canyon_v1_DEGRADED_CLOCK_JUMP == degraded::kClockJump);
static_assert(canyon_v1_DEGRADED_SOLVE_PROBLEM == degraded::kSolveProblem);

constexpr double kNotComputed = -1.0;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void put3(double (&dst)[3], const Eigen::Ref<const Vec3>& v) {
  for (int i = 0; i < 3; ++i) dst[i] = v[i];
}

double varianceOrUnknown(double v) { return std::isfinite(v) && v >= 0 ? v : kNotComputed; }

bool tight(EstimatorKind kind) { return couplingOf(kind) == Coupling::Tight; }

void putWindow(const OutputContext& c, double& window_s, bool& batch) {
  const wire::WireWindow w = wire::windowToWire(c.window);
  batch = w.batch;
  window_s = w.window_s;
}

// Estimate and WindowState name the attitude fields alike; without an attitude state they stay
// zero with has_attitude false.
template <class Wire>
void putAttitude(const OutputContext& c, const StateEstimate& e, Wire& out) {
  const std::optional<AttitudeEstimate> a = attitudeOf(e, couplingOf(c.kind));
  if (!a) return;
  out.has_attitude = true;
  const Eigen::Quaterniond& q = a->body_to_ecef;
  out.attitude_wxyz[0] = q.w();
  out.attitude_wxyz[1] = q.x();
  out.attitude_wxyz[2] = q.y();
  out.attitude_wxyz[3] = q.z();
  out.roll_pitch_yaw_rad[0] = a->local.roll;
  out.roll_pitch_yaw_rad[1] = a->local.pitch;
  out.roll_pitch_yaw_rad[2] = a->local.heading;
  put3(out.attitude_variance, a->attitude_variance);
  put3(out.gyro_bias, a->gyro_bias);
  put3(out.gyro_bias_variance, a->gyro_bias_variance);
}

canyon_v1_WindowState windowState(const OutputContext& c, const StateEstimate& e) {
  using L = StateLayout;
  canyon_v1_WindowState w{};
  w.time_ns = e.time;
  put3(w.position, e.state.segment<3>(L::kPosition));
  put3(w.velocity, e.state.segment<3>(L::kVelocity));
  put3(w.accel_bias, e.state.segment<3>(L::kAccelBias));
  for (int i = 0; i < 3; ++i) {
    w.position_variance[i] = varianceOrUnknown(e.position_covariance(i, i));
    w.velocity_variance[i] = kNotComputed;
  }
  for (int s = 0; s < kNumSystems; ++s) w.clock_variance[s] = kNotComputed;
  if (tight(c.kind) && e.state.size() >= L::kTightDim) {
    w.clock_mask = c.clock_mask;
    for (int s = 0; s < kNumSystems; ++s) w.clock_bias_m[s] = e.state(L::kClock + s);
    w.clock_drift_mps = e.state(L::kClockDrift);
  }
  putAttitude(c, e, w);
  return w;
}

}  // namespace

void putAdaptiveWindow(const std::optional<AdaptiveWindowOptions>& adaptive, bool& flag, double& min_s, double& max_s) {
  flag = adaptive.has_value();
  min_s = adaptive ? adaptive->min_s : 0;
  max_s = adaptive ? adaptive->max_s : 0;
}

OwnedSample<canyon_v1_Estimate> makeEstimate(const OutputContext& c, const StateEstimate& e, std::uint64_t seq,
                                             std::uint32_t degraded_reasons) {
  using L = StateLayout;
  OwnedSample<canyon_v1_Estimate> out;
  copyTruncated(out->vehicle_id, c.vehicle_id);
  out->estimator = wireEstimatorCode(c.kind);
  out->time_ns = e.time;
  out->seq = seq;
  out->kind = isFactorGraph(c.kind) ? canyon_v1_KIND_NEWEST_SMOOTHED : canyon_v1_KIND_FILTERED;
  putWindow(c, out->window_s, out->batch);
  out->adaptive_window = c.adaptive_window;
  const Vec3 position = e.state.segment<3>(L::kPosition);
  put3(out->position, position);
  put3(out->velocity, e.state.segment<3>(L::kVelocity));
  const Geodetic g = ecefToGeodetic(position);
  out->latitude_deg = g.latitude * kRadToDeg;
  out->longitude_deg = g.longitude * kRadToDeg;
  out->height_m = g.height;
  put3(out->accel_bias, e.state.segment<3>(L::kAccelBias));
  if (tight(c.kind) && e.state.size() >= L::kTightDim) {
    out->clock_mask = c.clock_mask;
    for (int s = 0; s < kNumSystems; ++s) out->clock_bias_m[s] = e.state(L::kClock + s);
    out->has_clock_drift = true;
    out->clock_drift_mps = e.state(L::kClockDrift);
  }
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      const double v = e.position_covariance(r, col);
      out->position_covariance[3 * r + col] = std::isfinite(v) ? v : (r == col ? kNotComputed : 0.0);
    }
  putAttitude(c, e, *out);
  out->degraded = degraded_reasons != 0;
  out->degraded_reasons = degraded_reasons;
  return out;
}

OwnedSample<canyon_v1_SmoothedWindow> makeSmoothedWindow(const OutputContext& c,
                                                         const std::vector<StateEstimate>& window,
                                                         std::uint64_t seq) {
  OwnedSample<canyon_v1_SmoothedWindow> out;
  copyTruncated(out->vehicle_id, c.vehicle_id);
  out->estimator = wireEstimatorCode(c.kind);
  out->time_ns = window.empty() ? 0 : window.back().time;
  out->seq = seq;
  putWindow(c, out->window_s, out->batch);
  out->total_states = static_cast<std::uint32_t>(window.size());
  const std::size_t n = std::min<std::size_t>(window.size(), canyon_v1_MAX_WINDOW_STATES);
  allocateSequence(out->states, static_cast<std::uint32_t>(n));
  const std::size_t first = window.size() - n;  // the newest ones when truncated
  for (std::size_t i = 0; i < n; ++i) out->states._buffer[i] = windowState(c, window[first + i]);
  return out;
}

OwnedSample<canyon_v1_FinalState> makeFinalState(const OutputContext& c, const StateEstimate& departed,
                                                 std::uint64_t seq) {
  OwnedSample<canyon_v1_FinalState> out;
  copyTruncated(out->vehicle_id, c.vehicle_id);
  out->estimator = wireEstimatorCode(c.kind);
  out->time_ns = departed.time;
  out->seq = seq;
  out->state = windowState(c, departed);
  return out;
}

OwnedSample<canyon_v1_Residuals> makeResiduals(const OutputContext& c, GpsNanos time, const EpochResiduals& r,
                                               const StateEstimate& at, std::uint64_t seq) {
  OwnedSample<canyon_v1_Residuals> out;
  copyTruncated(out->vehicle_id, c.vehicle_id);
  out->estimator = wireEstimatorCode(c.kind);
  out->time_ns = time;
  out->seq = seq;
  const std::size_t n = std::min<std::size_t>(r.satellites.size(), canyon_v1_MAX_SATELLITES);
  allocateSequence(out->satellites, static_cast<std::uint32_t>(n));
  for (std::size_t i = 0; i < n; ++i) {
    canyon_v1_SatelliteResidual& s = out->satellites._buffer[i];
    s.system = wire::systemCode(r.satellites[i].system);
    s.prn = static_cast<std::uint8_t>(std::clamp(r.satellites[i].prn, 0, 255));
    s.residual_m = r.satellites[i].residual;
    s.sigma_m = r.satellites[i].sigma;
  }
  if (!tight(c.kind)) {
    // The fix residual and its sigma in the local ENU frame at the estimate.
    const Mat3 r_gl = enuToEcefRotation(Vec3(at.state.segment<3>(StateLayout::kPosition)));
    const Vec3 enu = r_gl.transpose() * r.fix;
    const Mat3 cov_enu = r_gl.transpose() * r.fix_covariance * r_gl;
    out->has_position_residual = true;
    for (int i = 0; i < 3; ++i) {
      out->position_residual_enu[i] = enu[i];
      out->position_sigma_enu[i] = std::sqrt(std::max(cov_enu(i, i), 0.0));
    }
    out->lc_norm_m = r.lc_norm;
  } else {
    out->tc_mean_m = r.tc_mean;
  }
  return out;
}

OwnedSample<canyon_v1_EpochAck> makeEpochAck(std::string_view vehicle_id, GnssSource source, std::uint64_t epoch_seq,
                                             GpsNanos time, bool used, std::uint64_t seq) {
  OwnedSample<canyon_v1_EpochAck> out;
  copyTruncated(out->vehicle_id, vehicle_id);
  out->time_ns = time;
  out->seq = seq;
  out->source = source == GnssSource::Pseudoranges ? canyon_v1_SOURCE_PSEUDORANGE_EPOCH : canyon_v1_SOURCE_POSITION_FIX;
  out->epoch_seq = epoch_seq;
  out->used = used;
  return out;
}

}  // namespace canyon

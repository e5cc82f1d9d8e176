#include "solver/evaluation/recorded_runs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "solver/core/state_layout.h"
#include "solver/estimation/attitude_estimate.h"
#include "solver/ins/so3.h"

namespace canyon {
namespace {

// Nearest-rank percentile of unsorted values (q in (0, 1]).
double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

// Systems that appear in an estimator's residuals: only their clocks mean anything.
std::array<bool, kNumSystems> systemsUsed(const EstimatorRun& run) {
  std::array<bool, kNumSystems> used{};
  for (const EpochResiduals& r : run.residuals)
    for (const SatelliteResidual& s : r.satellites) used[index(s.system)] = true;
  return used;
}

std::optional<Vec3> knownVariances(const Vec3& v) {
  if (v.minCoeff() < 0) return std::nullopt;  // -1: not computed
  return v;
}

std::optional<RecordedAttitude> recordedAttitude(const StateEstimate& s, Coupling coupling) {
  const std::optional<AttitudeEstimate> a = attitudeOf(s, coupling);
  if (!a) return std::nullopt;
  RecordedAttitude r;
  r.body_to_ecef = a->body_to_ecef;
  r.roll_pitch_yaw = Vec3(a->local.roll, a->local.pitch, a->local.heading);
  r.attitude_variance = knownVariances(a->attitude_variance);
  r.gyro_bias = a->gyro_bias;
  r.gyro_bias_variance = knownVariances(a->gyro_bias_variance);
  return r;
}

// A recorded attitude back into the strapdown state's blocks (the state already holds the rest).
void putAttitude(const RecordedAttitude& a, Coupling coupling, StateEstimate& s) {
  const int dim = StateLayout::dimension(coupling);
  s.state.conservativeResize(StateLayout::strapdownDimension(coupling));
  s.state.tail(s.state.size() - dim).setZero();
  s.state.segment<3>(StateLayout::attitudeIndex(coupling)) = ins::logMap(a.body_to_ecef.normalized().toRotationMatrix());
  s.state.segment<3>(StateLayout::gyroBiasIndex(coupling)) = a.gyro_bias;
  if (a.attitude_variance) s.attitude_covariance = a.attitude_variance->asDiagonal();
  if (a.gyro_bias_variance) s.gyro_bias_covariance = a.gyro_bias_variance->asDiagonal();
}

RecordedEstimate estimateRow(const StateEstimate& s, const EstimatorRun& run, EstimateRowKind kind,
                             const std::array<bool, kNumSystems>& systems, const std::string& vehicle) {
  RecordedEstimate e;
  e.vehicle_id = vehicle;
  e.estimator = run.kind;
  e.kind = kind;
  e.time = s.time;
  e.position = s.state.segment<3>(StateLayout::kPosition);
  e.velocity = s.state.segment<3>(StateLayout::kVelocity);
  if (couplingOf(run.kind) == Coupling::Tight && s.state.size() >= StateLayout::kTightDim) {
    for (int i = 0; i < kNumSystems; ++i)
      if (systems[i]) e.clock[i] = s.state[StateLayout::clockIndex(kAllSystems[i])];
    e.clock_drift = s.state[StateLayout::kClockDrift];
  }
  if (s.position_covariance.allFinite()) e.position_covariance = s.position_covariance;
  e.window = run.window;
  e.attitude = recordedAttitude(s, couplingOf(run.kind));
  return e;
}

void addResidualRows(const EstimatorRun& run, const std::string& vehicle, Recording& out) {
  const std::size_t n = std::min(run.residuals.size(), run.realtime.size());
  for (std::size_t i = 0; i < n; ++i) {
    const EpochResiduals& epoch = run.residuals[i];
    const GpsNanos time = run.realtime[i].time;
    if (couplingOf(run.kind) == Coupling::Tight) {
      for (const SatelliteResidual& s : epoch.satellites)
        out.residuals.push_back({vehicle, run.kind, time, s.system, s.prn, s.residual, s.sigma, s.weight});
    } else {
      for (int axis = 0; axis < 3; ++axis)
        out.residuals.push_back({vehicle, run.kind, time, std::nullopt, axis, epoch.fix[axis], std::nullopt,
                                 std::nullopt});
    }
  }
}

}  // namespace

Recording recordingOf(const OfflineRun& run, const std::vector<LogRecord>& inputs, const RunRecordingOptions& options) {
  std::uint64_t imu = 0, gnss = 0, fixes = 0;
  for (const LogRecord& r : inputs) {
    if (std::holds_alternative<ImuSample>(r)) ++imu;
    if (std::holds_alternative<PseudorangeEpoch>(r)) ++gnss;
    if (std::holds_alternative<PositionFix>(r)) ++fixes;
  }
  Recording out;
  for (const EstimatorRun& r : run.runs) {
    const auto systems = systemsUsed(r);
    for (std::size_t i = 0; i < r.realtime.size(); ++i) {
      out.estimates.push_back(estimateRow(r.realtime[i], r, EstimateRowKind::RealTime, systems, options.vehicle_id));
      // The window that epoch's update used, as the server's Estimate says it.
      if (i < r.windows.size()) out.estimates.back().window = r.windows[i];
      if (i < r.adaptive_windows.size()) out.estimates.back().adaptive_window = r.adaptive_windows[i];
      if (i < r.degraded.size()) out.estimates.back().degraded_reasons = r.degraded[i];
    }
    if (isFactorGraph(r.kind))
      for (const StateEstimate& s : r.smoothed)
        out.estimates.push_back(estimateRow(s, r, EstimateRowKind::Final, systems, options.vehicle_id));
    addResidualRows(r, options.vehicle_id, out);

    RecordedStatus status;
    status.vehicle_id = options.vehicle_id;
    status.time = r.realtime.empty() ? 0 : r.realtime.back().time;
    status.estimator = r.kind;
    status.window = r.window;
    status.received_imu = imu;
    status.received_gnss = gnss;
    status.received_fix = fixes;
    status.rejected = r.refused.size();
    const auto latencies = options.epoch_seconds.find(r.kind);
    if (latencies != options.epoch_seconds.end() && !latencies->second.empty()) {
      status.latency_p50_us = percentile(latencies->second, 0.50) * 1e6;
      status.latency_p99_us = percentile(latencies->second, 0.99) * 1e6;
    }
    status.processing_s = r.seconds;
    out.status.push_back(status);
  }
  return out;
}

std::vector<std::string> vehiclesIn(const Recording& recording) {
  std::vector<std::string> ids;
  for (const RecordedEstimate& e : recording.estimates)
    if (std::find(ids.begin(), ids.end(), e.vehicle_id) == ids.end()) ids.push_back(e.vehicle_id);
  return ids;
}

std::vector<EstimatorRun> runsOf(const Recording& recording, const std::string& vehicle_id) {
  std::vector<EstimatorRun> runs;
  for (EstimatorKind kind : kAllEstimators) {
    EstimatorRun run;
    run.kind = kind;
    run.seconds = std::numeric_limits<double>::quiet_NaN();
    const int dim = StateLayout::dimension(couplingOf(kind));
    std::map<GpsNanos, std::size_t> final_at;  // where each state's final row went in run.smoothed
    for (const RecordedEstimate& e : recording.estimates) {
      if (e.vehicle_id != vehicle_id || e.estimator != kind) continue;
      StateEstimate s;
      s.key = e.kind == EstimateRowKind::RealTime ? static_cast<StateKey>(run.realtime.size())
                                                  : static_cast<StateKey>(run.smoothed.size());
      s.time = e.time;
      s.state = VecX::Zero(dim);
      s.state.segment<3>(StateLayout::kPosition) = e.position;
      if (e.velocity) s.state.segment<3>(StateLayout::kVelocity) = *e.velocity;
      if (couplingOf(kind) == Coupling::Tight) {
        for (int i = 0; i < kNumSystems; ++i)
          if (e.clock[i]) s.state[StateLayout::clockIndex(kAllSystems[i])] = *e.clock[i];
        if (e.clock_drift) s.state[StateLayout::kClockDrift] = *e.clock_drift;
      }
      if (e.position_covariance) s.position_covariance = *e.position_covariance;
      if (e.attitude) putAttitude(*e.attitude, couplingOf(kind), s);
      if (e.kind == EstimateRowKind::RealTime) {
        run.realtime.push_back(std::move(s));
        if (e.degraded_reasons) run.degraded.push_back(*e.degraded_reasons);
        run.window = e.window;
        if (e.window) run.windows.push_back(*e.window);
        if (e.window) run.adaptive_windows.push_back(e.adaptive_window);
      } else if (const auto again = final_at.find(e.time); again != final_at.end()) {
        run.smoothed[again->second] = std::move(s);  // restored by a window that grew back: the last is final
      } else {
        final_at[e.time] = run.smoothed.size();
        run.smoothed.push_back(std::move(s));
      }
    }
    if (run.realtime.empty()) continue;
    if (!isFactorGraph(kind)) run.smoothed = run.realtime;
    run.epochs = static_cast<int>(run.realtime.size());

    // Residual rows of one epoch are contiguous in time order of appearance.
    GpsNanos current = -1;
    for (const RecordedResidual& r : recording.residuals) {
      if (r.vehicle_id != vehicle_id || r.estimator != kind) continue;
      if (run.residuals.empty() || r.time != current) {
        run.residuals.emplace_back();
        current = r.time;
      }
      EpochResiduals& epoch = run.residuals.back();
      if (r.system) {
        epoch.satellites.push_back({*r.system, r.prn, r.residual, r.sigma.value_or(0), r.weight.value_or(1)});
      } else {
        epoch.fix[r.prn] = r.residual;
      }
    }
    for (EpochResiduals& epoch : run.residuals) {
      epoch.lc_norm = epoch.fix.norm();
      double sum = 0;
      for (const SatelliteResidual& s : epoch.satellites) sum += s.residual;
      epoch.tc_mean = epoch.satellites.empty() ? 0 : sum / static_cast<double>(epoch.satellites.size());
    }
    for (const RecordedStatus& s : recording.status)
      if (s.vehicle_id == vehicle_id && s.estimator == kind && s.processing_s) run.seconds = *s.processing_s;
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace canyon

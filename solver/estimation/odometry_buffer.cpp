#include "solver/estimation/odometry_buffer.h"

#include <algorithm>
#include <cmath>

namespace canyon {

std::optional<std::string> odometryProblem(const OdometrySample& s) {
  if (!std::isfinite(s.speed)) return "odometry speed is not finite";
  if (!std::isfinite(s.yaw_rate)) return "odometry yaw rate is not finite";
  if (!(s.speed_variance > 0) || !std::isfinite(s.speed_variance))
    return "odometry speed variance must be finite and > 0";
  if (!(s.yaw_rate_variance > 0) || !std::isfinite(s.yaw_rate_variance))
    return "odometry yaw-rate variance must be finite and > 0";
  if (s.body_velocity && !s.body_velocity->allFinite()) return "odometry body velocity is not finite";
  return std::nullopt;
}

std::optional<Refusal> OdometryBuffer::add(const OdometrySample& s) {
  if (std::optional<std::string> problem = odometryProblem(s)) return Refusal{RefusalCode::InvalidValue, *problem};
  if (!samples_.empty() && s.time <= samples_.back().time)
    return Refusal{RefusalCode::OutOfOrder, "odometry sample time is not after the previous sample"};
  samples_.push_back(s);
  return std::nullopt;
}

std::optional<OdometrySample> OdometryBuffer::at(GpsNanos t, GpsNanos max_age) const {
  auto after = std::upper_bound(samples_.begin(), samples_.end(), t,
                                [](GpsNanos time, const OdometrySample& s) { return time < s.time; });
  if (after == samples_.begin()) return std::nullopt;
  const OdometrySample& s = *(after - 1);
  if (t - s.time > max_age) return std::nullopt;
  return s;
}

std::optional<TurnIncrement> OdometryBuffer::turnBetween(GpsNanos t0, GpsNanos t1, GpsNanos max_gap) const {
  if (t1 <= t0) return std::nullopt;
  TurnIncrement out;
  GpsNanos covered = t0;  // the interval is integrated up to here
  for (size_t i = 0; i < samples_.size(); ++i) {
    const GpsNanos start = std::max(samples_[i].time, t0);
    const GpsNanos end = std::min(i + 1 < samples_.size() ? samples_[i + 1].time : t1, t1);
    if (end <= start) continue;
    // A sample held longer than max_gap, or a stretch before the first one, is a gap.
    if (start - covered > max_gap || end - start > max_gap) return std::nullopt;
    const double dt = static_cast<double>(end - start) / kNanosPerSecond;
    out.turn += samples_[i].yaw_rate * dt;
    out.variance += samples_[i].yaw_rate_variance * dt * dt;
    covered = end;
  }
  if (covered != t1) return std::nullopt;
  return out;
}

void OdometryBuffer::prune(GpsNanos before) {
  size_t first = 0;
  while (first + 1 < samples_.size() && samples_[first + 1].time <= before) ++first;
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<long>(first));
}

}  // namespace canyon

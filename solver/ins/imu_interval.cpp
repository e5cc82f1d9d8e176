#include "solver/ins/imu_interval.h"

#include <fmt/format.h>

#include <algorithm>


namespace canyon::ins {

namespace {

ImuIntervals refuse(RefusalCode code, std::string reason) {
  ImuIntervals out;
  out.refusal = Refusal{code, std::move(reason)};
  return out;
}

// The sample values linearly interpolated at t between a and b (a.time <= t <= b.time).
std::pair<Vec3, Vec3> interpolate(const ImuSample& a, const ImuSample& b, GpsNanos t) {
  const double u = secondsBetween(a.time, t) / secondsBetween(a.time, b.time);
  return {a.specific_force + u * (b.specific_force - a.specific_force),
          a.angular_rate + u * (b.angular_rate - a.angular_rate)};
}

}  // namespace

ImuIntervals intervalsBetween(const std::vector<ImuSample>& samples, GpsNanos t0, GpsNanos t1, double max_gap_s) {
  if (t1 <= t0)
    return refuse(RefusalCode::OutOfOrder, fmt::format("IMU interval [{}, {}] ns: the end is not after the start", t0, t1));
  if (samples.empty() || samples.front().time > t0 || samples.back().time < t1)
    return refuse(RefusalCode::BadCount,
                  fmt::format("IMU interval [{}, {}] ns: the samples do not cover it", t0, t1));
  // The last sample at or before t0 starts the first interval.
  auto first = std::upper_bound(samples.begin(), samples.end(), t0,
                                [](GpsNanos t, const ImuSample& s) { return t < s.time; });
  --first;
  ImuIntervals out;
  for (auto a = first; a->time < t1; ++a) {
    const auto b = std::next(a);
    const double gap = secondsBetween(a->time, b->time);
    if (gap <= 0)
      return refuse(RefusalCode::OutOfOrder,
                    fmt::format("IMU sample at {} ns: not after the sample before it ({} ns)", b->time, a->time));
    if (gap > max_gap_s)
      return refuse(RefusalCode::BadCount, fmt::format("IMU samples at {} and {} ns: a gap of {:.3f} s, over {:.3f} s",
                                                       a->time, b->time, gap, max_gap_s));
    const GpsNanos start = std::max(a->time, t0), end = std::min(b->time, t1);
    const auto [f0, w0] = interpolate(*a, *b, start);
    const auto [f1, w1] = interpolate(*a, *b, end);
    out.intervals.push_back({0.5 * (f0 + f1), 0.5 * (w0 + w1), secondsBetween(start, end)});
  }
  return out;
}

}  // namespace canyon::ins

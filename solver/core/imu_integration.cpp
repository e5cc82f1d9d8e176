#include "solver/core/imu_integration.h"

#include <algorithm>

namespace canyon {

ImuIncrement integrateImu(const std::vector<ImuSample>& samples, GpsNanos t0, GpsNanos t1,
                          const ImuIntegrationOptions& options) {
  ImuIncrement inc;
  inc.dt = secondsBetween(t0, t1);
  if (t1 <= t0 || samples.empty()) return inc;

  // First sample that holds at t0: the last one at or before t0, else the first after it.
  auto it = std::upper_bound(samples.begin(), samples.end(), t0,
                             [](GpsNanos t, const ImuSample& s) { return t < s.time; });
  if (it != samples.begin()) --it;
  if (it->time > t0 && secondsBetween(t0, it->time) > options.max_gap_s) return inc;

  for (; it != samples.end() && it->time < t1; ++it) {
    const GpsNanos start = std::max(it->time, t0);
    const auto next = std::next(it);
    const GpsNanos end = (next == samples.end()) ? t1 : std::min(next->time, t1);
    const double tau = secondsBetween(start, end);
    if (tau > options.max_gap_s) return ImuIncrement{false, inc.dt};
    if (!it->orientation) return ImuIncrement{false, inc.dt};
    if (tau <= 0) continue;
    const Mat3 r_lb = it->orientation->normalized().toRotationMatrix();
    const double remaining = secondsBetween(end, t1);
    const double pos_weight = tau * remaining + 0.5 * tau * tau;
    inc.vel_force += r_lb * it->specific_force * tau;
    inc.vel_rotation += r_lb * tau;
    inc.pos_force += r_lb * it->specific_force * pos_weight;
    inc.pos_rotation += r_lb * pos_weight;
    ++inc.samples;
  }
  // The last sample must reach t1 within the gap bound (a stream that stopped early is unusable).
  if (inc.samples == 0) return ImuIncrement{false, inc.dt};
  inc.valid = true;
  return inc;
}

}  // namespace canyon

#include "clients/adapters/track_fixes.h"

#include <fmt/format.h>

#include <cmath>
#include <random>

namespace canyon {

OrRefusal<std::vector<PositionFix>> fixesFromTrack(const std::vector<GroundTruth>& track,
                                                   const TrackDegradation& d) {
  if (!std::isfinite(d.rate_hz) || d.rate_hz <= 0)
    return Refusal{RefusalCode::InvalidValue, fmt::format("track fixes: rate {} Hz must be positive", d.rate_hz)};
  if (!std::isfinite(d.noise_m) || d.noise_m < 0)
    return Refusal{RefusalCode::InvalidValue, fmt::format("track fixes: noise {} m must be 0 or more", d.noise_m)};
  // A track point a millisecond early still counts as on the new period (RTKLIB times jitter so).
  const GpsNanos period = fromSeconds(1.0 / d.rate_hz), slack = fromSeconds(1e-3);
  std::mt19937_64 rng(d.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<PositionFix> out;
  for (const GroundTruth& p : track) {
    if (!out.empty() && p.time - out.back().time < period - slack) continue;
    PositionFix f;
    f.time = p.time;
    const Vec3 n(noise(rng), noise(rng), noise(rng));
    f.position = p.position + d.noise_m * n;
    // The estimators weight a fix by its covariance when there is no HDOP.
    f.covariance = Mat3::Identity() * std::max(d.noise_m * d.noise_m, 1e-4);
    out.push_back(f);
  }
  return out;
}

}  // namespace canyon

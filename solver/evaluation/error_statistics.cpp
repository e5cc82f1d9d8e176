#include "solver/evaluation/error_statistics.h"

#include <algorithm>
#include <cmath>

#include "solver/geodesy.h"
#include "solver/percentile.h"

namespace canyon {

ErrorStatistics computeStatistics(std::vector<double> errors) {
  ErrorStatistics s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum = 0, sum_sq = 0;
  for (double e : errors) { sum += e; sum_sq += e * e; }
  const double n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  s.std = std::sqrt(std::max(0.0, sum_sq / n - s.mean * s.mean));
  s.p95 = nearestRankPercentile(errors, 95);
  s.max = *std::max_element(errors.begin(), errors.end());
  return s;
}

std::vector<EpochError> horizontalErrors(const std::vector<TimedPosition>& estimates,
                                         const std::vector<GroundTruth>& truth, bool fixed_only, double max_gap_s) {
  std::vector<GroundTruth> usable;
  for (const GroundTruth& t : truth)
    if (!fixed_only || t.fixed) usable.push_back(t);
  std::sort(usable.begin(), usable.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  std::vector<EpochError> out;
  for (const TimedPosition& e : estimates) {
    auto hi = std::lower_bound(usable.begin(), usable.end(), e.time,
                               [](const GroundTruth& t, GpsNanos time) { return t.time < time; });
    Vec3 reference;
    if (hi != usable.end() && hi->time == e.time) {
      reference = hi->position;
    } else {
      if (hi == usable.begin() || hi == usable.end()) continue;
      const auto lo = std::prev(hi);
      const double span = secondsBetween(lo->time, hi->time);
      if (span > max_gap_s) continue;
      const double w = secondsBetween(lo->time, e.time) / span;
      reference = (1 - w) * lo->position + w * hi->position;
    }
    const Vec3 enu = enuToEcefRotation(reference).transpose() * (e.position - reference);
    out.push_back({e.time, std::hypot(enu.x(), enu.y()), enu});
  }
  return out;
}

}  // namespace canyon

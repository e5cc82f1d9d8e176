#pragma once
// Nearest-rank percentile: the smallest value with at least p % of the values at or below it, as
// every percentile canyon reports is defined (error statistics, latencies, update times).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace canyon {

// 0 < p <= 100 (clamped); 0 for no values. Takes the values by copy: it partially sorts them.
inline double nearestRankPercentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  const auto rank = static_cast<std::size_t>(std::ceil(std::clamp(p, 0.0, 100.0) / 100.0 * values.size()));
  const std::size_t index = rank == 0 ? 0 : rank - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(index), values.end());
  return values[index];
}

}  // namespace canyon

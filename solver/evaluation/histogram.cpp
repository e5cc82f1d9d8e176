#include "solver/evaluation/histogram.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace canyon {

int Histogram::total() const { return std::accumulate(counts.begin(), counts.end(), 0); }

Histogram makeHistogram(const std::vector<double>& values, int bins) {
  if (bins < 1) throw std::invalid_argument(fmt::format("histogram: {} bins (at least 1)", bins));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(fmt::format("histogram: value {} is not finite ({})", i, values[i]));
  Histogram h;
  if (values.empty()) return h;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  if (*lo == *hi) {
    h.lower = *lo - 0.5;
    h.bin_width = 1;
    h.counts.assign(1, static_cast<int>(values.size()));
    return h;
  }
  h.lower = *lo;
  h.bin_width = (*hi - *lo) / bins;
  h.counts.assign(bins, 0);
  for (double v : values) {
    const int i = std::clamp(static_cast<int>(std::floor((v - h.lower) / h.bin_width)), 0, bins - 1);
    ++h.counts[i];
  }
  return h;
}

std::vector<CurvePoint> mixtureCurve(const std::vector<GaussianComponent>& mixture, const Histogram& histogram,
                                     int points) {
  std::vector<CurvePoint> curve;
  if (histogram.counts.empty() || points < 2) return curve;
  const double lo = histogram.lower;
  const double hi = histogram.binUpper(static_cast<int>(histogram.counts.size()) - 1);
  const double scale = histogram.total() * histogram.bin_width;
  for (int i = 0; i < points; ++i) {
    const double x = lo + (hi - lo) * i / (points - 1);
    curve.push_back({x, scale * mixtureDensity(mixture, x)});
  }
  return curve;
}

}  // namespace canyon

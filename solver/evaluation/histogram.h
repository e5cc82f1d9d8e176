#pragma once
// Equal-width histogram of a sample, and a fitted density expressed in counts per bin so that it
// can be drawn over the bars (the blue curves of the paper's Figs. 10-12).
#include <vector>

#include "solver/core/gaussian_mixture.h"

namespace canyon {

struct Histogram {
  double lower = 0;        // left edge of the first bin
  double bin_width = 0;    // > 0 whenever counts is not empty
  std::vector<int> counts;
  double binLower(int i) const { return lower + i * bin_width; }
  double binUpper(int i) const { return lower + (i + 1) * bin_width; }
  int total() const;
};

// `bins` equal bins over [min, max] of the values; the maximum falls in the last bin. All-equal
// values give one bin of width 1 centred on them; no values give no bins. Throws
// std::invalid_argument for bins < 1 or a non-finite value.
Histogram makeHistogram(const std::vector<double>& values, int bins);

// x and the mixture's expected count per bin at x (density x samples x bin width), at `points`
// evenly spaced x over the histogram's range (points >= 2).
struct CurvePoint {
  double x = 0;
  double count = 0;
};
std::vector<CurvePoint> mixtureCurve(const std::vector<GaussianComponent>& mixture, const Histogram& histogram,
                                     int points = 400);

}  // namespace canyon

#include "solver/core/chi_square.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace canyon {

double normalUpperQuantile(double tail) {
  if (!(tail > 0 && tail < 1)) throw std::invalid_argument("normal quantile: tail probability must be in (0, 1)");
  double lo = -40, hi = 40;
  for (int i = 0; i < 200 && hi - lo > 1e-12; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(mid / std::sqrt(2.0)) > tail) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double chiSquareUpperQuantile(int dof, double tail) {
  if (dof < 1) throw std::invalid_argument("chi-square quantile: " + std::to_string(dof) + " degrees of freedom");
  if (!(tail > 0 && tail < 1)) throw std::invalid_argument("chi-square quantile: tail probability must be in (0, 1)");
  const double k = dof, z = normalUpperQuantile(tail);
  const double c = 1 - 2 / (9 * k) + z * std::sqrt(2 / (9 * k));
  return k * std::max(0.0, c * c * c);
}

}  // namespace canyon

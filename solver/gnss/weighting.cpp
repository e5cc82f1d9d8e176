#include "solver/gnss/weighting.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace canyon {

std::optional<std::string> weightingProblem(const ElevationCn0Weighting& w) {
  for (const double v : {w.sigma0, w.threshold_T, w.F, w.A, w.a, w.min_elevation}) {
    if (!std::isfinite(v)) return std::string("elevation/C/N0 weighting: a parameter is not finite");
  }
  if (w.sigma0 <= 0) return fmt::format("elevation/C/N0 weighting: sigma0 {} m must be positive", w.sigma0);
  if (w.F >= w.threshold_T) {
    return fmt::format("elevation/C/N0 weighting: F {} must be below the threshold T {}", w.F, w.threshold_T);
  }
  if (w.a <= 0) return fmt::format("elevation/C/N0 weighting: a {} must be positive", w.a);
  // Below this A the linear factor of (17) shrinks as C/N0 falls and turns negative for weak
  // signals: the variance would no longer grow as the signal weakens.
  const double a_min = std::pow(10.0, (w.threshold_T - w.F) / w.a);
  if (w.A < a_min) {
    return fmt::format("elevation/C/N0 weighting: A {} must be at least 10^((T - F)/a) = {:.3f}", w.A, a_min);
  }
  if (!(w.min_elevation > 0 && w.min_elevation <= M_PI / 2)) {
    return fmt::format("elevation/C/N0 weighting: min_elevation {} rad must be in (0, pi/2]", w.min_elevation);
  }
  return std::nullopt;
}

double elevationCn0Factor(double elevation, double cn0, const ElevationCn0Weighting& w) {
  if (auto problem = weightingProblem(w)) throw std::invalid_argument(*problem);
  if (!std::isfinite(elevation)) throw std::invalid_argument(fmt::format("weighting: elevation {} is not finite", elevation));
  if (!std::isfinite(cn0) || cn0 < 0) {
    throw std::invalid_argument(fmt::format("weighting: C/N0 {} dB-Hz must be finite and not negative", cn0));
  }
  if (!w.enabled) return 1.0;
  // Clamp from below only: sin^2 is symmetric about pi/2, so elevations up to pi/2 need nothing.
  const double el = std::clamp(elevation, w.min_elevation, M_PI / 2);
  const double s = std::sin(el);
  const double elevation_term = 1.0 / (s * s);
  if (cn0 == 0 || cn0 >= w.threshold_T) return elevation_term;

  const double below = cn0 - w.threshold_T;  // negative
  const double at_f = std::pow(10.0, -(w.F - w.threshold_T) / w.a);
  const double cn0_term = std::pow(10.0, -below / w.a) * ((w.A / at_f - 1.0) * below / (w.F - w.threshold_T) + 1.0);
  return elevation_term * cn0_term;
}

double pseudorangeVariance(double elevation, double cn0, const ElevationCn0Weighting& w) {
  return w.sigma0 * w.sigma0 * elevationCn0Factor(elevation, cn0, w);
}

}  // namespace canyon

#pragma once
// Pseudorange uncertainty from elevation and C/N0: the paper's (17) with its Table 1 parameters,
// used as a VARIANCE factor (sigma^2 = sigma0^2 * f) as in its source. The paper's (18) writes
// sigma^2 = 1/W, which would give weak, low-elevation signals the most weight; canyon does not.
//
//   f(el, S) = 1 / sin^2(el) * 10^(-(S - T)/a) * ((A / 10^(-(F - T)/a) - 1) * (S - T)/(F - T) + 1)
//   f(el, S) = 1 / sin^2(el)                                          for S >= T
//
// f is continuous at S = T, equals A / sin^2(el) at S = F, and grows as S falls (for S < T it is the
// product of two positive decreasing functions of S whenever A >= 10^((T - F)/a), which the
// parameter check enforces; Table 1 gives 30 >= 12.4). C/N0 = 0 means "not measured" (the
// SatelliteObservation default; some datasets carry none) and leaves only the elevation term.
#include <cmath>
#include <optional>
#include <string>

namespace canyon {

struct ElevationCn0Weighting {
  bool enabled = true;      // false: sigma = sigma0 for every satellite
  double sigma0 = 1.0;      // m, standard deviation at zenith with a strong signal
  double threshold_T = 45;  // dB-Hz
  double F = 10;            // dB-Hz
  double A = 30;
  double a = 32;
  double min_elevation = 5 * M_PI / 180;  // rad, elevations below are clamped here (keeps 1/sin^2 finite)
};

// Why the parameters are unusable (non-finite, sigma0 <= 0, F >= T, a <= 0, A < 10^((T - F)/a) so
// that f would not grow as C/N0 falls, min_elevation outside (0, pi/2]), or nullopt.
std::optional<std::string> weightingProblem(const ElevationCn0Weighting& w);

// f(el, C/N0) of (17), the dimensionless variance factor (1 at zenith with C/N0 >= T).
// Throws std::invalid_argument for non-finite or negative C/N0, non-finite elevation, or bad
// parameters (see weightingProblem); callers that validated their inputs never see it.
double elevationCn0Factor(double elevation, double cn0, const ElevationCn0Weighting& w);

// sigma^2 = sigma0^2 * f(el, C/N0) with f the right-hand side of (17); f = 1/sin^2(el) for C/N0 >= T.
double pseudorangeVariance(double elevation, double cn0, const ElevationCn0Weighting& w);

}  // namespace canyon

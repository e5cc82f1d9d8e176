#pragma once
// Single point positioning: weighted least squares (Gauss-Newton) for the receiver position and
// one clock bias per constellation present, from one epoch of corrected pseudoranges
//   rho_i = predictRange(sat_i, X).range + delta_sys(i) + noise,  noise variance from (17).
// The iteration starts at the Earth's centre with unit weights; elevation-dependent weights apply
// once the iterate is within 1000 km of the ellipsoid (or at once for observations that carry an
// elevation). The position covariance is the a-priori one, (H^T W H)^-1 with W = 1/sigma^2; it
// is not scaled by the fit residual.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "solver/gnss/dop.h"
#include "solver/gnss/weighting.h"
#include "solver/measurements.h"
#include "solver/or_refusal.h"

namespace canyon {

struct SppOptions {
  int max_iterations = 10;      // Gauss-Newton iterations per solve (a re-solve after the
                                // elevation mask removed satellites gets its own budget)
  double convergence_m = 1e-4;  // stop when the update (position and clocks) is shorter than this
  ElevationCn0Weighting weighting;  // weights from (17)
  double elevation_mask = 0;    // rad; observations below are not used (after the first fix)
  std::optional<Vec3> initial_position;  // ECEF start of the iteration; the Earth's centre when unset
};

struct SppSolution {
  GpsNanos time = 0;
  Vec3 position = Vec3::Zero();
  std::array<double, kNumSystems> clock_bias{};      // m, one per constellation
  std::array<bool, kNumSystems> system_present{};
  Mat3 position_covariance = Mat3::Zero();           // ECEF, from the weighted normal equations
  Dop dop;                                           // of the satellites used, at the solution
  int num_used = 0;
  int iterations = 0;
  double residual_rms = 0;                           // m, weighted fit residual
  std::vector<int> used;                             // indices into the epoch's observations
  std::vector<double> residuals;                     // m, measured - predicted, aligned with used
};

// Refuses (the reason says why) fewer observations than 3 + number of systems, singular geometry,
// no convergence, non-finite input, duplicate satellites or invalid options.
OrRefusal<SppSolution> solveSpp(const PseudorangeEpoch& epoch, const SppOptions& options);

// The solution as a receiver fix for loosely coupled integration: covariance and HDOP filled in.
PositionFix toPositionFix(const SppSolution& s);

}  // namespace canyon

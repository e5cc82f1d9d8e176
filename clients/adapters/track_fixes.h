#pragma once
// A loosely coupled input made from a reference track (an RTK solution): position fixes at a lower
// rate with white noise added, so that an RTK track can stand for the GNSS fixes of a consumer
// receiver while the full track stays the truth (docs/real-data.md, "An LC input from an RTK track").
// The degradation is documented and seeded: the same options give the same fixes.
#include <cstdint>
#include <vector>

#include "solver/measurements.h"
#include "solver/or_refusal.h"

namespace canyon {

struct TrackDegradation {
  double rate_hz = 1.0;      // fixes per second (every track point at least 1/rate after the last kept)
  double noise_m = 0.5;      // sigma of the white noise added to each ECEF axis, m; also the fix's covariance
  std::uint64_t seed = 1;    // std::mt19937_64 seed of the noise
};

// Refused when the rate is not positive or the noise negative (or either not finite).
OrRefusal<std::vector<PositionFix>> fixesFromTrack(const std::vector<GroundTruth>& track,
                                                   const TrackDegradation& degradation);

}  // namespace canyon

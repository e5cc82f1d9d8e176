#pragma once
// Dilution of precision from satellite geometry alone: the design matrix has one row per
// satellite, [-unit line of sight (receiver to satellite), one-hot clock column of its
// constellation], and Q = (G^T G)^-1. GDOP = sqrt(trace Q); PDOP, HDOP and VDOP come from the
// position block of Q rotated into the local east-north-up frame at the receiver.
#include <vector>

#include "solver/measurements.h"

namespace canyon {

// DOPs from geometry: unit line-of-sight rows plus one clock column per constellation present.
// valid is false (and the DOPs 0) with fewer satellites than 3 + constellations, a singular
// geometry, non-finite positions, or a satellite on the receiver.
struct Dop {
  double gdop = 0, pdop = 0, hdop = 0, vdop = 0;
  bool valid = false;
};
Dop computeDop(const Vec3& receiver_ecef, const std::vector<SatelliteObservation>& sats);

}  // namespace canyon

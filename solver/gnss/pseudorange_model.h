#pragma once
// The pseudorange observation model shared by SPP, the EKF and the factor graph (paper (15)-(16),
// (32)): a corrected pseudorange is predicted by the geometric range from the receiver to the
// satellite, including the Earth-rotation (Sagnac) term, plus the receiver clock bias of the
// satellite's constellation.
#include <optional>
#include <string>

#include "solver/measurements.h"

namespace canyon {

// Pseudorange after the corrections carried by the observation: pr + satellite_clock - iono - tropo.
double correctedPseudorange(const SatelliteObservation& obs);

// Geometric range including the Earth-rotation (Sagnac) term in its explicit, differentiable form:
//   range = |sat - rx| + (omega_e / c) * (sat.x * rx.y - sat.y * rx.x)
// and its gradient with respect to the receiver position (a 3-vector). When the receiver sits on
// the satellite the line of sight is undefined and only the Sagnac part of the gradient remains.
struct RangePrediction {
  double range = 0;
  Vec3 gradient = Vec3::Zero();
};
RangePrediction predictRange(const Vec3& satellite_ecef, const Vec3& receiver_ecef);

// The Sagnac term alone, (omega_e / c) * (sat.x * rx.y - sat.y * rx.x), in metres.
double sagnacCorrection(const Vec3& satellite_ecef, const Vec3& receiver_ecef);

// Why an observation cannot be used, or nullopt when it can: a non-finite field, a pseudorange
// that is not positive, a satellite position inside the Earth (a missing ephemeris shows up as
// zeros), an elevation outside [-90, 90] deg or a negative C/N0. The text names the satellite.
std::optional<std::string> observationProblem(const SatelliteObservation& obs);

// "G05", "E11": constellation letter and two-digit PRN, for messages ("?" for an unknown system).
std::string satelliteLabel(const SatelliteObservation& obs);

}  // namespace canyon

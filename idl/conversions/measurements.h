#pragma once
// Conversions between the solver's measurement types (solver/measurements.h) and their wire
// samples (idl/canyon.h).
//
// toWire: fills every field, stamps vehicle_id and seq. It throws std::invalid_argument when the
// value cannot be represented on the wire (vehicle id empty or over 32 characters, more than
// MAX_SATELLITES observations, a PRN outside 1..255); numbers are not checked (the receiver does).
// fromWire: checks the sample (non-empty vehicle id, time >= 0, finite numbers, ranges, counts
// within bounds, known system codes, no satellite twice) and returns the value, or a reason naming
// the field, the value and the rule it broke, with a DIAGNOSTIC_* code.
// Round trips are bit-exact: fromWire(toWire(x)) == x for every valid x (a fix covariance is
// taken as symmetric: its upper triangle travels). IMU covariances exist only on the wire.
#include <cstdint>
#include <string_view>

#include "idl/canyon.h"
#include "idl/conversions/decoded.h"
#include "idl/owned_sample.h"
#include "solver/log/log_format.h"
#include "solver/measurements.h"

namespace canyon {

OwnedSample<canyon_v1_ImuSample> toWire(const ImuSample& imu, std::string_view vehicle_id,
                                        std::uint64_t seq);
OwnedSample<canyon_v1_PseudorangeEpoch> toWire(const PseudorangeEpoch& epoch,
                                               std::string_view vehicle_id, std::uint64_t seq);
OwnedSample<canyon_v1_PositionFix> toWire(const PositionFix& fix, std::string_view vehicle_id,
                                          std::uint64_t seq);
OwnedSample<canyon_v1_OdometrySample> toWire(const OdometrySample& odometry, std::string_view vehicle_id,
                                             std::uint64_t seq);

Decoded<ImuSample> fromWire(const canyon_v1_ImuSample& sample);
Decoded<PseudorangeEpoch> fromWire(const canyon_v1_PseudorangeEpoch& sample);
Decoded<PositionFix> fromWire(const canyon_v1_PositionFix& sample);
Decoded<OdometrySample> fromWire(const canyon_v1_OdometrySample& sample);

// An orientation quaternion is accepted with the log format's tolerance, kQuaternionNormTolerance
// (it is not renormalised, so that the round trip stays exact; consumers normalise).

}  // namespace canyon

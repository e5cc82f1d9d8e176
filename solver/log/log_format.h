#pragma once
// Constants of the canyon log format, version 1 (docs/log-format.md is the full description).
#include <cstddef>
#include <string_view>

#include "solver/gnss/system.h"

namespace canyon {

// The first non-comment line of every log is "<kLogMagic> <kLogVersion>".
inline constexpr std::string_view kLogMagic = "canyon-log";
inline constexpr int kLogVersion = 1;

// A GNSS header line is followed by its satellites, one SAT line each.
inline constexpr std::string_view kSatTag = "SAT";

// Fields after the tag, per line type (optional fields in the second figure).
inline constexpr std::size_t kImuFields = 7, kImuFieldsWithOrientation = 11;
inline constexpr std::size_t kGnssFields = 2;
inline constexpr std::size_t kSatFields = 15;
inline constexpr std::size_t kFixFields = 6, kFixFieldsWithCovariance = 12;
inline constexpr std::size_t kTruthFields = 8;
inline constexpr std::size_t kOdometryFields = 5, kOdometryFieldsWithBodyVelocity = 8;

// PRNs are 1..63 in every constellation, so an epoch holds at most this many distinct satellites.
inline constexpr int kMinPrn = 1, kMaxPrn = 63;
inline constexpr int kMaxSatellitesPerEpoch = kNumSystems * kMaxPrn;

// Below this many satellites an epoch is kept with a warning: a single-point fix needs four.
inline constexpr int kMinSatellitesForFix = 4;

// An orientation quaternion must have |norm - 1| <= this.
inline constexpr double kQuaternionNormTolerance = 1e-3;

// A covariance is accepted as positive semi-definite when its smallest eigenvalue is at least
// -kCovarianceEigenTolerance times its largest absolute eigenvalue (rounding in the file).
inline constexpr double kCovarianceEigenTolerance = 1e-9;

// Lines longer than this (bytes, without the newline) are rejected without being stored.
inline constexpr std::size_t kDefaultMaxLineBytes = 64 * 1024;

}  // namespace canyon

#pragma once
// One record of a canyon log: an IMU sample, a pseudorange epoch (with its satellites), a position
// fix, a ground-truth point or a vehicle odometry sample. Each kind keeps its own clock in a log (see docs/log-format.md).
#include <string_view>
#include <variant>

#include "solver/measurements.h"

namespace canyon {

using LogRecord = std::variant<ImuSample, PseudorangeEpoch, PositionFix, GroundTruth, OdometrySample>;

enum class RecordKind { Imu, Gnss, Fix, Truth, Odometry };
constexpr int kNumRecordKinds = 5;

GpsNanos recordTime(const LogRecord& r);
RecordKind recordKind(const LogRecord& r);

// The tag that starts the record's line in a log: "IMU", "GNSS", "FIX", "TRUTH", "ODOM".
std::string_view recordTag(RecordKind kind);

}  // namespace canyon

#pragma once
// Faults injected into a canonical log, to check what an estimator or the server makes of
// degenerate data (docs/reliability.md, "Faults"). Each fault covers a span of data time
// [start, start + duration) counted from the log's first record; ground truth is never changed.
//   few-satellites   each pseudorange epoch keeps at most 3 satellites (0, 1, 2, 3 in turn, the
//                    highest first); fixes whose epoch no longer gives a single-point solution go
//   clock-jump       every pseudorange gains c * 1 ms (a receiver clock steering jump); duration 0:
//                    from start to the end of the log
//   satellite-error  the satellite highest in the sky at the span's first epoch is 500 m long
//   stuck-imu-axis   the accelerometer's x axis keeps the last value before the span
//   gap              no record of any sensor (IMU, GNSS, fix, odometry)
//   future-stamps    copies of every 10th IMU sample and of every epoch and fix, stamped one day
//                    later, follow their originals (a reader of a log file refuses such lines, as
//                    each record kind's time must increase: this one is for streams)
// Fixes follow the pseudoranges they came from: a fix at the time of a changed epoch moves by what
// the change moves the epoch's single-point solution, and is dropped when that has none.
#include <string>
#include <string_view>
#include <vector>

#include "solver/geodesy.h"
#include "solver/log/log_record.h"

namespace canyon {

enum class FaultKind { FewSatellites, ClockJump, SatelliteError, StuckImuAxis, Gap, FutureStamps };

struct LogFault {
  FaultKind kind = FaultKind::Gap;
  double start_s = 0;     // data time after the log's first record
  double duration_s = 0;  // > 0 (clock-jump: >= 0, 0 = to the end)
};

constexpr double kClockJumpM = kSpeedOfLight * 1e-3;  // c * 1 ms
constexpr double kSatelliteErrorM = 500.0;
constexpr double kFutureStampS = 86400.0;

std::string_view faultName(FaultKind kind);
// "KIND:START:DURATION" (seconds). Throws std::invalid_argument naming the text and the rule.
LogFault parseFault(std::string_view text);

// The records with the faults applied, in log order.
std::vector<LogRecord> injectFaults(const std::vector<LogRecord>& records, const std::vector<LogFault>& faults);

}  // namespace canyon

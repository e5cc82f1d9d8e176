#pragma once
// GNSS outages on a log: one estimator runs on every record except the GNSS epochs and fixes
// inside each outage; at an outage's end its dead-reckoned prediction (Estimator::predictedAt),
// taken before the GNSS there is used, is compared with the log's truth. This is how the INS is
// judged: what it makes of the IMU alone over 10, 30 or 60 s.
#include <optional>
#include <string>
#include <vector>

#include "solver/estimation/estimator.h"
#include "solver/log/log_record.h"

namespace canyon {

struct Outage {
  GpsNanos start = 0;  // GNSS after this time is withheld ...
  GpsNanos end = 0;    // ... until this time, where the prediction is taken and GNSS resumes
};

struct OutageResult {
  Outage outage;
  std::optional<StateEstimate> predicted;   // none: the estimator had no state, or no prediction
  std::optional<double> horizontal_error;   // m, against the truth at the end (none without truth)
};

struct OutageRun {
  std::vector<OutageResult> outages;   // in the given order
  std::vector<EpochResult> accepted;   // every epoch the estimator used, in time order
  std::vector<EpochResult> refused;
};

// Outages must be in time order and not overlap; throws std::invalid_argument otherwise.
OutageRun runWithOutages(EstimatorKind kind, const EstimatorOptions& options, const std::vector<LogRecord>& records,
                         const std::vector<Outage>& outages);

// Outages of `length_s` starting `first_s` after the log's first GNSS epoch or fix and then every
// `spacing_s`, as long as they end before its last one. Throws std::invalid_argument for a
// length or spacing that is not positive, or a spacing not longer than the length.
std::vector<Outage> outageSchedule(const std::vector<LogRecord>& records, double length_s, double first_s,
                                   double spacing_s);

}  // namespace canyon

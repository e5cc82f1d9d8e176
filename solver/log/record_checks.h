#pragma once
// Content rules for records in a canyon log, shared by the reader (which drops what breaks them)
// and the writer (which refuses to write it), so every log LogWriter writes reads back cleanly.
// Each check returns nullopt when the record is acceptable, otherwise a reason naming the field
// as it is called in the file (el_deg, hdop, ...). Time order is checked by RecordClocks.
#include <optional>
#include <string>

#include "solver/log/log_record.h"

namespace canyon {

std::optional<std::string> recordProblem(const ImuSample& s);
std::optional<std::string> recordProblem(const PositionFix& f);
std::optional<std::string> recordProblem(const GroundTruth& t);
std::optional<std::string> recordProblem(const OdometrySample& s);

// One satellite on its own (identity, finiteness, elevation, C/N0, ...).
std::optional<std::string> satelliteProblem(const SatelliteObservation& o);
// The whole epoch: time, every satellite, no satellite twice, at least one satellite.
std::optional<std::string> recordProblem(const PseudorangeEpoch& e);

std::optional<std::string> recordProblem(const LogRecord& r);

// "G05", "C12": constellation letter and two-digit PRN, as in a SAT line.
std::string satelliteName(const SatelliteObservation& o);

}  // namespace canyon

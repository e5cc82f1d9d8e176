#pragma once
// Per-pseudorange values for the paper's histograms: the residuals an estimator recorded
// (Figs. 11, 12), or the true pseudorange errors of a simulated log (Fig. 10), which a recording
// cannot know and so come from their own CSV file:
//   time_ns,system,prn,error_m        (system G|R|E|C; one row per pseudorange)
#include <ostream>
#include <string>
#include <vector>

#include "solver/evaluation/recording.h"

namespace canyon {

struct PseudorangeValue {
  GpsNanos time = 0;
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  double value = 0;  // m
};

// The satellite residual rows of `estimator` (tightly coupled) for one vehicle, in file order.
std::vector<PseudorangeValue> residualValues(const Recording& recording, const std::string& vehicle_id,
                                             EstimatorKind estimator);

// The true-error file; RecordingError (file:line, column, why) on a malformed one.
std::vector<PseudorangeValue> readTrueErrors(const std::string& path);
void writeTrueErrors(const std::vector<PseudorangeValue>& errors, std::ostream& out);

}  // namespace canyon

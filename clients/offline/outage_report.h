#pragma once
// canyon-offline --outages: GNSS outages of the given lengths along the log (solver/evaluation/
// outage_run.h), and for each estimator the 2D error at the end of every outage with the median
// per length.
#include <string>
#include <vector>

#include "solver/evaluation/outage_run.h"

namespace canyon {

struct OutageExperiment {
  std::vector<double> lengths_s;  // e.g. 10, 30, 60
  double first_s = 30;            // the first outage starts this long after the first GNSS
  double spacing_s = 90;          // and the next ones this much later
};

// The report's text. Throws std::invalid_argument for a schedule outageSchedule() refuses.
std::string outageReport(const std::vector<LogRecord>& records, const EstimatorOptions& options,
                         const std::vector<EstimatorKind>& estimators, const OutageExperiment& experiment);

}  // namespace canyon

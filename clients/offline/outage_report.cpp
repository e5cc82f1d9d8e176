#include "clients/offline/outage_report.h"

#include <fmt/format.h>

#include <algorithm>

#include "solver/percentile.h"

namespace canyon {

std::string outageReport(const std::vector<LogRecord>& records, const EstimatorOptions& options,
                         const std::vector<EstimatorKind>& estimators, const OutageExperiment& experiment) {
  const std::string mechanisation = !options.use_imu ? "no IMU (constant velocity)"
                                    : options.imu.mechanisation == ImuMechanisation::Strapdown ? "strapdown INS"
                                                                                               : "AHRS IMU";
  std::string out = fmt::format("GNSS outages ({}): 2D error at each outage's end, m\n", mechanisation);
  if (records.empty()) return out;
  const GpsNanos origin = recordTime(records.front());
  for (double length : experiment.lengths_s) {
    const std::vector<Outage> outages = outageSchedule(records, length, experiment.first_s, experiment.spacing_s);
    for (EstimatorKind kind : estimators) {
      const OutageRun run = runWithOutages(kind, options, records, outages);
      std::vector<double> errors;
      std::string cells;
      for (const OutageResult& r : run.outages) {
        const double start = secondsBetween(origin, r.outage.start);
        if (r.horizontal_error) {
          errors.push_back(*r.horizontal_error);
          cells += fmt::format(" {:.0f}s:{:.2f}", start, *r.horizontal_error);
        } else {
          cells += fmt::format(" {:.0f}s:-", start);
        }
      }
      const std::string median = errors.empty() ? "-" : fmt::format("{:.2f}", nearestRankPercentile(errors, 50));
      out += fmt::format("{:>7} {:>3.0f} s outages: {} of {}, median {} m;{}\n", estimatorName(kind), length,
                         errors.size(), run.outages.size(), median, cells);
    }
  }
  return out;
}

}  // namespace canyon

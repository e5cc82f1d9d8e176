#pragma once
// Horizontal (2D, east-north) error of an estimated trajectory against ground truth, and the
// statistics of the paper's Table 2: mean, standard deviation, RMS, 95th percentile and maximum.
#include <vector>

#include "solver/measurements.h"

namespace canyon {

struct TimedPosition {
  GpsNanos time = 0;
  Vec3 position = Vec3::Zero();  // ECEF
};

struct ErrorStatistics {
  int count = 0;        // epochs matched with truth
  double mean = 0;      // m
  double std = 0;       // m (population)
  double rms = 0;       // m
  double p95 = 0;       // m (nearest-rank)
  double max = 0;       // m
};

ErrorStatistics computeStatistics(std::vector<double> errors);

struct EpochError {
  GpsNanos time = 0;
  double horizontal = 0;  // m
  Vec3 enu = Vec3::Zero();  // estimate minus truth, in the local ENU frame at the truth point
};

// Matches each estimate with the truth at the same time (exactly, or by linear interpolation
// between truth points at most max_gap_s apart); estimates with no truth are skipped. With
// fixed_only, truth points marked float are not used.
std::vector<EpochError> horizontalErrors(const std::vector<TimedPosition>& estimates,
                                         const std::vector<GroundTruth>& truth, bool fixed_only = false,
                                         double max_gap_s = 1.5);

}  // namespace canyon

#pragma once
// The time of each estimator update (one GNSS epoch: its factors, the solve, the outputs; the IMU
// integration since the previous epoch included), wall-clock and the CPU time of the thread, and
// their percentiles: what canyon-offline --timing prints (docs/performance.md).
#include <chrono>
#include <string>
#include <vector>

#include "solver/estimation/estimator.h"
#include "solver/stopwatch.h"

namespace canyon {

struct UpdateTimes {
  std::vector<double> wall_s;  // one per epoch offered, in order
  std::vector<double> cpu_s;
};

struct TimingSummary {
  std::size_t updates = 0;
  double wall_p50 = 0, wall_p99 = 0, wall_max = 0, wall_total = 0;  // s
  double cpu_p50 = 0, cpu_p99 = 0, cpu_max = 0, cpu_total = 0;      // s
};

TimingSummary summarize(const UpdateTimes& times);

struct TimingRow {
  std::string label;
  TimingSummary summary;
};

// A table, one row per estimator: updates, then p50 / p99 / max / total of wall and CPU time in ms.
std::string formatTimingTable(const std::string& title, const std::vector<TimingRow>& rows);

}  // namespace canyon

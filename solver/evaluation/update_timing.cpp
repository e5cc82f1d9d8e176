#include "solver/evaluation/update_timing.h"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "solver/percentile.h"

namespace canyon {

TimingSummary summarize(const UpdateTimes& times) {
  TimingSummary s;
  s.updates = times.wall_s.size();
  if (s.updates == 0) return s;
  s.wall_p50 = nearestRankPercentile(times.wall_s, 50);
  s.wall_p99 = nearestRankPercentile(times.wall_s, 99);
  s.wall_max = *std::max_element(times.wall_s.begin(), times.wall_s.end());
  s.wall_total = std::accumulate(times.wall_s.begin(), times.wall_s.end(), 0.0);
  if (!times.cpu_s.empty()) {
    s.cpu_p50 = nearestRankPercentile(times.cpu_s, 50);
    s.cpu_p99 = nearestRankPercentile(times.cpu_s, 99);
    s.cpu_max = *std::max_element(times.cpu_s.begin(), times.cpu_s.end());
    s.cpu_total = std::accumulate(times.cpu_s.begin(), times.cpu_s.end(), 0.0);
  }
  return s;
}

std::string formatTimingTable(const std::string& title, const std::vector<TimingRow>& rows) {
  std::string out = title + "\n";
  out += fmt::format("{:<18} {:>8} | {:>9} {:>9} {:>9} {:>10} | {:>9} {:>9} {:>9} {:>10}\n", "estimator", "updates",
                     "wall p50", "p99", "max", "total", "cpu p50", "p99", "max", "total");
  for (const TimingRow& r : rows) {
    const TimingSummary& s = r.summary;
    out += fmt::format("{:<18} {:>8} | {:>9.3f} {:>9.3f} {:>9.3f} {:>10.1f} | {:>9.3f} {:>9.3f} {:>9.3f} {:>10.1f}\n",
                       r.label, s.updates, 1e3 * s.wall_p50, 1e3 * s.wall_p99, 1e3 * s.wall_max, 1e3 * s.wall_total,
                       1e3 * s.cpu_p50, 1e3 * s.cpu_p99, 1e3 * s.cpu_max, 1e3 * s.cpu_total);
  }
  out += "(ms; one update = one GNSS epoch, the IMU integration since the previous one included)\n";
  return out;
}

}  // namespace canyon

// Per-update timing (solver/evaluation/update_timing.h): nearest-rank percentiles, totals and the
// table canyon-offline --timing prints; the stopwatch measures the thread's CPU apart from waiting.
#include <gtest/gtest.h>

#include <thread>

#include "solver/evaluation/update_timing.h"
#include "solver/percentile.h"

namespace canyon {
namespace {

TEST(NearestRankPercentile, IsTheSmallestValueWithAtLeastPPercentAtOrBelowIt) {
  const std::vector<double> v{5, 1, 4, 2, 3, 10, 9, 8, 7, 6};
  EXPECT_EQ(nearestRankPercentile(v, 50), 5);
  EXPECT_EQ(nearestRankPercentile(v, 51), 6);
  EXPECT_EQ(nearestRankPercentile(v, 99), 10);
  EXPECT_EQ(nearestRankPercentile(v, 10), 1);
  EXPECT_EQ(nearestRankPercentile(v, 0), 1);
  EXPECT_EQ(nearestRankPercentile({}, 50), 0);
}

TEST(UpdateTiming, SummaryHasThePercentilesMaximaAndTotalsOfWallAndCpu) {
  UpdateTimes t;
  for (int i = 1; i <= 200; ++i) {
    t.wall_s.push_back(i * 1e-3);
    t.cpu_s.push_back(i * 1e-4);
  }
  const TimingSummary s = summarize(t);
  EXPECT_EQ(s.updates, 200u);
  EXPECT_DOUBLE_EQ(s.wall_p50, 100e-3);
  EXPECT_DOUBLE_EQ(s.wall_p99, 198e-3);
  EXPECT_DOUBLE_EQ(s.wall_max, 200e-3);
  EXPECT_NEAR(s.wall_total, 200 * 201 / 2 * 1e-3, 1e-9);
  EXPECT_DOUBLE_EQ(s.cpu_p50, 100e-4);
  EXPECT_DOUBLE_EQ(s.cpu_max, 200e-4);
  const std::string table = formatTimingTable("Time per update:", {{"fgo-tc 10 s", s}});
  EXPECT_NE(table.find("fgo-tc 10 s"), std::string::npos) << table;
  EXPECT_NE(table.find("     200 |   100.000   198.000   200.000    20100.0 |    10.000"), std::string::npos) << table;
  EXPECT_EQ(summarize(UpdateTimes{}).updates, 0u);
}

TEST(UpdateTiming, StopwatchCountsCpuOnlyWhileTheThreadWorks) {
  const UpdateStopwatch idle;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_GE(idle.wallSeconds(), 0.05);
  EXPECT_LT(idle.cpuSeconds(), 0.025) << "sleeping is not CPU time";
  const UpdateStopwatch busy;
  volatile double x = 0;
  while (busy.cpuSeconds() < 0.02) x = x + 1;
  EXPECT_GE(busy.wallSeconds(), busy.cpuSeconds() * 0.999);
}

}  // namespace
}  // namespace canyon

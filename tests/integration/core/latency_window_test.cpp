// LatencyWindow keeps only the most recent values and reports nearest-rank percentiles.
#include <gtest/gtest.h>

#include "server/latency_window.h"

namespace canyon {
namespace {

TEST(LatencyWindow, PercentilesAreNearestRankOfTheValuesHeld) {
  LatencyWindow w(100);
  for (int i = 1; i <= 100; ++i) w.add(i);
  EXPECT_EQ(w.percentile(50), 50);
  EXPECT_EQ(w.percentile(99), 99);
  EXPECT_EQ(w.percentile(100), 100);
}

TEST(LatencyWindow, OldValuesLeaveWhenTheWindowIsFull) {
  LatencyWindow w(10);
  for (int i = 0; i < 10; ++i) w.add(1000);
  for (int i = 0; i < 10; ++i) w.add(1);
  EXPECT_EQ(w.size(), 10u);
  EXPECT_EQ(w.percentile(99), 1);
}

TEST(LatencyWindow, EmptyWindowReportsZero) {
  EXPECT_EQ(LatencyWindow(5).percentile(50), 0);
  EXPECT_EQ(LatencyWindow(5).max(), 0);
}

TEST(LatencyWindow, MaxIsTheLargestValueStillHeld) {
  LatencyWindow w(3);
  w.add(2);
  w.add(9);
  w.add(4);
  EXPECT_EQ(w.max(), 9);
  w.add(1);
  w.add(1);
  EXPECT_EQ(w.max(), 4) << "9 left the window";
}

}  // namespace
}  // namespace canyon

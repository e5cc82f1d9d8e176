// How canyon-replay counts GNSS epochs and where it resumes: a GNSS and a FIX record at the same
// time are one epoch; resuming at epoch k starts with the IMU after epoch k-1. And the progress
// bar it draws on a terminal.
#include <gtest/gtest.h>

#include "clients/common/log_streamer.h"
#include "clients/common/progress_meter.h"

namespace canyon {
namespace {

LogRecord imu(GpsNanos t) {
  ImuSample s;
  s.time = t;
  return s;
}
LogRecord gnss(GpsNanos t) {
  PseudorangeEpoch e;
  e.time = t;
  return e;
}
LogRecord fix(GpsNanos t) {
  PositionFix f;
  f.time = t;
  return f;
}

// IMU 0, GNSS 0, FIX 0, IMU 1, IMU 2, GNSS 2, FIX 2, IMU 3, FIX 4
std::vector<LogRecord> smallLog() {
  return {imu(0), gnss(0), fix(0), imu(1), imu(2), gnss(2), fix(2), imu(3), fix(4)};
}

TEST(LogStreamerEpochs, GnssAndFixAtOneTimeAreOneEpoch) {
  EXPECT_EQ(countEpochs(smallLog()), 3u);
  EXPECT_EQ(countEpochs(smallLog(), 3), 2u);
  EXPECT_EQ(countEpochs({imu(0), imu(1)}), 0u);
}

TEST(LogStreamerEpochs, ResumingAtAnEpochStartsWithTheImuAfterThePreviousOne) {
  const std::vector<LogRecord> log = smallLog();
  EXPECT_EQ(epochStartIndex(log, 0), 0u);
  EXPECT_EQ(epochStartIndex(log, 1), 3u);  // IMU 1, IMU 2, then epoch 2
  EXPECT_EQ(epochStartIndex(log, 2), 7u);  // IMU 3, then the fix at 4
  EXPECT_EQ(epochStartIndex(log, 3), log.size()) << "there is no epoch 3";
}

TEST(ProgressBar, FillsInProportionAndCapsAtAHundredPercent) {
  EXPECT_EQ(progressBar(0, 10, 10), "[>         ]   0%");
  EXPECT_EQ(progressBar(5, 10, 10), "[=====>    ]  50%");
  EXPECT_EQ(progressBar(10, 10, 10), "[==========] 100%");
  EXPECT_EQ(progressBar(12, 10, 10), "[==========] 100%");
  EXPECT_EQ(progressBar(0, 0, 4), "[====] 100%") << "an empty stream is complete";
}

}  // namespace
}  // namespace canyon

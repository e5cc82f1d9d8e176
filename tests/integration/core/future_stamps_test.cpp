// TimeAligner and time stamps from the future: a sample stamped far after the vehicle's newest data
// is refused (a Diagnostic), and the real samples after it still go through in order; a whole
// stream that moved on after a long silence is taken once enough of it came in a row.
#include <gtest/gtest.h>

#include "server/time_aligner.h"

namespace canyon {
namespace {

constexpr GpsNanos kMs = 1'000'000;
constexpr GpsNanos kDay = 86'400'000 * kMs;

SequencedImu imuAt(GpsNanos t) {
  SequencedImu s;
  s.sample.time = t;
  return s;
}

GnssEpoch pseudorangesAt(GpsNanos t) {
  PseudorangeEpoch e;
  e.time = t;
  return GnssEpoch{0, e};
}

AlignmentOptions options() {
  AlignmentOptions o;
  o.reorder_window_s = 0;
  o.max_lead_s = 60;
  o.lead_confirmations = 3;
  return o;
}

std::size_t epochsIn(const std::vector<AlignedSample>& out) {
  std::size_t n = 0;
  for (const AlignedSample& s : out) n += std::holds_alternative<GnssEpoch>(s);
  return n;
}

TEST(FutureStamps, AreRefusedAndLaterRealSamplesAreNotLate) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  for (int i = 0; i < 10; ++i) ASSERT_FALSE(a.addImu(imuAt(1000 * kMs + 10 * i * kMs), now));
  const auto imu = a.addImu(imuAt(1000 * kMs + kDay), now);
  ASSERT_TRUE(imu);
  EXPECT_EQ(imu->code, RefusalCode::InvalidValue);
  EXPECT_NE(imu->reason.find("from the future"), std::string::npos) << imu->reason;
  const auto epoch = a.addEpoch(pseudorangesAt(1000 * kMs + kDay), now);
  ASSERT_TRUE(epoch);
  EXPECT_NE(epoch->reason.find("max_lead_s"), std::string::npos) << epoch->reason;
  // The stream goes on: its samples are neither late nor out of order, and its epoch leaves.
  ASSERT_FALSE(a.addEpoch(pseudorangesAt(1100 * kMs), now));
  for (int i = 10; i < 20; ++i) EXPECT_FALSE(a.addImu(imuAt(1000 * kMs + 10 * i * kMs), now)) << i;
  a.release(now, false, false, out);
  EXPECT_EQ(epochsIn(out), 1u);
  EXPECT_EQ(a.bufferedImu(), 0u) << "the future sample must not be held";
}

TEST(FutureStamps, InterleavedWithTheStreamAreAllRefused) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  for (int i = 0; i < 50; ++i) {
    const GpsNanos t = 1000 * kMs + 10 * i * kMs;
    ASSERT_FALSE(a.addImu(imuAt(t), now)) << i;
    EXPECT_TRUE(a.addImu(imuAt(t + kDay), now)) << i;
  }
}

TEST(FutureStamps, AStreamThatMovedOnIsTakenAfterTheConfirmations) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  ASSERT_FALSE(a.addImu(imuAt(1000 * kMs), now));
  const GpsNanos later = 1000 * kMs + 120'000 * kMs;  // two minutes of silence, longer than max_lead_s
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(a.addImu(imuAt(later + 10 * i * kMs), now)) << i;
  EXPECT_FALSE(a.addImu(imuAt(later + 30 * kMs), now));
  EXPECT_FALSE(a.addImu(imuAt(later + 40 * kMs), now));
  EXPECT_FALSE(a.addEpoch(pseudorangesAt(later + 50 * kMs), now));
}

}  // namespace
}  // namespace canyon

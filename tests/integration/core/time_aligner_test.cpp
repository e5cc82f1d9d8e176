// TimeAligner: a GNSS epoch leaves only after the IMU up to its time, in time order, whatever
// order the two topics delivered them in; out-of-order and duplicate samples are refused with the
// right code; holds expire only when allowed. Wall time is simulated.
#include <gtest/gtest.h>

#include <algorithm>

#include "server/time_aligner.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;

constexpr GpsNanos kMs = 1'000'000;

SequencedImu imuAt(GpsNanos t, std::uint64_t seq = 0) {
  SequencedImu s;
  s.seq = seq;
  s.sample.time = t;
  return s;
}

GnssEpoch fixAt(GpsNanos t, std::uint64_t seq = 0) {
  PositionFix fix;
  fix.time = t;
  fix.hdop = 1;
  return GnssEpoch{seq, fix};
}

GnssEpoch pseudorangesAt(GpsNanos t, std::uint64_t seq = 0) {
  PseudorangeEpoch e;
  e.time = t;
  return GnssEpoch{seq, e};
}

// Times of what was released, negative for GNSS epochs (so one vector shows the order).
std::vector<GpsNanos> order(const std::vector<AlignedSample>& out) {
  std::vector<GpsNanos> times;
  for (const AlignedSample& s : out) {
    if (const auto* imu = std::get_if<SequencedImu>(&s)) times.push_back(imu->sample.time);
    else times.push_back(-std::get<GnssEpoch>(s).time());
  }
  return times;
}

AlignmentOptions options(double reorder_s = 0.0) {
  AlignmentOptions o;
  o.reorder_window_s = reorder_s;
  o.imu_hold_s = 0.5;
  return o;
}

TEST(TimeAligner, EpochWaitsUntilAnImuSampleNewerThanItArrives) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  ASSERT_FALSE(a.addImu(imuAt(990 * kMs), now));
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), now));
  a.release(now, true, false, out);
  EXPECT_EQ(order(out), (std::vector<GpsNanos>{990 * kMs}));  // the epoch still waits
  ASSERT_FALSE(a.addImu(imuAt(1000 * kMs), now));
  a.release(now, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u) << "an IMU sample at the epoch's own time has not passed it";
  ASSERT_FALSE(a.addImu(imuAt(1010 * kMs), now));
  a.release(now, true, false, out);
  EXPECT_EQ(order(out), (std::vector<GpsNanos>{990 * kMs, 1000 * kMs, -1000 * kMs, 1010 * kMs}));
}

TEST(TimeAligner, EpochThatArrivesBeforeItsImuIsReleasedAfterIt) {
  TimeAligner a(options(0.05));
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  ASSERT_FALSE(a.addEpoch(pseudorangesAt(1000 * kMs), now));
  for (GpsNanos t = 900; t <= 1060; t += 10) ASSERT_FALSE(a.addImu(imuAt(t * kMs), now));
  a.release(now, true, false, out);
  const std::vector<GpsNanos> got = order(out);
  const auto epoch = std::find(got.begin(), got.end(), -1000 * kMs);
  ASSERT_NE(epoch, got.end());
  for (auto it = got.begin(); it != epoch; ++it) EXPECT_LE(*it, 1000 * kMs);
  for (auto it = epoch + 1; it != got.end(); ++it) EXPECT_GT(*it, 1000 * kMs);
  EXPECT_EQ(std::count(got.begin(), epoch, 1000 * kMs), 1) << "the sample at the epoch time goes first";
}

TEST(TimeAligner, SwappedImuSamplesInsideTheReorderWindowLeaveSorted) {
  TimeAligner a(options(0.05));
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  for (GpsNanos t : {0, 20, 10, 30, 50, 40, 60, 70, 80, 90, 100}) ASSERT_FALSE(a.addImu(imuAt(t * kMs), now));
  a.release(now, true, true, out);
  const std::vector<GpsNanos> got = order(out);
  ASSERT_EQ(got.size(), 11u);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
}

TEST(TimeAligner, ImuOlderThanWhatWasProcessedIsRefusedAsOutOfOrder) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  ASSERT_FALSE(a.addImu(imuAt(1000 * kMs), now));
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), now));
  ASSERT_FALSE(a.addImu(imuAt(1010 * kMs), now));
  a.release(now, true, false, out);
  ASSERT_EQ(a.pendingEpochs(), 0u);
  const auto late = a.addImu(imuAt(995 * kMs), now);
  ASSERT_TRUE(late);
  EXPECT_EQ(late->code, RefusalCode::OutOfOrder);
  EXPECT_NE(late->reason.find("0.995"), std::string::npos) << late->reason;
}

TEST(TimeAligner, RepeatedImuTimeAndRepeatedEpochAreDuplicates) {
  TimeAligner a(options(1.0));
  const auto now = WallClock::now();
  ASSERT_FALSE(a.addImu(imuAt(10 * kMs), now));
  const auto imu = a.addImu(imuAt(10 * kMs), now);
  ASSERT_TRUE(imu);
  EXPECT_EQ(imu->code, RefusalCode::Duplicate);
  ASSERT_FALSE(a.addEpoch(pseudorangesAt(1000 * kMs), now));
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), now)) << "a fix and a pseudorange epoch may share a time";
  const auto pending_twice = a.addEpoch(pseudorangesAt(1000 * kMs), now);
  ASSERT_TRUE(pending_twice);
  EXPECT_EQ(pending_twice->code, RefusalCode::Duplicate);
  std::vector<AlignedSample> out;
  a.release(now, true, true, out);
  const auto released_twice = a.addEpoch(pseudorangesAt(1000 * kMs), now);
  ASSERT_TRUE(released_twice) << "an epoch already processed is a duplicate too";
  EXPECT_EQ(released_twice->code, RefusalCode::Duplicate);
}

TEST(TimeAligner, HoldExpiresOnlyWhenAllowedAndAfterImuHold) {
  TimeAligner a(options());
  const auto t0 = WallClock::now();
  std::vector<AlignedSample> out;
  ASSERT_FALSE(a.addImu(imuAt(900 * kMs), t0));
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), t0));
  a.release(t0 + 400ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u);
  a.release(t0 + 600ms, false, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u) << "the readers may still hold the IMU it waits for";
  ASSERT_TRUE(a.nextHoldExpiry());
  EXPECT_EQ(*a.nextHoldExpiry(), t0 + 500ms);
  a.release(t0 + 600ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 0u);
  EXPECT_EQ(order(out).back(), -1000 * kMs);
}

TEST(TimeAligner, VehicleWithoutImuWaitsOnlyForItsFirstHold) {
  TimeAligner a(options());
  const auto t0 = WallClock::now();
  std::vector<AlignedSample> out;
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), t0));
  a.release(t0 + 100ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u) << "its IMU may just be slower to arrive";
  a.release(t0 + 500ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 0u);
  ASSERT_FALSE(a.addEpoch(fixAt(2000 * kMs), t0 + 1000ms));
  a.release(t0 + 1000ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 0u) << "no IMU for longer than the hold: nothing to wait for";
}

// The streamer paused (waiting for acknowledgements) after epoch 63, longer than the hold; when
// it resumes, epoch 64 can be taken before the IMU written ahead of it. The IMU kept up with the
// epochs until the pause, so epoch 64 waits for it instead of leaving as if the IMU had stopped
// (which would refuse that IMU as older than what was processed).
TEST(TimeAligner, PauseOfTheWholeStreamDoesNotReleaseTheNextEpochBeforeItsImu) {
  TimeAligner a(options());
  const auto t0 = WallClock::now();
  std::vector<AlignedSample> out;
  for (GpsNanos t = 62000; t <= 63000; t += 10) ASSERT_FALSE(a.addImu(imuAt(t * kMs), t0));
  ASSERT_FALSE(a.addEpoch(pseudorangesAt(62000 * kMs), t0));
  ASSERT_FALSE(a.addEpoch(pseudorangesAt(63000 * kMs), t0));
  a.release(t0, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u) << "epoch 63 waits for IMU after it";
  a.release(t0 + 600ms, true, false, out);
  ASSERT_EQ(a.pendingEpochs(), 0u) << "epoch 63 waited out its own hold";
  out.clear();
  const auto resumed = t0 + 1100ms;
  ASSERT_FALSE(a.addEpoch(pseudorangesAt(64000 * kMs), resumed));
  a.release(resumed, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u) << "the IMU is quiet only because the whole stream paused";
  ASSERT_TRUE(a.nextHoldExpiry());
  EXPECT_EQ(*a.nextHoldExpiry(), resumed + 500ms);
  for (GpsNanos t = 63010; t <= 64010; t += 10)
    ASSERT_FALSE(a.addImu(imuAt(t * kMs), resumed + 1ms)) << "IMU at " << t << " ms is sorted in";
  a.release(resumed + 1ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 0u);
  const std::vector<GpsNanos> got = order(out);
  ASSERT_GE(got.size(), 2u);
  EXPECT_EQ(got.front(), 63010 * kMs);
  EXPECT_NE(std::find(got.begin(), got.end(), -64000 * kMs), got.end());
  EXPECT_EQ(*(std::find(got.begin(), got.end(), -64000 * kMs) - 1), 64000 * kMs) << "after its IMU";
}

// An IMU that stops mid-drive costs the first epoch after it one hold; the epochs after that do
// not wait for it.
TEST(TimeAligner, ImuThatStopsCostsOneHoldThenEpochsLeaveAtOnce) {
  TimeAligner a(options());
  const auto t0 = WallClock::now();
  std::vector<AlignedSample> out;
  for (GpsNanos t = 0; t <= 1010; t += 10) ASSERT_FALSE(a.addImu(imuAt(t * kMs), t0));
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), t0));
  a.release(t0, true, false, out);
  ASSERT_EQ(a.pendingEpochs(), 0u);
  ASSERT_FALSE(a.addEpoch(fixAt(2000 * kMs), t0 + 1000ms));
  a.release(t0 + 1100ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 1u) << "the IMU had kept up: it may still come";
  a.release(t0 + 1500ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 0u);
  ASSERT_FALSE(a.addEpoch(fixAt(3000 * kMs), t0 + 2000ms));
  a.release(t0 + 2000ms, true, false, out);
  EXPECT_EQ(a.pendingEpochs(), 0u) << "the IMU fell behind the epochs and is silent: nothing to wait for";
}

TEST(TimeAligner, EpochOlderThanTheProcessedImuLeavesAtOnce) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  for (GpsNanos t = 0; t <= 3000; t += 10) ASSERT_FALSE(a.addImu(imuAt(t * kMs), now));
  ASSERT_FALSE(a.addEpoch(fixAt(2000 * kMs), now));
  a.release(now, true, false, out);
  out.clear();
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), now));  // late: the estimators decide what to do
  a.release(now, false, false, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(order(out)[0], -1000 * kMs);
}

TEST(TimeAligner, ResetForgetsWhatWasProcessed) {
  TimeAligner a(options());
  const auto now = WallClock::now();
  std::vector<AlignedSample> out;
  ASSERT_FALSE(a.addImu(imuAt(1000 * kMs), now));
  ASSERT_FALSE(a.addEpoch(fixAt(1000 * kMs), now));
  a.release(now, true, true, out);
  a.reset();
  EXPECT_FALSE(a.addImu(imuAt(1000 * kMs), now)) << "a reset vehicle may replay from the start";
  EXPECT_FALSE(a.addEpoch(fixAt(1000 * kMs), now));
}

}  // namespace
}  // namespace canyon

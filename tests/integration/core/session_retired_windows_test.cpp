// A factor graph that stops (disabled, reset, or the session finishing at shutdown) retires its
// window: every state it still held comes back once, with its last value, so the server can
// publish it as a FinalState. Filters hold no window and retire nothing.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "server/vehicle_session.h"
#include "support/simulated_drive.h"

namespace canyon {
namespace {

constexpr GpsNanos kSecond = 1'000'000'000;

// Streams the drive's first `seconds` into the session.
void feed(VehicleSession& s, double seconds) {
  const std::vector<LogRecord> records = test::streamedRecords(test::simulatedDrive());
  const GpsNanos end = recordTime(records.front()) + static_cast<GpsNanos>(seconds * kSecond);
  const auto now = WallClock::now();
  std::uint64_t seq = 0;
  for (const LogRecord& r : records) {
    if (recordTime(r) > end) break;
    if (const auto* imu = std::get_if<ImuSample>(&r)) s.addImu({seq++, *imu}, now);
    if (const auto* pr = std::get_if<PseudorangeEpoch>(&r)) s.addEpoch({seq++, *pr}, now);
    if (const auto* fix = std::get_if<PositionFix>(&r)) s.addEpoch({seq++, *fix}, now);
    s.step(now, false, false);
  }
  s.step(now, true, true);
}

SessionOptions window(double seconds) {
  SessionOptions o;
  o.estimator.smoother.window = Window::ofSeconds(seconds);
  return o;
}

void expectSameStates(const std::vector<StateEstimate>& a, const std::vector<StateEstimate>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].time, b[i].time);
    ASSERT_EQ(a[i].state.size(), b[i].state.size());
    EXPECT_EQ(std::memcmp(a[i].state.data(), b[i].state.data(), sizeof(double) * a[i].state.size()), 0) << i;
  }
}

TEST(SessionRetiredWindows, DisableRetiresTheHeldStatesOnce) {
  VehicleSession s("car", window(10));
  feed(s, 20);
  const std::vector<StateEstimate> held = s.estimator(EstimatorKind::FgoTc)->heldStates();
  ASSERT_GE(held.size(), 10u);
  EXPECT_TRUE(s.takeRetired().empty()) << "nothing retires while the estimators run";
  ASSERT_TRUE(s.control({ControlCommand::Disable, EstimatorKind::FgoTc, std::nullopt}).ok);
  const std::vector<RetiredWindow> retired = s.takeRetired();
  ASSERT_EQ(retired.size(), 1u);
  EXPECT_EQ(retired[0].kind, EstimatorKind::FgoTc);
  EXPECT_EQ(retired[0].window, Window::ofSeconds(10.0));
  EXPECT_NE(retired[0].clock_mask, 0) << "a tightly coupled window names the systems it estimated clocks of";
  expectSameStates(retired[0].states, held);
  EXPECT_TRUE(s.takeRetired().empty()) << "taken once";
}

TEST(SessionRetiredWindows, ResetOfTheVehicleRetiresEveryFactorGraphFiltersRetireNothing) {
  VehicleSession s("car", window(10));
  feed(s, 15);
  ASSERT_TRUE(s.control({ControlCommand::Reset, std::nullopt, std::nullopt}).ok);
  const std::vector<RetiredWindow> retired = s.takeRetired();
  ASSERT_EQ(retired.size(), 2u);
  EXPECT_EQ(retired[0].kind, EstimatorKind::FgoLc);
  EXPECT_EQ(retired[0].clock_mask, 0);
  EXPECT_EQ(retired[1].kind, EstimatorKind::FgoTc);
  for (const RetiredWindow& r : retired) EXPECT_FALSE(r.states.empty());
  EXPECT_TRUE(s.finish().empty()) << "the restarted estimators hold nothing yet";
}

TEST(SessionRetiredWindows, FinishRetiresEveryOpenWindowAndStopsTheEstimators) {
  VehicleSession s("car", window(std::numeric_limits<double>::infinity()));
  feed(s, 12);
  const std::vector<StateEstimate> lc = s.estimator(EstimatorKind::FgoLc)->heldStates();
  const std::vector<StateEstimate> tc = s.estimator(EstimatorKind::FgoTc)->heldStates();
  const std::vector<RetiredWindow> retired = s.finish();
  ASSERT_EQ(retired.size(), 2u);
  expectSameStates(retired[0].states, lc);
  expectSameStates(retired[1].states, tc);
  EXPECT_EQ(retired[1].window, Window::batch());
  for (EstimatorKind k : kAllEstimators) EXPECT_EQ(s.estimator(k), nullptr);
  EXPECT_TRUE(s.finish().empty());
}

}  // namespace
}  // namespace canyon

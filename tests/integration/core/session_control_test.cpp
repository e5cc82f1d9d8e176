// Control orders on a VehicleSession: the window in force is reported back, a filter has no
// window, invalid windows are refused with the reason, disable/enable/reset do what they say; the
// adaptive window is taken by the factor graphs, refused by a filter and for bad bounds, and ended
// by a fixed window.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/window.h"

#include "server/vehicle_session.h"

namespace canyon {
namespace {

SessionOptions defaults() {
  SessionOptions o;
  o.estimator.smoother.window = Window::ofSeconds(30);
  return o;
}

TEST(SessionControl, SetWindowReportsTheWindowNowInForceAndGetWindowReadsIt) {
  VehicleSession s("car", defaults());
  const ControlOutcome set = s.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(10.0)});
  ASSERT_TRUE(set.ok) << set.reason;
  EXPECT_EQ(set.window, Window::ofSeconds(10.0));
  EXPECT_TRUE(set.enabled);
  EXPECT_EQ(s.estimator(EstimatorKind::FgoTc)->window(), Window::ofSeconds(10));
  EXPECT_EQ(s.window(EstimatorKind::FgoLc), Window::ofSeconds(30.0)) << "only the addressed estimator changes";
  const ControlOutcome get = s.control({ControlCommand::GetWindow, EstimatorKind::FgoTc, std::nullopt});
  EXPECT_TRUE(get.ok);
  EXPECT_EQ(get.window, Window::ofSeconds(10.0));
}

TEST(SessionControl, BatchForAllSetsEveryFactorGraph) {
  VehicleSession s("car", defaults());
  const ControlOutcome out = s.control({ControlCommand::SetWindow, std::nullopt, Window::batch()});
  ASSERT_TRUE(out.ok);
  EXPECT_EQ(out.window, Window::batch());
  EXPECT_EQ(s.estimator(EstimatorKind::FgoLc)->window(), Window::batch());
  EXPECT_EQ(s.estimator(EstimatorKind::FgoTc)->window(), Window::batch());
}

// A negative or NaN window cannot reach the session: Window refuses it (the desk's refusal is
// tested in control_desk_test).
TEST(SessionControl, WindowOfAFilterAndASetWindowWithoutAWindowAreRefusedWithTheReason) {
  VehicleSession s("car", defaults());
  const ControlOutcome ekf = s.control({ControlCommand::SetWindow, EstimatorKind::EkfTc, Window::ofSeconds(10.0)});
  EXPECT_FALSE(ekf.ok);
  EXPECT_NE(ekf.reason.find("ekf-tc is a filter"), std::string::npos) << ekf.reason;
  EXPECT_FALSE(ekf.window.has_value()) << "a filter has no window to report";
  const ControlOutcome none = s.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, std::nullopt});
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.reason.find("without a window"), std::string::npos) << none.reason;
  EXPECT_EQ(none.window, Window::ofSeconds(30.0)) << "the reply carries the window still in force";
  EXPECT_EQ(s.window(EstimatorKind::FgoTc), Window::ofSeconds(30.0));
}

TEST(SessionControl, DisableDropsTheEstimatorEnableStartsItAfreshWithItsWindow) {
  VehicleSession s("car", defaults());
  ASSERT_TRUE(s.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(7.0)}).ok);
  const ControlOutcome off = s.control({ControlCommand::Disable, EstimatorKind::FgoTc, std::nullopt});
  EXPECT_TRUE(off.ok);
  EXPECT_FALSE(off.enabled);
  EXPECT_EQ(s.estimator(EstimatorKind::FgoTc), nullptr);
  const ControlOutcome on = s.control({ControlCommand::Enable, EstimatorKind::FgoTc, std::nullopt});
  EXPECT_TRUE(on.enabled);
  ASSERT_NE(s.estimator(EstimatorKind::FgoTc), nullptr);
  EXPECT_FALSE(s.estimator(EstimatorKind::FgoTc)->initialized());
  EXPECT_EQ(s.estimator(EstimatorKind::FgoTc)->window(), Window::ofSeconds(7));
}

TEST(SessionControl, ResetOfTheVehicleLetsTheStreamStartOverAtAnEarlierTime) {
  VehicleSession s("car", defaults());
  const auto now = WallClock::now();
  SequencedImu imu, earlier;
  imu.sample.time = 5'000'000'000;
  earlier.sample.time = 1'000'000'000;
  earlier.seq = 1;
  ASSERT_FALSE(s.addImu(imu, now));
  s.step(now, true, true);
  EXPECT_TRUE(s.addImu(imu, now)) << "the same time again is refused before a reset";
  EXPECT_TRUE(s.addImu(earlier, now)) << "an earlier time is refused before a reset";
  EXPECT_TRUE(s.control({ControlCommand::Reset, std::nullopt, std::nullopt}).ok);
  EXPECT_FALSE(s.addImu(earlier, now)) << "after a reset the stream starts over at an earlier time";
  EXPECT_FALSE(s.addImu(imu, now)) << "and goes on from there";
}

AdaptiveWindowOptions adaptiveBounds() {
  AdaptiveWindowOptions a;
  a.min_s = 4;
  a.max_s = 20;
  return a;
}

TEST(SessionControl, AdaptiveWithBadBoundsIsRefusedNamingTheRuleAndChangesNothing) {
  VehicleSession s("car", defaults());
  ASSERT_TRUE(s.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(12)}).ok);
  const auto refusedWith = [&](AdaptiveWindowOptions a) {
    const ControlOutcome out = s.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, std::nullopt, a});
    EXPECT_FALSE(out.ok);
    EXPECT_FALSE(out.adaptive) << "the reply says what is still in force";
    EXPECT_EQ(out.window, Window::ofSeconds(12));
    return out.reason;
  };
  AdaptiveWindowOptions reversed = adaptiveBounds();
  reversed.min_s = 25;
  EXPECT_NE(refusedWith(reversed).find("adaptive window: max_s 20 must be a number of seconds >= min_s 25"),
            std::string::npos);
  AdaptiveWindowOptions short_min = adaptiveBounds();
  short_min.min_s = 1;
  EXPECT_NE(refusedWith(short_min).find("below min_s 1"), std::string::npos);
  AdaptiveWindowOptions nan = adaptiveBounds();
  nan.max_s = std::nan("");
  EXPECT_NE(refusedWith(nan).find("max_s nan"), std::string::npos);
  EXPECT_EQ(s.estimator(EstimatorKind::FgoTc)->window(), Window::ofSeconds(12));
  EXPECT_FALSE(s.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoTc)].adaptive);
}

TEST(SessionControl, AdaptiveIsRefusedByAFilterTakenByEveryFactorGraphAndEndedByAFixedWindow) {
  VehicleSession s("car", defaults());
  const ControlOutcome ekf =
      s.control({ControlCommand::SetWindow, EstimatorKind::EkfTc, std::nullopt, adaptiveBounds()});
  EXPECT_FALSE(ekf.ok);
  EXPECT_NE(ekf.reason.find("ekf-tc is a filter"), std::string::npos) << ekf.reason;
  const ControlOutcome all = s.control({ControlCommand::SetWindow, std::nullopt, std::nullopt, adaptiveBounds()});
  ASSERT_TRUE(all.ok) << all.reason;
  EXPECT_TRUE(all.adaptive);
  EXPECT_EQ(s.estimator(EstimatorKind::FgoLc)->window(), Window::ofSeconds(20)) << "started at its longest";
  EXPECT_TRUE(s.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoLc)].adaptive);
  EXPECT_FALSE(s.estimatorStates()[static_cast<std::size_t>(EstimatorKind::EkfLc)].adaptive);
  const ControlOutcome fixed = s.control({ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::batch()});
  ASSERT_TRUE(fixed.ok);
  EXPECT_FALSE(fixed.adaptive);
  EXPECT_EQ(s.estimator(EstimatorKind::FgoTc)->window(), Window::batch());
  EXPECT_TRUE(s.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoLc)].adaptive) << "only fgo-tc changed";
}

}  // namespace
}  // namespace canyon

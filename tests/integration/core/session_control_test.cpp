// Control orders on a VehicleSession: the window in force is reported back, a filter has no
// window, invalid windows are refused with the reason, disable/enable/reset do what they say.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace canyon

// ControlDesk without DDS: requests as the wire delivers them become orders for a session or
// refusals with the rule they broke; replies say what is in force; a get_window of all answers
// for each estimator; a repeated request is answered from memory without being executed again;
// the memory forgets the least recently used client first.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "idl/canyon.h"
#include "server/control_desk.h"
#include "server/vehicle_session.h"

namespace canyon {
namespace {

SessionOptions defaults() {
  SessionOptions o;
  o.estimator.smoother.window = Window::ofSeconds(30);
  return o;
}

ControlRequest request(std::uint8_t command, std::uint8_t estimator, std::uint64_t id = 1,
                       const std::string& client = "ctl-1") {
  ControlRequest r;
  r.vehicle_id = "car";
  r.client_id = client;
  r.request_id = id;
  r.command = command;
  r.estimator = estimator;
  return r;
}

ControlRequest setWindow(std::uint8_t estimator, double seconds, std::uint64_t id, const std::string& client = "ctl-1") {
  ControlRequest r = request(canyon_v1_COMMAND_SET_WINDOW, estimator, id, client);
  r.window_s = seconds;
  return r;
}

const std::vector<std::string> kServed = {"car"};

TEST(ControlDesk, SetWindowIsExecutedAndTheReplySaysTheWindowNowInForce) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  const ControlResponse r = desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 5, 1), &session, kServed);
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_FALSE(r.refusal.has_value());
  EXPECT_FALSE(r.repeated);
  EXPECT_TRUE(r.replies[0].ok) << r.replies[0].reason;
  EXPECT_EQ(r.replies[0].estimator, canyon_v1_ESTIMATOR_FGO_TC);
  EXPECT_EQ(r.replies[0].window, Window::ofSeconds(5.0));
  EXPECT_EQ(session.window(EstimatorKind::FgoTc), Window::ofSeconds(5.0));
  EXPECT_EQ(session.window(EstimatorKind::FgoLc), Window::ofSeconds(30.0));
}

ControlRequest setAdaptive(std::uint8_t estimator, double min_s, double max_s, std::uint64_t id) {
  ControlRequest r = request(canyon_v1_COMMAND_SET_WINDOW, estimator, id);
  r.adaptive_window = true;
  r.adaptive_min_s = min_s;
  r.adaptive_max_s = max_s;
  r.window_s = -1;  // unused by an adaptive request
  return r;
}

TEST(ControlDesk, AdaptiveTakesTheBoundsGivenAndTheConfigsForTheOthers) {
  SessionOptions options = defaults();
  options.window.adaptive_window.min_s = 6;
  options.window.adaptive_window.max_s = 24;
  options.window.adaptive_window.step_s = 3;
  VehicleSession session("car", options);
  ControlDesk desk;
  const ControlResponse r = desk.answer(setAdaptive(canyon_v1_ESTIMATOR_FGO_TC, 0, 12, 1), &session, kServed);
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_FALSE(r.refusal.has_value()) << r.refusal->reason;
  ASSERT_TRUE(r.replies[0].ok) << r.replies[0].reason;
  ASSERT_TRUE(r.replies[0].adaptive);
  EXPECT_EQ(r.replies[0].adaptive->min_s, 6) << "0: the config's";
  EXPECT_EQ(r.replies[0].adaptive->max_s, 12);
  EXPECT_EQ(r.replies[0].adaptive->step_s, 3) << "the step is always the config's";
  EXPECT_EQ(r.replies[0].window, Window::ofSeconds(12)) << "it starts at its longest";
  EXPECT_EQ(session.estimator(EstimatorKind::FgoTc)->window(), Window::ofSeconds(12));
  EXPECT_FALSE(session.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoLc)].adaptive);
}

TEST(ControlDesk, AdaptiveWithBadBoundsIsRefusedNamingTheRuleAndChangesNothing) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  const auto refused = [&](double min_s, double max_s, std::uint64_t id) {
    const ControlResponse r = desk.answer(setAdaptive(canyon_v1_ESTIMATOR_FGO_TC, min_s, max_s, id), &session, kServed);
    EXPECT_TRUE(r.refusal.has_value());
    EXPECT_EQ(r.replies.size(), 1u);
    EXPECT_FALSE(r.replies[0].ok);
    EXPECT_FALSE(r.replies[0].adaptive);
    EXPECT_EQ(r.replies[0].window, Window::ofSeconds(30.0)) << "the reply says what is still in force";
    EXPECT_EQ(r.replies[0].reason, r.refusal ? r.refusal->reason : "");
    return r.replies[0].reason;
  };
  EXPECT_NE(refused(20, 10, 1).find("adaptive window: max_s 10 must be a number of seconds >= min_s 20"),
            std::string::npos);
  EXPECT_NE(refused(1.5, 10, 2).find("recent_s 2 must be positive and below min_s 1.5"), std::string::npos);
  EXPECT_NE(refused(-4, 10, 3).find("min_s -4 must be a positive number"), std::string::npos);
  EXPECT_NE(refused(5, std::numeric_limits<double>::infinity(), 4).find("max_s inf"), std::string::npos);
  EXPECT_EQ(session.estimator(EstimatorKind::FgoTc)->window(), Window::ofSeconds(30));
  EXPECT_FALSE(session.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoTc)].adaptive);
  const ControlResponse ekf = desk.answer(setAdaptive(canyon_v1_ESTIMATOR_EKF_LC, 5, 30, 5), &session, kServed);
  EXPECT_FALSE(ekf.replies[0].ok);
  EXPECT_NE(ekf.replies[0].reason.find("ekf-lc is a filter"), std::string::npos) << ekf.replies[0].reason;
}

TEST(ControlDesk, BatchTravelsAsTheFlagNotAsAWindowS) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  ControlRequest batch = setWindow(canyon_v1_ESTIMATOR_FGO_LC, 0, 1);
  batch.batch = true;
  const ControlResponse r = desk.answer(batch, &session, kServed);
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_TRUE(r.replies[0].ok);
  EXPECT_EQ(r.replies[0].window, Window::batch());
  EXPECT_EQ(session.window(EstimatorKind::FgoLc), Window::batch());
}

TEST(ControlDesk, GetWindowOfAllAnswersForEachEstimator) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  ASSERT_TRUE(desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 5, 1), &session, kServed).replies[0].ok);
  const ControlResponse r = desk.answer(request(canyon_v1_COMMAND_GET_WINDOW, canyon_v1_ESTIMATOR_ALL, 2), &session, kServed);
  ASSERT_EQ(r.replies.size(), 4u);
  const std::uint8_t codes[] = {canyon_v1_ESTIMATOR_EKF_LC, canyon_v1_ESTIMATOR_EKF_TC, canyon_v1_ESTIMATOR_FGO_LC,
                                canyon_v1_ESTIMATOR_FGO_TC};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(r.replies[i].estimator, codes[i]);
    EXPECT_TRUE(r.replies[i].ok);
    EXPECT_TRUE(r.replies[i].enabled);
  }
  EXPECT_EQ(r.replies[2].window, Window::ofSeconds(30.0)) << "fgo-lc kept its window";
  EXPECT_EQ(r.replies[3].window, Window::ofSeconds(5.0)) << "fgo-tc has the new one";
}

TEST(ControlDesk, MalformedRequestsAreRefusedWithTheirCodeAndChangeNothing) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  ControlRequest no_vehicle = setWindow(canyon_v1_ESTIMATOR_FGO_TC, 5, 1);
  no_vehicle.vehicle_id.clear();
  const ControlResponse empty = desk.answer(no_vehicle, nullptr, kServed);
  ASSERT_TRUE(empty.refusal.has_value());
  EXPECT_EQ(empty.refusal->code, RefusalCode::BadVehicleId);

  const ControlResponse command = desk.answer(request(9, canyon_v1_ESTIMATOR_ALL, 2), &session, kServed);
  ASSERT_TRUE(command.refusal.has_value());
  EXPECT_EQ(command.refusal->code, RefusalCode::UnknownCode);
  EXPECT_NE(command.refusal->reason.find("command code 9"), std::string::npos) << command.refusal->reason;

  const ControlResponse estimator = desk.answer(request(canyon_v1_COMMAND_GET_WINDOW, 7, 3), &session, kServed);
  ASSERT_TRUE(estimator.refusal.has_value());
  EXPECT_EQ(estimator.refusal->code, RefusalCode::UnknownCode);

  const ControlResponse nan = desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, std::nan(""), 4), &session, kServed);
  ASSERT_TRUE(nan.refusal.has_value());
  EXPECT_EQ(nan.refusal->code, RefusalCode::InvalidValue);
  ASSERT_EQ(nan.replies.size(), 1u);
  EXPECT_FALSE(nan.replies[0].ok);
  EXPECT_EQ(nan.replies[0].reason, nan.refusal->reason);
  EXPECT_EQ(nan.replies[0].window, Window::ofSeconds(30.0)) << "a known vehicle's refusal still says what is in force";
  EXPECT_EQ(session.window(EstimatorKind::FgoTc), Window::ofSeconds(30.0));
}

TEST(ControlDesk, AnUnknownVehicleIsRefusedNamingTheVehiclesServed) {
  ControlDesk desk;
  ControlRequest other = request(canyon_v1_COMMAND_GET_WINDOW, canyon_v1_ESTIMATOR_ALL);
  other.vehicle_id = "bus";
  const ControlResponse r = desk.answer(other, nullptr, {"car", "van"});
  ASSERT_TRUE(r.refusal.has_value());
  EXPECT_EQ(r.refusal->code, RefusalCode::BadVehicleId);
  EXPECT_NE(r.refusal->reason.find("unknown vehicle 'bus' (this server serves: car, van)"), std::string::npos)
      << r.refusal->reason;
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_FALSE(r.replies[0].ok);
  const ControlResponse none = desk.answer(request(canyon_v1_COMMAND_GET_WINDOW, canyon_v1_ESTIMATOR_ALL, 2), nullptr, {});
  ASSERT_TRUE(none.refusal.has_value());
  EXPECT_NE(none.refusal->reason.find("this server serves: none yet"), std::string::npos) << none.refusal->reason;
}

TEST(ControlDesk, ASessionRefusalIsAnInvalidValueWithTheSessionsReason) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  const ControlResponse r = desk.answer(setWindow(canyon_v1_ESTIMATOR_EKF_TC, 5, 1), &session, kServed);
  ASSERT_TRUE(r.refusal.has_value());
  EXPECT_EQ(r.refusal->code, RefusalCode::InvalidValue);
  EXPECT_NE(r.refusal->reason.find("ekf-tc is a filter"), std::string::npos) << r.refusal->reason;
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_FALSE(r.replies[0].ok);
}

TEST(ControlDesk, ARepeatIsAnsweredFromMemoryAndNotExecutedAgain) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  const ControlResponse first = desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 5, 1), &session, kServed);
  // Another client changes the window in between: the repeat must not set 5 s again.
  ASSERT_TRUE(desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 8, 1, "ctl-2"), &session, kServed).replies[0].ok);
  const ControlResponse again = desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 5, 1), &session, kServed);
  EXPECT_TRUE(again.repeated);
  ASSERT_EQ(again.replies.size(), 1u);
  EXPECT_EQ(again.replies[0].window, first.replies[0].window);
  EXPECT_EQ(session.window(EstimatorKind::FgoTc), Window::ofSeconds(8.0));
  // A new request id from the same client is executed.
  const ControlResponse next = desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 5, 2), &session, kServed);
  EXPECT_FALSE(next.repeated);
  EXPECT_EQ(session.window(EstimatorKind::FgoTc), Window::ofSeconds(5.0));
}

TEST(ControlDesk, TheLeastRecentlyUsedClientIsForgottenFirst) {
  VehicleSession session("car", defaults());
  ControlDesk desk(2);
  desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 1, 1, "a"), &session, kServed);
  desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 2, 1, "b"), &session, kServed);
  EXPECT_TRUE(desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 1, 1, "a"), &session, kServed).repeated);  // a: used
  desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 3, 1, "c"), &session, kServed);  // b leaves
  EXPECT_EQ(desk.rememberedClients(), 2u);
  EXPECT_TRUE(desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 1, 1, "a"), &session, kServed).repeated);
  EXPECT_FALSE(desk.answer(setWindow(canyon_v1_ESTIMATOR_FGO_TC, 2, 1, "b"), &session, kServed).repeated);
  EXPECT_EQ(session.window(EstimatorKind::FgoTc), Window::ofSeconds(2.0)) << "b's request was executed again";
}

// (That the reply carries the newest processed epoch is checked over DDS: replay --resume in
// eval.dds_loop_equals_offline starts after it.)
TEST(ControlDesk, GetProgressIsOneReplyForAllAndChangesNothing) {
  VehicleSession session("car", defaults());
  ControlDesk desk;
  const ControlResponse r =
      desk.answer(request(canyon_v1_COMMAND_GET_PROGRESS, canyon_v1_ESTIMATOR_ALL), &session, kServed);
  ASSERT_EQ(r.replies.size(), 1u);
  EXPECT_TRUE(r.replies[0].ok);
  EXPECT_EQ(r.replies[0].estimator, canyon_v1_ESTIMATOR_ALL);
  EXPECT_EQ(session.window(EstimatorKind::FgoTc), Window::ofSeconds(30.0));
}

}  // namespace
}  // namespace canyon

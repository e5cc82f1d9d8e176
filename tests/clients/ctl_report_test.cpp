// What canyon-ctl prints, without DDS: an EKF has no window ("-", JSON nulls), a batch window is
// "batch" in the table's column, seconds are in their shortest form, and a server that serves no
// vehicle yet gets a line of its own instead of an empty vehicle table.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "clients/ctl/ctl_report.h"
#include "clients/ctl/window_argument.h"
#include "solver/window.h"

namespace canyon {
namespace {

StatusView vehicleStatus() {
  StatusView s;
  s.vehicle_id = "car9";
  s.server_id = "srv";
  EstimatorStatusView ekf;
  ekf.estimator = "ekf-tc";
  ekf.enabled = true;
  EstimatorStatusView fgo;
  fgo.estimator = "fgo-lc";
  fgo.enabled = true;
  fgo.window = Window::batch();
  EstimatorStatusView huge;
  huge.estimator = "fgo-tc";
  huge.enabled = true;
  huge.window = Window::ofSeconds(1e9);
  s.estimators = {ekf, fgo, huge};
  return s;
}

std::string rowOf(const std::string& table, const std::string& estimator) {
  const auto at = table.find("  " + estimator + " ");
  if (at == std::string::npos) return "";
  return table.substr(at, table.find('\n', at) - at);
}

TEST(CtlReport, StatusTableShowsNoWindowForAFilterAndBatchAsBatch) {
  const std::string table = statusTable({vehicleStatus()}, "all");
  const std::string ekf = rowOf(table, "ekf-tc");
  ASSERT_FALSE(ekf.empty()) << table;
  EXPECT_NE(ekf.find(" - "), std::string::npos) << ekf;
  EXPECT_EQ(ekf.find(" 0 s"), std::string::npos) << ekf;
  EXPECT_NE(rowOf(table, "fgo-lc").find("batch"), std::string::npos) << table;
  const std::string huge = rowOf(table, "fgo-tc");
  EXPECT_NE(huge.find("1e+09 s"), std::string::npos) << huge;
  // The window stays in its column: every estimator row is as long as the header's columns.
  EXPECT_EQ(huge.size(), ekf.size()) << table;
}

TEST(CtlReport, StatusJsonGivesAFilterNullWindowAndBatch) {
  const std::string json = statusJson({vehicleStatus()}, "all");
  EXPECT_NE(json.find("\"estimator\":\"ekf-tc\",\"enabled\":true,\"window_s\":null,\"batch\":null"), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"estimator\":\"fgo-lc\",\"enabled\":true,\"window_s\":null,\"batch\":true"), std::string::npos)
      << json;
}

TEST(CtlReport, StatusGivesWallAndCpuTimePerUpdateAsP50P99AndMax) {
  StatusView s = vehicleStatus();
  EstimatorStatusView& fgo = s.estimators[2];
  fgo.latency_p50_us = 150.5;
  fgo.latency_p99_us = 900.25;
  fgo.latency_max_us = 1500.5;
  fgo.cpu_p50_us = 120.25;
  fgo.cpu_p99_us = 800.5;
  fgo.cpu_max_us = 1200.75;
  const std::string row = rowOf(statusTable({s}, "all"), "fgo-tc");
  EXPECT_NE(row.find("150.5      900.2     1500.5      120.2      800.5     1200.8"), std::string::npos) << row;
  const std::string json = statusJson({s}, "fgo-tc");
  EXPECT_NE(json.find("\"latency_p50_us\":150.5,\"latency_p99_us\":900.25,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"latency_max_us\":1500.5,\"cpu_p50_us\":120.25,\"cpu_p99_us\":800.5,\"cpu_max_us\":1200.75}"),
            std::string::npos)
      << json;
}

// ekf-lc runs the strapdown INS and is aligned, ekf-tc runs it and is not yet, fgo-lc has none.
StatusView insStatus() {
  StatusView s = vehicleStatus();
  EstimatorStatusView aligned;
  aligned.estimator = "ekf-lc";
  aligned.enabled = true;
  aligned.strapdown = true;
  aligned.aligned_since_ns = 1'325'000'012'500'000'000;
  s.estimators[0].strapdown = true;  // ekf-tc, not aligned
  s.estimators.push_back(aligned);
  return s;
}

TEST(CtlReport, StatusTableSaysPerEstimatorWhetherItsInsIsAlignedAndSinceWhen) {
  const std::string table = statusTable({insStatus()}, "all");
  EXPECT_NE(table.find("INS aligned"), std::string::npos) << table;
  const std::string aligned = rowOf(table, "ekf-lc"), waiting = rowOf(table, "ekf-tc"), none = rowOf(table, "fgo-lc");
  EXPECT_NE(aligned.find("since 1325000012.500 s"), std::string::npos) << table;
  EXPECT_EQ(waiting.substr(waiting.size() - 4), "  no") << table;
  EXPECT_EQ(none.substr(none.size() - 3), "  -") << table;
}

TEST(CtlReport, StatusJsonSaysWhetherTheInsIsAligned) {
  const std::string json = statusJson({insStatus()}, "all");
  EXPECT_NE(json.find("\"ins\":{\"aligned\":true,\"aligned_since_ns\":1325000012500000000}"), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"ins\":{\"aligned\":false,\"aligned_since_ns\":null}"), std::string::npos) << json;
  EXPECT_NE(json.find("\"estimator\":\"fgo-lc\""), std::string::npos);
  EXPECT_NE(json.find("\"ins\":null"), std::string::npos) << json;
}

TEST(CtlReport, AServerWithoutVehiclesGetsALineOfItsOwn) {
  StatusView idle;
  idle.server_id = "srv";
  idle.uptime_s = 12.5;
  idle.seq = 7;
  const std::string table = statusTable({idle}, "all");
  EXPECT_NE(table.find("server srv  serves no vehicle yet  uptime 12.5 s"), std::string::npos) << table;
  EXPECT_EQ(table.find("input topic"), std::string::npos) << table;
}

// fgo-tc's window of 15 s was chosen by the adaptive policy within 5-30 s.
StatusView adaptiveStatus() {
  StatusView s = vehicleStatus();
  s.estimators[2].window = Window::ofSeconds(15);
  s.estimators[2].adaptive = AdaptiveBounds{5, 30};
  return s;
}

TEST(CtlReport, StatusTableShowsTheAdaptiveBoundsBesideTheWindowInForce) {
  const std::string table = statusTable({adaptiveStatus()}, "all");
  const std::string adaptive = rowOf(table, "fgo-tc"), fixed = rowOf(table, "fgo-lc");
  EXPECT_NE(adaptive.find(" 15 s (adaptive 5-30 s) "), std::string::npos) << table;
  EXPECT_EQ(fixed.find("adaptive"), std::string::npos) << table;
  EXPECT_EQ(adaptive.size(), fixed.size()) << "the window column widens for every row:\n" << table;
}

TEST(CtlReport, JsonGivesTheAdaptiveBoundsAndKeepsTheWindowKeys) {
  const std::string json = statusJson({adaptiveStatus()}, "all");
  EXPECT_NE(json.find("\"estimator\":\"fgo-tc\",\"enabled\":true,\"window_s\":15,\"batch\":false"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"adaptive\":{\"min_s\":5,\"max_s\":30},\"latency_max_us\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"ins\":null,\"adaptive\":null,"), std::string::npos) << "fixed windows: null\n" << json;

  ControlExchange exchange;
  exchange.result = ControlExchange::Result::Answered;
  exchange.request_id = 3;
  ControlAnswer answer;
  answer.estimator = "fgo-tc";
  answer.ok = true;
  answer.window = Window::ofSeconds(20);
  answer.enabled = true;
  answer.adaptive = AdaptiveBounds{4.5, 20};
  exchange.answers = {answer};
  const ControlTarget target{"car9", wire::Estimator::FgoTc};
  const std::string reply = controlJson("set-window", target, exchange);
  EXPECT_NE(reply.find("\"window_s\":20,\"batch\":false,\"enabled\":true,\"adaptive\":{\"min_s\":4.5,\"max_s\":20}"),
            std::string::npos)
      << reply;
  EXPECT_NE(controlTable("set-window", target, exchange).find("20 s (adaptive 4.5-20 s)"), std::string::npos);
}

TEST(CtlWindowArgument, AdaptiveTakesOptionalBoundsAndZeroAsksForTheServers) {
  const WindowRequest plain = parseWindowArgument("adaptive", std::nullopt, std::nullopt);
  ASSERT_TRUE(plain.adaptive);
  EXPECT_FALSE(plain.window);
  EXPECT_EQ(plain.adaptive->min_s, 0);
  EXPECT_EQ(plain.adaptive->max_s, 0);
  const WindowRequest bounded = parseWindowArgument("adaptive", 5.0, 30.0);
  ASSERT_TRUE(bounded.adaptive);
  EXPECT_EQ(bounded.adaptive->min_s, 5);
  EXPECT_EQ(bounded.adaptive->max_s, 30);
  EXPECT_EQ(parseWindowArgument("adaptive", std::nullopt, 12.0).adaptive->max_s, 12);
  const WindowRequest fixed = parseWindowArgument("10", std::nullopt, std::nullopt);
  EXPECT_EQ(fixed.window, Window::ofSeconds(10));
  EXPECT_FALSE(fixed.adaptive);
  EXPECT_EQ(parseWindowArgument("batch", std::nullopt, std::nullopt).window, Window::batch());
}

TEST(CtlWindowArgument, BoundsThatTheWireCannotCarryOrWithoutAdaptiveAreRefused) {
  const auto messageOf = [](const std::string& window, std::optional<double> min_s, std::optional<double> max_s) {
    try {
      parseWindowArgument(window, min_s, max_s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(messageOf("adaptive", 0.0, std::nullopt).find("--min 0: must be a positive number"), std::string::npos);
  EXPECT_NE(messageOf("adaptive", std::nullopt, -3.0).find("--max -3: must be a positive"), std::string::npos);
  EXPECT_NE(messageOf("adaptive", std::nan(""), std::nullopt).find("--min nan"), std::string::npos);
  EXPECT_NE(messageOf("10", 5.0, std::nullopt).find("bound an adaptive window only, not '10'"), std::string::npos);
  EXPECT_NE(messageOf("soon", std::nullopt, std::nullopt).find("not a window"), std::string::npos);
  // The rules of the bounds themselves (min < max, min above recent_s) are the server's: it knows
  // its recent_s, and its refusal names the rule.
  EXPECT_EQ(messageOf("adaptive", 30.0, 5.0), "accepted");
}

}  // namespace
}  // namespace canyon

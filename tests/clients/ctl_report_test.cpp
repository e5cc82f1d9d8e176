// What canyon-ctl prints, without DDS: an EKF has no window ("-", JSON nulls), a batch window is
// "batch" in the table's column, seconds are in their shortest form, and a server that serves no
// vehicle yet gets a line of its own instead of an empty vehicle table.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "clients/ctl/ctl_report.h"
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

}  // namespace
}  // namespace canyon

// Rows of a recording from the server's wire samples: what each field becomes, and which samples
// are refused with a reason. No DDS traffic.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "clients/record/wire_rows.h"
#include "idl/bounded_string.h"
#include "idl/owned_sample.h"

namespace canyon {
namespace {

constexpr double kDeg = 180.0 / M_PI;

OwnedSample<canyon_v1_Estimate> sampleEstimate(std::uint8_t estimator) {
  OwnedSample<canyon_v1_Estimate> s;
  copyBounded(s->vehicle_id, "car1");
  s->estimator = estimator;
  s->time_ns = 1'330'000'000'000'000'000;
  const Vec3 p = geodeticToEcef(Geodetic{22.3 / kDeg, 114.17 / kDeg, 10.0});
  for (int i = 0; i < 3; ++i) s->position[i] = p[i];
  s->latitude_deg = 22.3;
  s->longitude_deg = 114.17;
  s->height_m = 10.0;
  s->window_s = 10;
  for (int i = 0; i < 9; ++i) s->position_covariance[i] = i % 4 == 0 ? 2.0 : 0.1;
  return s;
}

TEST(WireRows, FgoEstimateCarriesItsWindowAndBatchBecomesInfinity) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_FGO_TC);
  EXPECT_EQ(estimateRow(*s).window, Window::ofSeconds(10.0));
  s->batch = true;
  EXPECT_EQ(estimateRow(*s).window, Window::batch());
}

TEST(WireRows, EstimateKeepsItsDegradedReasons) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_EKF_TC);
  EXPECT_EQ(estimateRow(*s).degraded_reasons, std::optional<std::uint32_t>(0));
  s->degraded = true;
  s->degraded_reasons = canyon_v1_DEGRADED_FEW_SATELLITES | canyon_v1_DEGRADED_CLOCK_JUMP;
  EXPECT_EQ(estimateRow(*s).degraded_reasons, std::optional<std::uint32_t>(17));
}

TEST(WireRows, EkfEstimateHasNoWindowWhateverTheWireSays) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_EKF_LC);
  s->window_s = 7;
  EXPECT_FALSE(estimateRow(*s).window.has_value());
}

TEST(WireRows, AnEstimateSaysWhetherTheAdaptivePolicyChoseItsWindowAFilterNever) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_FGO_LC);
  EXPECT_FALSE(estimateRow(*s).adaptive_window);
  s->adaptive_window = true;
  EXPECT_TRUE(estimateRow(*s).adaptive_window);
  auto ekf = sampleEstimate(canyon_v1_ESTIMATOR_EKF_TC);
  ekf->adaptive_window = true;
  EXPECT_FALSE(estimateRow(*ekf).adaptive_window) << "a filter has no window to choose";
}

TEST(WireRows, ClockMaskSelectsTheEstimatedClocks) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_EKF_TC);
  s->clock_mask = 0b0101;  // GPS, Galileo
  s->clock_bias_m[0] = 11;
  s->clock_bias_m[1] = 22;
  s->clock_bias_m[2] = 33;
  s->has_clock_drift = true;
  s->clock_drift_mps = 0.5;
  const RecordedEstimate row = estimateRow(*s);
  EXPECT_EQ(row.clock[0], 11.0);
  EXPECT_FALSE(row.clock[1].has_value());
  EXPECT_EQ(row.clock[2], 33.0);
  EXPECT_FALSE(row.clock[3].has_value());
  EXPECT_EQ(row.clock_drift, 0.5);
}

TEST(WireRows, NanCovarianceMeansNotComputedAndLeavesTheCellsEmpty) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_FGO_LC);
  s->position_covariance[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(estimateRow(*s).position_covariance.has_value());
}

TEST(WireRows, UnknownEstimatorCodeIsRefusedWithItsCode) {
  auto s = sampleEstimate(9);
  try {
    estimateRow(*s);
    FAIL() << "accepted estimator code 9";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("code 9"), std::string::npos) << e.what();
  }
}

TEST(WireRows, GeodeticFarFromEcefIsRefused) {
  auto s = sampleEstimate(canyon_v1_ESTIMATOR_FGO_TC);
  s->height_m += 5;
  EXPECT_THROW(estimateRow(*s), std::invalid_argument);
}

TEST(WireRows, LcResidualIsRotatedFromEnuToEcefAtTheGivenPosition) {
  OwnedSample<canyon_v1_Residuals> s;
  copyBounded(s->vehicle_id, "car1");
  s->estimator = canyon_v1_ESTIMATOR_EKF_LC;
  s->has_position_residual = true;
  s->position_residual_enu[2] = 2.0;  // straight up
  const Geodetic frame{22.3 / kDeg, 114.17 / kDeg, 0};
  ASSERT_TRUE(needsFrame(*s));
  const auto rows = residualRows(*s, frame);
  ASSERT_EQ(rows.size(), 3u);
  const Vec3 up = geodeticToEcef(Geodetic{frame.latitude, frame.longitude, 1.0}) - geodeticToEcef(frame);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_FALSE(rows[axis].system.has_value());
    EXPECT_EQ(rows[axis].prn, axis);
    EXPECT_NEAR(rows[axis].residual, 2.0 * up[axis], 1e-6);
  }
}

TEST(WireRows, TcResidualsGiveOneRowPerSatelliteWithSigma) {
  OwnedSample<canyon_v1_Residuals> s;
  copyBounded(s->vehicle_id, "car1");
  s->estimator = canyon_v1_ESTIMATOR_FGO_TC;
  allocateSequence(s->satellites, 2);
  s->satellites._buffer[0] = {canyon_v1_SYSTEM_GALILEO, 11, 0.75, 2.0};
  s->satellites._buffer[1] = {canyon_v1_SYSTEM_GPS, 3, -1.25, 0.0};  // no sigma on the wire
  EXPECT_FALSE(needsFrame(*s));
  const auto rows = residualRows(*s, Geodetic{});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].system, GnssSystem::Galileo);
  EXPECT_EQ(rows[0].prn, 11);
  EXPECT_EQ(rows[0].residual, 0.75);
  EXPECT_EQ(rows[0].sigma, 2.0);
  EXPECT_FALSE(rows[1].sigma.has_value());
}

TEST(WireRows, FinalStateIsAFinalRowWithoutCovarianceAndWithTheGivenWindow) {
  OwnedSample<canyon_v1_FinalState> s;
  copyBounded(s->vehicle_id, "car1");
  s->estimator = canyon_v1_ESTIMATOR_FGO_LC;
  s->time_ns = 5;
  s->state.position[0] = 6.4e6;
  s->state.position_variance[0] = 3;
  const RecordedEstimate row = finalStateRow(*s, Window::ofSeconds(20));
  EXPECT_EQ(row.kind, EstimateRowKind::Final);
  EXPECT_EQ(row.window, Window::ofSeconds(20));
  EXPECT_FALSE(row.position_covariance.has_value());
  EXPECT_FALSE(row.clock_drift.has_value());  // LC: no clocks
  s->estimator = canyon_v1_ESTIMATOR_EKF_LC;  // an EKF has no final states
  EXPECT_THROW(finalStateRow(*s, Window::ofSeconds(0)), std::invalid_argument);
}

TEST(WireRows, StatusGivesOneRowPerEstimatorWithRejectedSummedOverTopics) {
  OwnedSample<canyon_v1_Status> s;
  copyBounded(s->vehicle_id, "car1");
  s->time_ns = 77;
  s->memory_bytes = 1234;
  allocateSequence(s->estimators, 2);
  s->estimators._buffer[0].estimator = canyon_v1_ESTIMATOR_EKF_TC;
  s->estimators._buffer[0].window_s = 3;  // ignored for an EKF
  s->estimators._buffer[1].estimator = canyon_v1_ESTIMATOR_FGO_TC;
  s->estimators._buffer[1].batch = true;
  s->estimators._buffer[1].states = 40;
  s->imu = {100, 1, 0};
  s->pseudorange_epoch = {10, 2, 0};
  s->position_fix = {5, 3, 0};
  const auto rows = statusRows(*s);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[0].window.has_value());
  EXPECT_EQ(rows[1].window, Window::batch());
  EXPECT_EQ(rows[1].states, 40u);
  EXPECT_EQ(rows[1].rejected, 6u);
  EXPECT_EQ(rows[1].received_imu, 100u);
  EXPECT_EQ(rows[1].memory_bytes, 1234u);
}

}  // namespace
}  // namespace canyon

#include "solver/core/estimator_options.h"

#include <gtest/gtest.h>

#include <cmath>

namespace canyon {
namespace {

TEST(EstimatorOptions, BundledConfigEqualsTheBuiltInDefaults) {
  const EstimatorOptions file = loadEstimatorOptions(std::string(CANYON_CONFIG_DIR) + "/canyon.yaml");
  const EstimatorOptions d;
  EXPECT_EQ(file.process.position_sigma, d.process.position_sigma);
  EXPECT_EQ(file.process.ins_velocity_sigma, d.process.ins_velocity_sigma);
  EXPECT_EQ(file.gnss.s_uere, d.gnss.s_uere);
  EXPECT_EQ(file.gnss.pseudorange.A, d.gnss.pseudorange.A);
  EXPECT_NEAR(file.gnss.pseudorange.min_elevation, d.gnss.pseudorange.min_elevation, 1e-15);
  EXPECT_TRUE(std::isinf(file.smoother.window_s));
  EXPECT_EQ(file.smoother.max_iterations, d.smoother.max_iterations);
  EXPECT_EQ(file.retention_s, d.retention_s);
}

TEST(EstimatorOptions, ValuesOverrideDefaults) {
  const EstimatorOptions o = parseEstimatorOptions(
      "smoother: {window: 30, linear_solver: qr}\ngnss: {pseudorange_loss: {kind: huber, scale: 2}}\n", "test");
  EXPECT_EQ(o.smoother.window_s, 30.0);
  EXPECT_EQ(o.smoother.linear_solver, LinearSolverKind::QR);
  EXPECT_EQ(o.gnss.pseudorange_loss.kind, LossKind::Huber);
  EXPECT_EQ(o.gnss.pseudorange_loss.scale, 2.0);
}

TEST(EstimatorOptions, BadInputNamesTheKeyAndReason) {
  auto message = [](const std::string& yaml) {
    try {
      parseEstimatorOptions(yaml, "cfg.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("process: {position_sigmaa: 1}"), "cfg.yaml: process.position_sigmaa: unknown key");
  EXPECT_EQ(message("process: {position_sigma: -1}"), "cfg.yaml: process.position_sigma: must be positive");
  EXPECT_EQ(message("process: {position_sigma: abc}"), "cfg.yaml: process.position_sigma: must be a number");
  EXPECT_EQ(message("smoother: {window: -3}"),
            "cfg.yaml: smoother.window: must be a number of seconds >= 0 or \"batch\"");
  EXPECT_EQ(message("gnss: {pseudorange_loss: {kind: tukey}}"),
            "cfg.yaml: gnss.pseudorange_loss.kind: must be none, huber or cauchy");
  EXPECT_NE(message("smoother: [1, 2"), "accepted");
}

}  // namespace
}  // namespace canyon

// Server configuration: the bundled config/server.yaml documents exactly the built-in defaults;
// bad files and overrides are refused with the file, the key and the reason.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "server/server_options.h"

namespace canyon {
namespace {

const std::string kConfigDir = CANYON_CONFIG_DIR;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ServerOptions, BundledServerConfigHoldsTheBuiltInDefaults) {
  const ServerOptions file = loadServerOptions(kConfigDir + "/server.yaml");
  const ServerOptions defaults;
  EXPECT_EQ(describeServerOptions(file), describeServerOptions(defaults));
  EXPECT_EQ(file.estimators.size(), 4u);
}

TEST(ServerOptions, UnknownKeysWrongTypesAndRangesNameFileAndKey) {
  EXPECT_NE(errorOf([] { parseServerOptions("domian: 3\n", "s.yaml", ""); }).find("s.yaml: domian: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseServerOptions("domain: 300\n", "s.yaml", ""); }).find("domain: must be in 0..232"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseServerOptions("alignment: {imu_hold_s: -1}\n", "s.yaml", ""); })
                .find("alignment.imu_hold_s: must be a positive number"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseServerOptions("estimators: [ekf-lc, fgo-xx]\n", "s.yaml", ""); })
                .find("unknown estimator 'fgo-xx'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseServerOptions("max_vehicles: zero\n", "s.yaml", ""); }).find("must be an integer"),
            std::string::npos);
}

TEST(ServerOptions, RelativeEstimatorConfigIsReadFromTheConfigsDirectory) {
  const ServerOptions o = parseServerOptions("estimator_config: canyon.yaml\n", "server.yaml", kConfigDir);
  EXPECT_EQ(std::filesystem::path(o.estimator_config), std::filesystem::path(kConfigDir) / "canyon.yaml");
  EXPECT_TRUE(o.estimator.smoother.window.isBatch()) << "canyon.yaml says batch";
}

TEST(ServerOptions, OverridesSetSingleEstimatorKeysWithTheEstimatorConfigsChecks) {
  const EstimatorOptions o =
      loadEstimatorOptionsWithOverrides(kConfigDir + "/canyon.yaml", {"gnss.s_uere=5", "smoother.window=30"});
  EXPECT_EQ(o.gnss.s_uere, 5.0);
  EXPECT_EQ(o.smoother.window, Window::ofSeconds(30));
  const EstimatorOptions from_defaults = loadEstimatorOptionsWithOverrides("", {"retention_s=60"});
  EXPECT_EQ(from_defaults.retention_s, 60.0);
  EXPECT_NE(errorOf([] { loadEstimatorOptionsWithOverrides("", {"gnss.s_uerr=5"}); }).find("s_uerr"),
            std::string::npos);
  EXPECT_NE(errorOf([] { loadEstimatorOptionsWithOverrides("", {"gnss.s_uere"}); }).find("expected KEY=VALUE"),
            std::string::npos);
}

TEST(ServerOptions, AnAdaptiveWindowStartsTheFactorGraphsAdaptiveAtItsLongest) {
  const EstimatorConfig c = loadEstimatorConfigWithOverrides(
      kConfigDir + "/canyon.yaml", {"smoother.window=adaptive", "smoother.adaptive_window.max_s=20"});
  EXPECT_TRUE(c.window.adaptive);
  EXPECT_EQ(c.window.adaptive_window.max_s, 20);
  EXPECT_EQ(c.window.adaptive_window.min_s, 5) << "canyon.yaml's";
  EXPECT_EQ(c.estimator.smoother.window, Window::ofSeconds(20)) << "the estimator options start at max_s";
  EXPECT_FALSE(loadEstimatorConfigWithOverrides(kConfigDir + "/canyon.yaml", {"gnss.s_uere=5"}).window.adaptive);
  EXPECT_NE(errorOf([] {
              loadEstimatorConfigWithOverrides("", {"smoother.window=adaptive", "smoother.adaptive_window.min_s=1"});
            }).find("recent_s 2 must be positive and below min_s 1"),
            std::string::npos);
}

TEST(ServerOptions, WindowTextIsSecondsOrBatch) {
  EXPECT_EQ(Window::parse("30"), Window::ofSeconds(30));
  EXPECT_EQ(Window::parse("30").seconds(), 30.0);
  EXPECT_TRUE(Window::parse("batch").isBatch());
  EXPECT_TRUE(std::isinf(Window::parse("batch").seconds()));
  EXPECT_THROW(Window::parse("-1"), std::invalid_argument);
  EXPECT_THROW(Window::parse("30s"), std::invalid_argument);
  EXPECT_THROW(Window::parse("nan"), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

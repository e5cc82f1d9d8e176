// The smoother backend and the incremental smoother's options come from the config: keys parse
// with their defaults, bad values are refused naming the key, and makeSmoother builds the
// backend asked for.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <stdexcept>

#include "solver/estimation/smoother_factory.h"
#include "solver/estimation/window_smoother.h"
#include "solver/incremental/incremental_smoother.h"

namespace canyon {
namespace {

TEST(IncrementalOptions, DefaultBackendIsTheIncrementalSmoother) {
  const EstimatorOptions o;
  EXPECT_EQ(o.smoother.backend, SmootherBackend::Incremental);
  EXPECT_NE(dynamic_cast<IncrementalSmoother*>(makeSmoother(o).get()), nullptr);
}

TEST(IncrementalOptions, BackendAndIncrementalKeysParse) {
  const EstimatorOptions o = parseEstimatorOptions(
      "smoother:\n  backend: reference\n  relinearize_threshold: 0.25\n  refactor_every: 40\n"
      "  wildfire_threshold: 0\n  reweight_tolerance: 1.0e-3\n",
      "test.yaml");
  EXPECT_EQ(o.smoother.backend, SmootherBackend::Reference);
  EXPECT_DOUBLE_EQ(o.smoother.relinearize_threshold, 0.25);
  EXPECT_EQ(o.smoother.refactor_every, 40);
  EXPECT_DOUBLE_EQ(o.smoother.wildfire_threshold, 0.0);
  EXPECT_DOUBLE_EQ(o.smoother.reweight_tolerance, 1e-3);
  EXPECT_NE(dynamic_cast<WindowSmoother*>(makeSmoother(o).get()), nullptr);
  EXPECT_EQ(parseEstimatorOptions("smoother: {backend: incremental}", "t").smoother.backend, SmootherBackend::Incremental);
}

TEST(IncrementalOptions, BadValuesAreRefusedNamingTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      parseEstimatorOptions(yaml, "bad.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("smoother: {backend: ceres}").find("smoother.backend"), std::string::npos);
  EXPECT_NE(message("smoother: {relinearize_threshold: 0}").find("smoother.relinearize_threshold"), std::string::npos);
  EXPECT_NE(message("smoother: {refactor_every: 0}").find("smoother.refactor_every"), std::string::npos);
  EXPECT_NE(message("smoother: {wildfire_threshold: -1}").find("smoother.wildfire_threshold"), std::string::npos);
}

TEST(IncrementalOptions, TheSmootherRefusesInconsistentOptions) {
  SmootherOptions o;
  o.relinearize_threshold = 0;
  EXPECT_THROW(IncrementalSmoother{o}, std::invalid_argument);
  // A negative window cannot even be written into the options.
  EXPECT_THROW(o.window = Window::ofSeconds(-1), std::invalid_argument);
}

}  // namespace
}  // namespace canyon

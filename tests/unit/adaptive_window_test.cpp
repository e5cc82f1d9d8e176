// The adaptive window policy on constructed residual sequences: N(0, 1) whitened residuals keep
// the longest window; a step to biased residuals (entering a canyon) shrinks it to the shortest;
// as the biased regime fills the older part it grows back; leaving the canyon shrinks it again;
// the window stays within [min_s, max_s] throughout; and bad bounds are refused by name, in code
// and in the config file (smoother.window: adaptive, smoother.adaptive_window).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include <set>

#include "solver/estimation/adaptive_window.h"
#include "solver/estimation/window_config.h"

namespace canyon {
namespace {

constexpr int kSatellites = 12;

// One epoch a second: kSatellites residuals, N(bias, sigma) in sigma units.
class ResidualStream {
 public:
  explicit ResidualStream(unsigned seed) : rng_(seed) {}
  std::vector<double> epoch(double bias, double sigma) {
    std::normal_distribution<double> n(bias, sigma);
    std::vector<double> z(kSatellites);
    for (double& v : z) v = n(rng_);
    return z;
  }

 private:
  std::mt19937 rng_;
};

GpsNanos second(int s) { return GpsNanos{s} * kNanosPerSecond; }

TEST(AdaptiveWindow, ConsistentResidualsKeepTheLongestWindow) {
  AdaptiveWindow policy(AdaptiveWindowOptions{});
  ResidualStream stream(1);
  int shorter = 0;
  for (int t = 0; t < 300; ++t)
    if (policy.addEpoch(second(t), stream.epoch(0, 1)).seconds() < 30) ++shorter;
  // At a false alarm of 1e-3 per candidate a few short dips are allowed, not a habit.
  EXPECT_LE(shorter, 6);
  EXPECT_EQ(policy.window(), Window::ofSeconds(30));
}

TEST(AdaptiveWindow, ShrinksOnAStepOfBiasedResidualsAndGrowsBack) {
  AdaptiveWindowOptions o;  // 5-30 s in steps of 5, the newest 2 s tested
  AdaptiveWindow policy(o);
  ResidualStream stream(2);
  for (int t = 0; t < 60; ++t) policy.addEpoch(second(t), stream.epoch(0, 1));
  ASSERT_EQ(policy.window(), Window::ofSeconds(30));
  // Entering the canyon: NLOS delays of several sigma on part of the satellites.
  std::vector<double> windows;
  for (int t = 60; t < 160; ++t) {
    std::vector<double> z = stream.epoch(0, 1);
    for (int i = 0; i < 4; ++i) z[i] += 6;
    windows.push_back(policy.addEpoch(second(t), z).seconds());
  }
  // Within the newest recent_s of the step the window is the shortest.
  EXPECT_EQ(windows[1], 5) << "one epoch into the canyon";
  EXPECT_EQ(windows[2], 5);
  // It grows back once the older part is all canyon, to the longest after max_s.
  EXPECT_GT(windows[20], 5);
  EXPECT_EQ(windows.back(), 30);
  // Leaving the canyon: the newest epochs disagree again (smaller residuals).
  policy.addEpoch(second(160), stream.epoch(0, 1));
  EXPECT_EQ(policy.addEpoch(second(161), stream.epoch(0, 1)).seconds(), 5);
}

TEST(AdaptiveWindow, StaysWithinItsBounds) {
  AdaptiveWindowOptions o;
  o.min_s = 8;
  o.max_s = 21;
  o.step_s = 4;  // candidates 21, 17, 13, 9 (above min_s), then the floor 8
  o.recent_s = 3;
  AdaptiveWindow policy(o);
  ResidualStream stream(3);
  EXPECT_EQ(policy.window(), Window::ofSeconds(21)) << "starts at its longest";
  for (int t = 0; t < 400; ++t) {
    // Regimes of random length and spread, and an epoch now and then wildly off.
    const double sigma = (t / 37) % 2 ? 4.0 : 1.0;
    std::vector<double> z = stream.epoch(0, sigma);
    if (t % 53 == 0) z[0] = 1e3;
    const double w = policy.addEpoch(second(t), z).seconds();
    ASSERT_GE(w, 8) << "t " << t;
    ASSERT_LE(w, 21) << "t " << t;
    ASSERT_TRUE(w == 21 || w == 17 || w == 13 || w == 9 || w == 8) << "t " << t << ": " << w;
  }
}

TEST(AdaptiveWindow, IgnoresEpochsOutOfOrderOrWithoutResiduals) {
  AdaptiveWindow policy(AdaptiveWindowOptions{});
  ResidualStream stream(4);
  for (int t = 0; t < 40; ++t) policy.addEpoch(second(t), stream.epoch(0, 1));
  // A biased epoch that is not newer, or has nothing finite, must not move the window.
  EXPECT_EQ(policy.addEpoch(second(39), std::vector<double>(kSatellites, 50.0)).seconds(), 30);
  EXPECT_EQ(policy.addEpoch(second(40), {std::nan(""), INFINITY}).seconds(), 30);
  EXPECT_EQ(policy.addEpoch(second(41), {}).seconds(), 30);
}

std::string refusal(const AdaptiveWindowOptions& o) {
  try {
    AdaptiveWindow policy(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AdaptiveWindow, RefusesBoundsThatCannotWork) {
  AdaptiveWindowOptions o;
  o.max_s = 3;  // below min_s 5
  EXPECT_NE(refusal(o).find("max_s 3"), std::string::npos) << refusal(o);
  o = {};
  o.recent_s = 5;  // nothing older left at the shortest window
  EXPECT_NE(refusal(o).find("recent_s 5"), std::string::npos) << refusal(o);
  o = {};
  o.min_s = std::nan("");
  EXPECT_NE(refusal(o).find("min_s"), std::string::npos) << refusal(o);
  o = {};
  o.false_alarm = 1;
  EXPECT_NE(refusal(o).find("false_alarm"), std::string::npos) << refusal(o);
  o = {};
  o.step_s = 0;
  EXPECT_NE(refusal(o).find("step_s"), std::string::npos) << refusal(o);
}

std::string configRefusal(const std::string& yaml) {
  try {
    parseEstimatorConfig(yaml, "cfg.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(WindowConfig, AnAdaptiveWindowStartsAtItsLongestAndTheRestGoesToTheEstimatorOptions) {
  const EstimatorConfig c = parseEstimatorConfig(
      "smoother: {window: adaptive, max_iterations: 3, adaptive_window: {min_s: 4, max_s: 20, step_s: 4}}\n", "cfg.yaml");
  EXPECT_TRUE(c.window.adaptive);
  EXPECT_EQ(c.window.adaptive_window.min_s, 4);
  EXPECT_EQ(c.window.adaptive_window.max_s, 20);
  EXPECT_EQ(c.window.adaptive_window.step_s, 4);
  EXPECT_EQ(c.estimator.smoother.window, Window::ofSeconds(20));
  EXPECT_EQ(c.estimator.smoother.max_iterations, 3);
  const EstimatorConfig fixed = parseEstimatorConfig("smoother: {window: 12}\n", "cfg.yaml");
  EXPECT_FALSE(fixed.window.adaptive);
  EXPECT_EQ(fixed.estimator.smoother.window, Window::ofSeconds(12));
}

TEST(WindowConfig, BadKeysAndBoundsAreRefusedByName) {
  EXPECT_EQ(configRefusal("smoother: {window: adaptive, adaptive_window: {min_s: 10, max_s: 5}}"),
            "cfg.yaml: smoother.adaptive_window: max_s 5 must be a number of seconds >= min_s 10");
  EXPECT_EQ(configRefusal("smoother: {adaptive_window: {recent_s: 6}}"),
            "cfg.yaml: smoother.adaptive_window: recent_s 6 must be positive and below min_s 5 (the shortest window "
            "needs an older part to test against)");
  EXPECT_EQ(configRefusal("smoother: {adaptive_window: {mins: 6}}"), "cfg.yaml: smoother.adaptive_window.mins: unknown key");
  EXPECT_EQ(configRefusal("smoother: {adaptive_window: {max_s: long}}"),
            "cfg.yaml: smoother.adaptive_window.max_s: must be a number");
  EXPECT_EQ(configRefusal("smoother: {adaptive_window: 3}"), "cfg.yaml: smoother.adaptive_window: must be a map");
  // The estimator options' own checks still apply to the rest.
  EXPECT_EQ(configRefusal("smoother: {window: adaptive, gnc_step: 1}"),
            "cfg.yaml: smoother.gnc_step: must be greater than 1");
}

TEST(WindowConfig, TheBundledConfigHoldsTheDefaults) {
  const std::string path = std::string(CANYON_CONFIG_DIR) + "/canyon.yaml";
  const EstimatorConfig c = loadEstimatorConfig(path);
  const AdaptiveWindowOptions d;
  EXPECT_FALSE(c.window.adaptive);
  EXPECT_EQ(c.window.adaptive_window.min_s, d.min_s);
  EXPECT_EQ(c.window.adaptive_window.max_s, d.max_s);
  EXPECT_EQ(c.window.adaptive_window.step_s, d.step_s);
  EXPECT_EQ(c.window.adaptive_window.recent_s, d.recent_s);
  EXPECT_EQ(c.window.adaptive_window.false_alarm, d.false_alarm);
  std::set<std::string> keys;
  for (const auto& kv : YAML::LoadFile(path)["smoother"]["adaptive_window"]) keys.insert(kv.first.as<std::string>());
  EXPECT_EQ(keys, (std::set<std::string>{"min_s", "max_s", "step_s", "recent_s", "false_alarm"}));
}

}  // namespace
}  // namespace canyon

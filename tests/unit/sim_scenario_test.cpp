// Scenario files of the simulator: the bundled scenario documents the defaults, and every bad
// input is an error that names the file and the key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

#include "clients/sim/scenario.h"
#include "clients/sim/scenario_fields.h"
#include "clients/sim/scenario_yaml.h"
#include "clients/sim/simulator.h"

namespace canyon {
namespace {

const std::string kBundled = std::string(CANYON_SCENARIO_DIR) + "/urban_canyon.yaml";

// The message of the runtime_error that parsing `text` throws ("" when it does not throw).
std::string parseError(const std::string& text) {
  try {
    parseScenario(text, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SimScenario, BundledScenarioGivesEveryKeyItsDefaultValue) {
  const ScenarioOptions loaded = loadScenario(kBundled);
  EXPECT_EQ(scenarioYaml(loaded), scenarioYaml(ScenarioOptions{}));

  const YAML::Node file = YAML::LoadFile(kBundled);
  ScenarioOptions defaults;
  for (const ScenarioField& f : scenarioFields(defaults)) {
    const auto dot = f.key.find('.');
    const YAML::Node node = dot == std::string::npos ? file[f.key] : file[f.key.substr(0, dot)][f.key.substr(dot + 1)];
    EXPECT_TRUE(node.IsDefined()) << f.key << " is missing from " << kBundled;
  }
}

TEST(SimScenario, WrittenScenarioReadsBackToTheSameValues) {
  ScenarioOptions o;
  o.seed = 18446744073709551615ull;
  o.drive.duration_s = 123.456789;
  o.city.buildings = false;
  o.imu.rate_hz = 200;
  o.signal.nlos_sigma_m = 0.1 + 0.2;  // not a short decimal
  o.output = "-";
  const ScenarioOptions back = parseScenario(scenarioYaml(o), "written.yaml");
  EXPECT_EQ(scenarioYaml(back), scenarioYaml(o));
  EXPECT_EQ(back.seed, o.seed);
  EXPECT_EQ(back.signal.nlos_sigma_m, o.signal.nlos_sigma_m);
  EXPECT_EQ(back.output, "-");
}

TEST(SimScenario, KeysLeftOutKeepTheirDefaults) {
  const ScenarioOptions o = parseScenario("drive:\n  duration_s: 60\n", "test.yaml");
  EXPECT_EQ(o.drive.duration_s, 60);
  EXPECT_EQ(o.drive.max_speed_mps, DriveOptions{}.max_speed_mps);
  EXPECT_EQ(o.imu.rate_hz, ImuOptions{}.rate_hz);
  EXPECT_EQ(scenarioYaml(parseScenario("", "empty.yaml")), scenarioYaml(ScenarioOptions{}));
}

TEST(SimScenario, UnknownKeyIsAnErrorNamingFileLineAndKey) {
  const std::string e = parseError("seed: 3\ndrive:\n  durration_s: 60\n");
  EXPECT_NE(e.find("test.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("drive.durration_s"), std::string::npos) << e;
  EXPECT_NE(parseError("colour: red\n").find("colour"), std::string::npos);
}

TEST(SimScenario, WrongTypeIsAnErrorNamingKeyAndValue) {
  const std::string e = parseError("imu:\n  rate_hz: fast\n");
  EXPECT_NE(e.find("imu.rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("fast"), std::string::npos) << e;
  EXPECT_NE(parseError("city:\n  buildings: maybe\n").find("city.buildings"), std::string::npos);
  EXPECT_NE(parseError("seed: -4\n").find("seed"), std::string::npos);
  EXPECT_NE(parseError("drive: 5\n").find("drive"), std::string::npos);
  EXPECT_NE(parseError("drive:\n  duration_s: [1, 2]\n").find("drive.duration_s"), std::string::npos);
}

TEST(SimScenario, InvalidValueIsAnErrorNamingKeyAndReason) {
  const std::string e = parseError("drive:\n  duration_s: -5\n");
  EXPECT_NE(e.find("drive.duration_s"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(parseError("signal:\n  nlos_probability: 1.5\n").find("signal.nlos_probability"), std::string::npos);
  EXPECT_NE(parseError("drive:\n  max_speed_mps: 5\n").find("drive.cruise_speed_min_mps"), std::string::npos);
  EXPECT_NE(parseError("gnss_rate_hz: nan\n").find("gnss_rate_hz"), std::string::npos);
}

TEST(SimScenario, StreetsTooShortForTheManoeuvresAreRejected) {
  // No room to stop between a turn and the next stop line.
  EXPECT_NE(parseError("city:\n  block_length_m: 35\n  street_width_max_m: 22\n").find("city.block_length_m"),
            std::string::npos);
  // No room for two turns.
  const std::string two_turns =
      parseError("city:\n  block_length_m: 30\n  street_width_max_m: 19\n  street_width_min_m: 16\n");
  EXPECT_NE(two_turns.find("city.block_length_m"), std::string::npos) << two_turns;
  EXPECT_NE(two_turns.find("two turns"), std::string::npos) << two_turns;
  EXPECT_NE(parseError("drive:\n  turn_length_m: 80\n").find("drive.turn_length_m"), std::string::npos);
}

TEST(SimScenario, SimulateRejectsInvalidOptionsNamingTheKey) {
  ScenarioOptions o;
  o.drive.duration_s = -1;
  try {
    simulate(o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("drive.duration_s"), std::string::npos) << e.what();
  }
  ScenarioOptions huge;
  huge.drive.area_half_size_m = 20000;
  huge.city.block_length_m = 30;
  huge.city.street_width_max_m = huge.city.street_width_min_m = 10;
  huge.drive.turn_length_m = 10;
  huge.city.lots_per_block_side = 20;
  EXPECT_THROW(validateScenario(huge), std::runtime_error);  // the city would not fit in memory
}

TEST(SimScenario, DuplicateKeyAndBadSyntaxAreErrors) {
  EXPECT_NE(parseError("seed: 1\nseed: 2\n").find("seed"), std::string::npos);
  EXPECT_NE(parseError("drive: {duration_s: 60\n").find("test.yaml"), std::string::npos);
  EXPECT_NE(parseError("- 1\n- 2\n").find("mapping"), std::string::npos);
}

TEST(SimScenario, MissingFileIsAnErrorNamingIt) {
  try {
    loadScenario("/nonexistent/scenario.yaml");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
}

TEST(SimScenario, SetScenarioValueParsesAndRejectsByKey) {
  ScenarioOptions o;
  setScenarioValue(o, "city.block_length_m", "150");
  setScenarioValue(o, "imu.enabled", "false");
  setScenarioValue(o, "seed", "42");
  EXPECT_EQ(o.city.block_length_m, 150);
  EXPECT_FALSE(o.imu.enabled);
  EXPECT_EQ(o.seed, 42u);
  EXPECT_THROW(setScenarioValue(o, "city.block_lenght_m", "150"), std::runtime_error);
  EXPECT_THROW(setScenarioValue(o, "drive.blocks_per_leg_max", "2.5"), std::runtime_error);
  EXPECT_THROW(setScenarioValue(o, "drive.duration_s", "1e999"), std::runtime_error);
}

}  // namespace
}  // namespace canyon

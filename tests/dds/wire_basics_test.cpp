// The small pieces of the wire layer: codes, bounded strings, loss counting, QoS presets, the
// bundled config and its lookup.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "idl/conversions/system_code.h"
#include "idl/dds_config.h"
#include "idl/loss_counter.h"
#include "idl/qos.h"

namespace canyon {
namespace {

TEST(WireCodes, EverySystemHasItsOwnCodeAndComesBack) {
  for (GnssSystem s : kAllSystems) {
    EXPECT_EQ(wire::systemFromCode(wire::systemCode(s)), s);
  }
  EXPECT_FALSE(wire::systemFromCode(kNumSystems).has_value());
  EXPECT_FALSE(wire::systemFromCode(255).has_value());
}

TEST(WireCodes, EstimatorNamesAndCodesRoundTrip) {
  // The contract keeps no list of estimators (the solver's kAllEstimators is the one): every code
  // of canyon.idl up to ESTIMATOR_FGO_TC is known and comes back through its name.
  for (std::uint8_t c = 0; c <= canyon_v1_ESTIMATOR_FGO_TC; ++c) {
    const auto e = wire::estimatorFromCode(c);
    ASSERT_TRUE(e.has_value()) << int(c);
    EXPECT_EQ(wire::code(*e), c);
    EXPECT_EQ(wire::estimatorFromName(wire::estimatorName(*e)), e);
  }
  EXPECT_EQ(wire::estimatorName(wire::Estimator::FgoTc), "fgo-tc");
  EXPECT_FALSE(wire::estimatorFromName("fgo").has_value());
  EXPECT_FALSE(wire::estimatorFromCode(canyon_v1_ESTIMATOR_FGO_TC + 1).has_value());
  EXPECT_FALSE(wire::estimatorFromCode(canyon_v1_ESTIMATOR_ALL).has_value());
}

TEST(WireCodes, CommandNamesAndCodesRoundTrip) {
  for (std::uint8_t c = 0; c <= canyon_v1_COMMAND_GET_PROGRESS; ++c) {
    const auto command = wire::commandFromCode(c);
    ASSERT_TRUE(command.has_value()) << int(c);
    EXPECT_EQ(wire::commandFromName(wire::commandName(*command)), command);
  }
  EXPECT_EQ(wire::commandFromName("set_window"), wire::Command::SetWindow);
  EXPECT_FALSE(wire::commandFromCode(canyon_v1_COMMAND_GET_PROGRESS + 1).has_value());
}

TEST(BoundedString, CopiesWhatFitsAndRefusesWhatDoesNot) {
  char id[5];
  EXPECT_TRUE(copyBounded(id, "abcd"));
  EXPECT_EQ(boundedView(id), "abcd");
  EXPECT_FALSE(copyBounded(id, "abcde"));
  EXPECT_EQ(boundedView(id), "");
  EXPECT_FALSE(copyBounded(id, std::string_view("a\0b", 3)));
  copyTruncated(id, "abcdefgh");
  EXPECT_EQ(boundedView(id), "abcd");
}

TEST(BoundedString, ViewNeverReadsPastAnUnterminatedArray) {
  char raw[4] = {'w', 'x', 'y', 'z'};
  EXPECT_EQ(boundedView(raw), "wxyz");
}

TEST(LossCounter, CountsGapsPerWriterAndVehicle) {
  LossCounter counter;
  EXPECT_EQ(counter.observe(1, "a", 0), 0u);
  EXPECT_EQ(counter.observe(1, "a", 1), 0u);
  EXPECT_EQ(counter.observe(1, "a", 4), 2u);  // 2 and 3 missing
  EXPECT_EQ(counter.observe(1, "b", 7), 0u);  // first of its own stream: baseline
  EXPECT_EQ(counter.observe(2, "a", 0), 0u);  // another writer, same vehicle
  EXPECT_EQ(counter.observe(1, "b", 8), 0u);
  EXPECT_EQ(counter.observe(1, "a", 3), 0u);  // late
  EXPECT_EQ(counter.received(), 7u);
  EXPECT_EQ(counter.lost(), 2u);
  EXPECT_EQ(counter.outOfOrder(), 1u);
  EXPECT_EQ(counter.streams(), 3u);
}

TEST(QosPresets, SensorTopicsAreReliableKeepAllBoundedAndBlocking) {
  QosOptions options;
  options.sensor_max_samples = 1234;
  options.max_blocking_time = std::chrono::milliseconds(250);
  const Qos qos = Qos::forProfile(QosProfile::Sensor, options);
  dds_reliability_kind_t reliability;
  dds_duration_t blocking = 0;
  ASSERT_TRUE(dds_qget_reliability(qos.get(), &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(blocking, DDS_MSECS(250));
  dds_history_kind_t history;
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(qos.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_ALL);
  int32_t max_samples = 0, max_instances = 0, per_instance = 0;
  ASSERT_TRUE(dds_qget_resource_limits(qos.get(), &max_samples, &max_instances, &per_instance));
  EXPECT_EQ(max_samples, 1234);
  EXPECT_EQ(per_instance, 1234);
  dds_durability_kind_t durability;
  ASSERT_TRUE(dds_qget_durability(qos.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_VOLATILE);
}

TEST(QosPresets, StatusIsTransientLocalKeepLastOne) {
  const Qos qos = Qos::forProfile(QosProfile::Status);
  dds_durability_kind_t durability;
  ASSERT_TRUE(dds_qget_durability(qos.get(), &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_history_kind_t history;
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(qos.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 1);
}

TEST(QosPresets, OutputStreamsKeepTheConfiguredDepth) {
  QosOptions options;
  options.stream_depth = 321;
  const Qos qos = Qos::forProfile(QosProfile::Stream, options);
  dds_history_kind_t history;
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(qos.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 321);
}

TEST(QosPresets, PartitionIsSetOnlyWhenGiven) {
  uint32_t n = 0;
  char** names = nullptr;
  const Qos plain = Qos::forProfile(QosProfile::Control);
  EXPECT_FALSE(dds_qget_partition(plain.get(), &n, &names));
  QosOptions options;
  options.partition = "fleet_a";
  const Qos split = Qos::forProfile(QosProfile::Control, options);
  ASSERT_TRUE(dds_qget_partition(split.get(), &n, &names));
  ASSERT_EQ(n, 1u);
  EXPECT_STREQ(names[0], "fleet_a");
  for (uint32_t i = 0; i < n; ++i) dds_free(names[i]);
  dds_free(names);
}

TEST(QosPresets, NonPositiveOptionsAreRefused) {
  QosOptions options;
  options.stream_depth = 0;
  EXPECT_THROW(Qos::forProfile(QosProfile::Stream, options), std::invalid_argument);
  options = QosOptions{};
  options.max_blocking_time = std::chrono::milliseconds(-1);
  EXPECT_THROW(Qos::forProfile(QosProfile::Sensor, options), std::invalid_argument);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(DdsConfig, TestsRunWithTheBundledLoopbackConfigOrAnExplicitOne) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr) << "the test main sets CYCLONEDDS_URI before any test";
  EXPECT_NE(std::string(uri), "");
  EXPECT_EQ(ensureDdsConfig(), std::string("DDS: using CYCLONEDDS_URI=") + uri);
}

TEST(DdsConfig, BundledConfigIsLoopbackOnlyUnicast) {
  const std::string xml = readFile(bundledDdsConfigPath());
  ASSERT_FALSE(xml.empty());
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\""), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_EQ(xml.find("autodetermine=\"true\""), std::string::npos);
}

TEST(DdsConfig, ExplicitConfigPathMustExist) {
  const char* before = std::getenv("CANYON_DDS_CONFIG");
  const std::string saved = before ? before : "";
  setenv("CANYON_DDS_CONFIG", "/nonexistent/canyon-dds.xml", 1);
  try {
    bundledDdsConfigPath();
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/canyon-dds.xml"), std::string::npos) << e.what();
  }
  if (before) {
    setenv("CANYON_DDS_CONFIG", saved.c_str(), 1);
  } else {
    unsetenv("CANYON_DDS_CONFIG");
  }
}

}  // namespace
}  // namespace canyon

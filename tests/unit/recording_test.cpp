// What must hold for recordings (docs/recording-format.md): what the writer writes reads back bit
// for bit; an offline run survives the trip through a recording with its Table 2 unchanged; every
// malformed row is rejected with file:line and the column at fault.
#include <gtest/gtest.h>

#include "solver/window.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "solver/estimation/attitude_estimate.h"
#include "solver/evaluation/comparison.h"
#include "solver/evaluation/recorded_runs.h"
#include "solver/evaluation/recording_reader.h"
#include "solver/evaluation/recording_writer.h"
#include "solver/log/csv_row.h"
#if __has_include("clients/sim/simulator.h")
#include "clients/sim/simulator.h"
#define CANYON_HAVE_SIM 1
#endif

namespace canyon {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system's temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            (std::string("canyon-recording-") + test->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string str() const { return path_.string(); }
  fs::path path() const { return path_; }

 private:
  fs::path path_;
};


Recording sampleRecording() {
  Recording r;
  RecordedEstimate full;
  full.vehicle_id = "car \"7\", left lane";  // quotes and a comma need CSV quoting
  full.estimator = EstimatorKind::FgoTc;
  full.kind = EstimateRowKind::Final;
  full.time = 1'325'000'000'123'456'789;
  full.position = Vec3(-2418201.123456789, 5385945.987654321, 2405224.0000000001);
  full.velocity = Vec3(0.1 + 0.2, -1e-300, 12.5);
  full.geodetic = ecefToGeodetic(full.position);
  full.clock = {123456.789, std::nullopt, std::nullopt, -98765.4321};
  full.clock_drift = 0.333333333333333314829616256247;
  Mat3 cov;
  cov << 4.0, 0.1, -0.2, 0.1, 9.0, 0.3, -0.2, 0.3, 16.0;
  full.position_covariance = cov;
  full.window = Window::batch();
  RecordedAttitude attitude;
  attitude.body_to_ecef = Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5000000000000001);
  attitude.attitude_variance = Vec3(1e-4, 2.5e-4, 0.1 + 0.2);
  attitude.gyro_bias = Vec3(1e-3, -2e-5, 7e-310);
  full.attitude = attitude;  // roll, pitch, yaw left to the writer; no gyro-bias variance
  r.estimates.push_back(full);

  RecordedEstimate bare;  // only what is required
  bare.vehicle_id = "v2";
  bare.estimator = EstimatorKind::EkfLc;
  bare.time = 0;
  bare.position = Vec3(1, 2, 6.4e6);
  r.estimates.push_back(bare);

  r.residuals.push_back({"v2", EstimatorKind::EkfTc, 5, GnssSystem::BeiDou, 34, -12.75, 3.5, 0.25});
  r.residuals.push_back({"v2", EstimatorKind::FgoLc, 5, std::nullopt, 2, 1e-17, std::nullopt, std::nullopt});

  RecordedStatus s;
  s.vehicle_id = "v2";
  s.time = 77;
  s.estimator = EstimatorKind::FgoLc;
  s.window = Window::ofSeconds(30.5);
  s.states = 31;
  s.received_imu = std::numeric_limits<std::uint64_t>::max();
  s.latency_p99_us = 1234.5;
  s.processing_s = 2.75;
  r.status.push_back(s);
  return r;
}

void expectSameGeodetic(const std::optional<Geodetic>& written, const std::optional<Geodetic>& read) {
  ASSERT_EQ(written.has_value(), read.has_value());
  if (!written) return;
  // The file holds degrees: radians -> degrees -> radians moves the last bit at most.
  EXPECT_NEAR(written->latitude, read->latitude, 1e-15);
  EXPECT_NEAR(written->longitude, read->longitude, 1e-15);
  EXPECT_EQ(written->height, read->height);
}

TEST(Recording, WriteThenReadGivesEveryValueBackBitForBit) {
  TempDir dir;
  const Recording written = sampleRecording();
  {
    RecordingWriter w(dir.str());
    w.write(written);
    w.close();
  }
  const Recording read = readRecording(dir.str());
  ASSERT_EQ(read.estimates.size(), 2u);
  ASSERT_EQ(read.residuals.size(), 2u);
  ASSERT_EQ(read.status.size(), 1u);

  const RecordedEstimate& a = written.estimates[0];
  const RecordedEstimate& b = read.estimates[0];
  EXPECT_EQ(b.vehicle_id, a.vehicle_id);
  EXPECT_EQ(b.estimator, a.estimator);
  EXPECT_EQ(b.kind, a.kind);
  EXPECT_EQ(b.time, a.time);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(b.position[i], a.position[i]);
    EXPECT_EQ((*b.velocity)[i], (*a.velocity)[i]);
  }
  expectSameGeodetic(a.geodetic, b.geodetic);
  EXPECT_EQ(b.clock, a.clock);
  EXPECT_EQ(b.clock_drift, a.clock_drift);
  ASSERT_TRUE(b.position_covariance.has_value());
  EXPECT_EQ(*b.position_covariance, *a.position_covariance);
  EXPECT_EQ(b.window, Window::batch());
  ASSERT_TRUE(b.attitude.has_value());
  EXPECT_EQ(b.attitude->body_to_ecef.coeffs(), a.attitude->body_to_ecef.coeffs());
  ASSERT_TRUE(b.attitude->roll_pitch_yaw.has_value()) << "the writer fills them in from the quaternion";
  // Degrees in the file: radians -> degrees -> radians moves the last bits only.
  EXPECT_LT((*b.attitude->roll_pitch_yaw - rollPitchYawOf(a.attitude->body_to_ecef, a.position)).norm(), 1e-14);
  EXPECT_EQ(b.attitude->attitude_variance, a.attitude->attitude_variance);
  EXPECT_EQ(b.attitude->gyro_bias, a.attitude->gyro_bias);
  EXPECT_FALSE(b.attitude->gyro_bias_variance.has_value());

  const RecordedEstimate& bare = read.estimates[1];
  EXPECT_FALSE(bare.velocity.has_value());
  EXPECT_TRUE(bare.geodetic.has_value());  // the writer fills it in from x, y, z
  EXPECT_FALSE(bare.clock_drift.has_value());
  EXPECT_FALSE(bare.position_covariance.has_value());
  for (const auto& c : bare.clock) EXPECT_FALSE(c.has_value());
  EXPECT_FALSE(bare.window.has_value());  // a filter's
  EXPECT_FALSE(bare.attitude.has_value());

  EXPECT_EQ(read.residuals[0].system, GnssSystem::BeiDou);
  EXPECT_EQ(read.residuals[0].prn, 34);
  EXPECT_EQ(read.residuals[0].residual, -12.75);
  EXPECT_EQ(read.residuals[0].sigma, 3.5);
  EXPECT_EQ(read.residuals[0].weight, 0.25);
  EXPECT_FALSE(read.residuals[1].system.has_value());
  EXPECT_EQ(read.residuals[1].prn, 2);
  EXPECT_EQ(read.residuals[1].residual, 1e-17);
  EXPECT_FALSE(read.residuals[1].sigma.has_value());

  const RecordedStatus& s = read.status[0];
  EXPECT_EQ(s.window, Window::ofSeconds(30.5));
  EXPECT_EQ(s.states, 31u);
  EXPECT_FALSE(s.factors.has_value());
  EXPECT_EQ(s.received_imu, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(s.latency_p99_us, 1234.5);
  EXPECT_FALSE(s.latency_p50_us.has_value());
  EXPECT_EQ(s.processing_s, 2.75);
}

TEST(Recording, WriterRefusesARowTheReaderWouldRejectAndWritesNothing) {
  TempDir dir;
  RecordingWriter w(dir.str());
  RecordedEstimate e = sampleRecording().estimates[1];
  e.position.x() = std::nan("");
  EXPECT_THROW(w.write(e), std::invalid_argument);
  e = sampleRecording().estimates[1];
  e.kind = EstimateRowKind::Final;  // an EKF has no window to leave
  EXPECT_THROW(w.write(e), std::invalid_argument);
  e = sampleRecording().estimates[1];
  e.window = Window::ofSeconds(5);  // nor any window: its 0 would read back as none
  EXPECT_THROW(w.write(e), std::invalid_argument);
  e = sampleRecording().estimates[0];
  e.window = std::nullopt;  // a factor graph always has one
  EXPECT_THROW(w.write(e), std::invalid_argument);
  RecordedResidual r = sampleRecording().residuals[0];
  r.system = std::nullopt;  // an axis row for a tightly coupled estimator
  EXPECT_THROW(w.write(r), std::invalid_argument);
  w.close();
  const Recording read = readRecording(dir.str());
  EXPECT_TRUE(read.estimates.empty());
  EXPECT_TRUE(read.residuals.empty());
}

TEST(Recording, WriterDoesNotOverwriteARecordingUnlessAsked) {
  TempDir dir;
  { RecordingWriter(dir.str()).write(sampleRecording()); }
  EXPECT_THROW(RecordingWriter w(dir.str()), std::runtime_error);
  RecordingWriterOptions replace;
  replace.replace_existing = true;
  { RecordingWriter w(dir.str(), replace); }
  EXPECT_TRUE(readRecording(dir.str()).estimates.empty());
}

TEST(Recording, ReaderFindsColumnsByNameInAnyOrderAndAcceptsAnOlderStatusTable) {
  std::istringstream residuals(
      "residual_m,prn,system,time_ns,estimator,vehicle_id,weight,sigma_m\r\n"
      "2.5,7,G,100,fgo-tc,car,,\r\n"
      "\r\n");
  const auto rows = readResiduals(residuals, "residuals.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].prn, 7);
  EXPECT_EQ(rows[0].residual, 2.5);
  std::istringstream status(
      "vehicle_id,time_ns,estimator,window_s,states,factors,received_imu,received_gnss,received_fix,rejected,"
      "latency_p50_us,latency_p99_us,memory_bytes\n"
      "car,5,ekf-tc,0,1,,,,,,,,\n");
  const auto s = readStatus(status, "status.csv");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_FALSE(s[0].processing_s.has_value());
}

// The header of estimates.csv from before the strapdown INS (no attitude columns): the rows
// below are of that form, so each good one also shows that such recordings still read.
std::string estimatesHeader() {
  std::string h;
  for (auto c : estimateColumns())
    if (!isOptionalColumn(kEstimatesFile, c)) h += (h.empty() ? "" : ",") + std::string(c);
  return h + "\n";
}

std::string fullEstimatesHeader() {
  std::string h;
  for (auto c : estimateColumns()) h += (h.empty() ? "" : ",") + std::string(c);
  return h + "\n";
}
const char* kGoodEstimate = "car,fgo-tc,realtime,1000,-2418201,5385945,2405224,0,0,0,,,,,,,,,,,,,,,30\n";

struct BadRow {
  const char* name;
  std::string text;  // estimates.csv content
  int line;
  const char* reason;  // part of the message
};

void PrintTo(const BadRow& row, std::ostream* os) { *os << row.name; }

class MalformedEstimates : public ::testing::TestWithParam<BadRow> {};

TEST_P(MalformedEstimates, AreRejectedWithFileLineAndReason) {
  const BadRow& bad = GetParam();
  std::istringstream in(bad.text);
  try {
    readEstimates(in, "rec/estimates.csv");
    FAIL() << "accepted: " << bad.text;
  } catch (const RecordingError& e) {
    EXPECT_EQ(e.file(), "rec/estimates.csv");
    EXPECT_EQ(e.line(), bad.line) << e.what();
    const std::string where = bad.line > 0 ? "rec/estimates.csv:" + std::to_string(bad.line) + ": " : "rec/estimates.csv: ";
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
    EXPECT_NE(e.reason().find(bad.reason), std::string::npos) << e.what();
  }
}

std::string withRow(const std::string& row) { return estimatesHeader() + kGoodEstimate + row + "\n"; }

// A row with the attitude columns (qw .. bg_var_z) after the version-1 cells: a 90 deg turn
// about the ECEF z axis unless `attitude` says otherwise; adaptive_window, the last column, empty.
const char* kGoodAttitude = "0.7071067811865476,0,0,0.7071067811865476,,,,1e-4,1e-4,1e-3,1e-3,0,0,,,";
std::string withAttitude(const std::string& attitude) {
  return fullEstimatesHeader() + "car,ekf-lc,realtime,1000,-2418201,5385945,2405224,0,0,0,,,,,,,,,,,,,,,0," +
         kGoodAttitude + ",,\n" + "car,ekf-lc,realtime,2000,-2418201,5385945,2405224,0,0,0,,,,,,,,,,,,,,,0," + attitude +
         ",,\n";
}

// A row with every column: no attitude, then adaptive_window `adaptive`.
std::string withAdaptive(const std::string& adaptive) {
  return fullEstimatesHeader() + "car,fgo-tc,realtime,1000,-2418201,5385945,2405224,0,0,0,,,,,,,,,,,,,,,15," +
         std::string(16, ',') + adaptive + ",\n";
}

// A row with every optional cell empty but degraded_reasons.
std::string withDegraded(const char* kind, const std::string& degraded) {
  return fullEstimatesHeader() + "car,fgo-tc," + kind + ",1000,-2418201,5385945,2405224,0,0,0,,,,,,,,,,,,,,,30," +
         ",,,,,,,,,,,,,,,,," + degraded + "\n";
}

TEST(Recording, DegradedReasonsRoundTripOnRealtimeRowsAndAreEmptyInOlderTables) {
  TempDir dir;
  RecordedEstimate e;
  e.vehicle_id = "car";
  e.estimator = EstimatorKind::FgoTc;
  e.time = 1000;
  e.position = Vec3(1, 2, 6.4e6);
  e.window = Window::ofSeconds(30);
  e.degraded_reasons = 0x25;
  {
    RecordingWriter w(dir.str());
    w.write(e);
    e.kind = EstimateRowKind::Final;
    EXPECT_THROW(w.write(e), std::invalid_argument) << "a final state is not degraded";
    w.close();
  }
  const Recording read = readRecording(dir.str());
  ASSERT_EQ(read.estimates.size(), 1u);
  EXPECT_EQ(read.estimates[0].degraded_reasons, std::optional<std::uint32_t>(0x25));
  std::istringstream zero(withDegraded("realtime", "0"));
  EXPECT_EQ(readEstimates(zero, "estimates.csv").at(0).degraded_reasons, std::optional<std::uint32_t>(0));
  std::istringstream old(estimatesHeader() + kGoodEstimate);
  EXPECT_FALSE(readEstimates(old, "estimates.csv").at(0).degraded_reasons.has_value());
}

TEST(Recording, AnEstimatesTableFromBeforeTheAttitudeColumnsStillReads) {
  std::istringstream in(estimatesHeader() + kGoodEstimate);
  const auto rows = readEstimates(in, "estimates.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].attitude.has_value());
  std::istringstream with(withAttitude(kGoodAttitude));
  const auto both = readEstimates(with, "estimates.csv");
  ASSERT_EQ(both.size(), 2u);
  ASSERT_TRUE(both[1].attitude.has_value());
  EXPECT_EQ(both[1].attitude->gyro_bias, Vec3(1e-3, 0, 0));
  EXPECT_FALSE(both[1].attitude->roll_pitch_yaw.has_value());
}

TEST(Recording, TheAdaptiveWindowFlagReadsBackAndIsFalseWhenAbsentOrEmpty) {
  std::istringstream adaptive(withAdaptive("1")), fixed(withAdaptive("0")), empty(withAdaptive(""));
  EXPECT_TRUE(readEstimates(adaptive, "estimates.csv").at(0).adaptive_window);
  EXPECT_FALSE(readEstimates(fixed, "estimates.csv").at(0).adaptive_window);
  EXPECT_FALSE(readEstimates(empty, "estimates.csv").at(0).adaptive_window);
  std::istringstream older(estimatesHeader() + kGoodEstimate);
  EXPECT_FALSE(readEstimates(older, "estimates.csv").at(0).adaptive_window) << "a recording from before the column";

  TempDir dir;
  Recording written = sampleRecording();
  written.estimates[0].adaptive_window = true;
  {
    RecordingWriter w(dir.str());
    w.write(written);
    w.close();
  }
  const Recording read = readRecording(dir.str());
  ASSERT_EQ(read.estimates.size(), written.estimates.size());
  EXPECT_TRUE(read.estimates[0].adaptive_window);
  EXPECT_FALSE(read.estimates[1].adaptive_window);
}

INSTANTIATE_TEST_SUITE_P(
    RecordingAdaptiveWindow, MalformedEstimates,
    ::testing::Values(BadRow{"AdaptiveFlagNotZeroOrOne", withAdaptive("2"), 2, "adaptive_window: 2 is neither 0 nor 1"},
                      BadRow{"AdaptiveFlagNotANumber", withAdaptive("yes"), 2, "adaptive_window"}),
    [](const auto& info) { return info.param.name; });

INSTANTIATE_TEST_SUITE_P(
    RecordingAttitude, MalformedEstimates,
    ::testing::Values(
        BadRow{"NotAUnitQuaternion", withAttitude("0.7,0,0,0.7,,,,,,,0,0,0,,,"), 3, "not a unit quaternion"},
        BadRow{"HalfAQuaternion", withAttitude("1,0,,,,,,,,,0,0,0,,,"), 3, "all or none"},
        BadRow{"AttitudeWithoutGyroBias", withAttitude("1,0,0,0,,,,,,,,,,,,"), 3, "without its gyro bias"},
        BadRow{"GyroBiasWithoutAttitude", withAttitude(",,,,,,,,,,0,0,0,,,"), 3, "without an attitude"},
        BadRow{"AnglesAwayFromTheQuaternion", withAttitude("1,0,0,0,0,0,45,,,,0,0,0,,,"), 3, "deg away from the attitude"},
        BadRow{"NegativeAttitudeVariance", withAttitude("1,0,0,0,,,,-1,1,1,0,0,0,,,"), 3, "att_var_x"},
        BadRow{"DegradedOnAFinalRow", withDegraded("final", "4"), 2, "realtime rows"},
        BadRow{"NegativeDegraded", withDegraded("realtime", "-1"), 2, "degraded_reasons"},
        BadRow{"DegradedBeyond32Bits", withDegraded("realtime", "4294967296"), 2, "32 bits"}),
    [](const auto& info) { return info.param.name; });

INSTANTIATE_TEST_SUITE_P(
    Recording, MalformedEstimates,
    ::testing::Values(
        BadRow{"NotANumber", withRow("car,fgo-tc,realtime,2000,abc,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "column x"},
        BadRow{"NanPosition", withRow("car,fgo-tc,realtime,2000,nan,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "finite"},
        BadRow{"UnknownEstimator", withRow("car,ukf,realtime,2000,1,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "estimator"},
        BadRow{"UnknownKind", withRow("car,fgo-tc,smoothed,2000,1,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "column kind"},
        BadRow{"TooFewCells", withRow("car,fgo-tc,realtime,2000,1,1,1"), 3, "7 cells, the header has 25"},
        BadRow{"NegativeTime", withRow("car,fgo-tc,realtime,-5,1,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "time_ns"},
        BadRow{"FractionalTime", withRow("car,fgo-tc,realtime,1.5,1,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "time_ns"},
        BadRow{"MissingX", withRow("car,fgo-tc,realtime,2000,,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "column x: empty"},
        BadRow{"HalfAVelocity", withRow("car,fgo-tc,realtime,2000,1,1,1,0,,0,,,,,,,,,,,,,,,30"), 3, "all or none"},
        BadRow{"BadWindow", withRow("car,fgo-tc,realtime,2000,1,1,1,0,0,0,,,,,,,,,,,,,,,-2"), 3, "window_s"},
        BadRow{"FinalForAnEkf", withRow("car,ekf-tc,final,2000,1,1,1,0,0,0,,,,,,,,,,,,,,,0"), 3, "factor graph"},
        BadRow{"EmptyVehicle", withRow(",fgo-tc,realtime,2000,1,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "vehicle_id"},
        BadRow{"UnclosedQuote", withRow("\"car,fgo-tc,realtime,2000,1,1,1,0,0,0,,,,,,,,,,,,,,,30"), 3, "not closed"},
        BadRow{"NegativeVariance", withRow("car,fgo-tc,realtime,2000,1,1,1,0,0,0,,,,,,,,,-1,0,0,1,0,1,30"), 3,
               "negative variance"},
        BadRow{"GeodeticAwayFromEcef",
               withRow("car,fgo-tc,realtime,2000,-2418201,5385945,2405224,0,0,0,22.3,114.17,500,,,,,,,,,,,,30"), 3,
               "away from x, y, z"},
        BadRow{"UnknownColumn", "vehicle,estimator\n", 1, "unknown column"},
        BadRow{"MissingColumn", "vehicle_id,estimator,kind\n", 1, "column time_ns is missing"},
        BadRow{"DuplicateColumn", "vehicle_id,vehicle_id\n", 1, "appears twice"},
        BadRow{"EmptyFile", "", 0, "header line is missing"}),
    [](const auto& info) { return info.param.name; });

TEST(Recording, MalformedResidualAndStatusRowsAreRejectedWithFileLine) {
  const std::string header = "vehicle_id,estimator,time_ns,system,prn,residual_m,sigma_m,weight\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"car,fgo-tc,1,X,3,1.0,,", "column system"},
      {"car,fgo-tc,1,G,0,1.0,,", "prn 0"},
      {"car,fgo-lc,1,G,3,1.0,,", "loosely coupled"},
      {"car,fgo-tc,1,L,0,1.0,,", "tightly coupled"},
      {"car,fgo-lc,1,L,3,1.0,,", "axis 3"},
      {"car,fgo-tc,1,G,3,1.0,-2,", "sigma_m"},
  };
  for (const auto& [row, reason] : cases) {
    std::istringstream in(header + "car,fgo-tc,1,G,3,1.0,2.0,1\n" + row + "\n");
    try {
      readResiduals(in, "residuals.csv");
      ADD_FAILURE() << "accepted " << row;
    } catch (const RecordingError& e) {
      EXPECT_EQ(e.line(), 3) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  std::string status_header;
  for (auto c : statusColumns()) status_header += (status_header.empty() ? "" : ",") + std::string(c);
  std::istringstream status(status_header + "\ncar,1,fgo-tc,-1,5,,,,,,-3,,,\n");
  try {
    readStatus(status, "status.csv");
    ADD_FAILURE() << "a negative latency was accepted";
  } catch (const RecordingError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("latenc"), std::string::npos) << e.what();
  }
}

TEST(Recording, AMissingTableOrDirectoryIsNamedInTheError) {
  TempDir dir;
  try {
    readRecording(dir.str());
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("no such recording directory"), std::string::npos) << e.what();
  }
  { RecordingWriter w(dir.str()); }
  fs::remove(dir.path() / "status.csv");
  try {
    readRecording(dir.str());
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(e.file().find("status.csv"), std::string::npos) << e.what();
    EXPECT_NE(e.reason().find("missing"), std::string::npos) << e.what();
  }
}

TEST(CsvRow, QuotedCellsRoundTrip) {
  const std::vector<std::string> cells = {"plain", "with,comma", "with \"quote\"", "", "\"", ","};
  std::string line;
  for (const auto& c : cells) line += (line.empty() ? "" : ",") + csvCell(c);
  std::vector<std::string> back;
  ASSERT_FALSE(splitCsvRow(line, back).has_value());
  EXPECT_EQ(back, cells);
  EXPECT_THROW(csvCell("two\nlines"), std::invalid_argument);
  EXPECT_TRUE(splitCsvRow("\"a\"b,c", back).has_value());
  EXPECT_TRUE(splitCsvRow("a\"b", back).has_value());
}

#ifdef CANYON_HAVE_SIM
TEST(RecordedRuns, AnOfflineRunThroughARecordingGivesTheSameTable) {
  ScenarioOptions scenario;
  scenario.drive.duration_s = 40;
  scenario.imu.enabled = false;
  const SimulatedLog log = simulate(scenario);
  OfflineRunOptions options;
  options.window = Window::ofSeconds(5);
  const OfflineRun run = runOffline(log.records, EstimatorOptions{}, options);

  TempDir dir;
  {
    RecordingWriter w(dir.str());
    w.write(recordingOf(run, log.records));
    w.close();
  }
  const Recording recording = readRecording(dir.str());
  ASSERT_EQ(vehiclesIn(recording), std::vector<std::string>{"offline"});
  const std::vector<EstimatorRun> back = runsOf(recording, "offline");
  ASSERT_EQ(back.size(), run.runs.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const EstimatorRun& a = run.runs[i];
    const EstimatorRun& b = back[i];
    ASSERT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.window, b.window);
    EXPECT_EQ(a.seconds, b.seconds);
    EXPECT_EQ(a.epochs, b.epochs);
    EXPECT_EQ(a.degraded.size(), a.realtime.size());
    EXPECT_EQ(a.degraded, b.degraded);
    ASSERT_EQ(a.residuals.size(), b.residuals.size()) << estimatorName(a.kind);
    for (EstimateKind kind : {EstimateKind::RealTime, EstimateKind::Smoothed}) {
      const ComparisonColumn ca = evaluateRun(a, run.truth, kind), cb = evaluateRun(b, run.truth, kind);
      EXPECT_GT(ca.stats.count, 30);
      EXPECT_EQ(ca.stats.count, cb.stats.count);
      EXPECT_EQ(ca.stats.mean, cb.stats.mean) << estimatorName(a.kind);
      EXPECT_EQ(ca.stats.std, cb.stats.std);
      EXPECT_EQ(ca.stats.p95, cb.stats.p95);
      EXPECT_EQ(ca.stats.max, cb.stats.max);
    }
    if (couplingOf(a.kind) == Coupling::Tight && !a.residuals.empty()) {
      EXPECT_EQ(a.residuals.front().satellites.size(), b.residuals.front().satellites.size());
      EXPECT_EQ(a.residuals.back().tc_mean, b.residuals.back().tc_mean);
    }
  }
}

TEST(RecordedRuns, AStrapdownRunKeepsItsAttitudeThroughARecording) {
  ScenarioOptions scenario;
  scenario.drive.duration_s = 40;
  scenario.imu.orientation = false;  // a raw IMU
  const SimulatedLog log = simulate(scenario);
  EstimatorOptions options;
  options.imu.mechanisation = ImuMechanisation::Strapdown;
  OfflineRunOptions run_options;
  run_options.estimators = {EstimatorKind::EkfLc};
  const OfflineRun run = runOffline(log.records, options, run_options);
  const EstimatorRun& ekf = run.runs.front();
  // The 10 s rest and the heading from the track take most of the 40 s: a few aligned epochs.
  ASSERT_GE(ekf.realtime.size(), 5u) << "the INS did not align";

  TempDir dir;
  {
    RecordingWriter w(dir.str());
    w.write(recordingOf(run, log.records));
    w.close();
  }
  const std::vector<EstimatorRun> back = runsOf(readRecording(dir.str()), "offline");
  ASSERT_EQ(back.size(), 1u);
  ASSERT_EQ(back[0].realtime.size(), ekf.realtime.size());
  for (std::size_t i = 0; i < ekf.realtime.size(); ++i) {
    const auto a = attitudeOf(ekf.realtime[i], Coupling::Loose);
    const auto b = attitudeOf(back[0].realtime[i], Coupling::Loose);
    ASSERT_TRUE(a && b) << "epoch " << i;
    // Through the rotation vector and back: equal to rounding.
    EXPECT_LT((a->body_to_ecef.coeffs() - b->body_to_ecef.coeffs()).norm(), 1e-14) << "epoch " << i;
    EXPECT_EQ(a->gyro_bias, b->gyro_bias);
    EXPECT_EQ(a->attitude_variance, b->attitude_variance);
    EXPECT_EQ(a->gyro_bias_variance, b->gyro_bias_variance);
  }
}
#endif

}  // namespace
}  // namespace canyon

// Raw IMU CSV with RTKLIB time tags: units, the counter -> GPS time mapping (least squares plus the
// lower envelope of the arrival times), detection of CRLF line ends lost in a checkout, malformed
// lines reported with file:line, and the walk_0827 mapping against the upstream conversion.
#include "clients/adapters/imu_csv.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "solver/gnss/gnss_ephemeris_time.h"
#include "shared_data.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("canyon_imu_csv_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

struct SyntheticLog {
  std::string text;           // the CSV as stored
  RtklibTimeTag tag;
  std::vector<GpsNanos> truth;  // sample times of the data lines
};

// Lines every 7 ms; the logger writes every 3 lines, 2 ms after the third was sampled; the
// sensor clock runs 200 ppm fast; tag positions count CRLF line ends when `crlf_in_tag`.
SyntheticLog synthetic(int lines, bool stored_crlf, bool crlf_in_tag) {
  SyntheticLog s;
  s.tag.start = gpsTimeFromWeekTow(2381, 408640.961);
  const double offset = 0.5;  // first sample 0.5 s after the start
  std::size_t stored = 0, written = 0;
  for (int i = 0; i < lines; ++i) {
    const std::int64_t counter = 3326345 + 7 * i;
    const double t = offset + (7.0 * i) * 1e-3 / (1 + 200e-6);
    s.truth.push_back(s.tag.start + fromSeconds(t));
    std::string line = fmt::format("{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{}", -0.017, -0.007 + 1e-3 * (i % 5), 1.011,
                                   0.038, -0.160, 0.160 * (i % 3), counter);
    stored += line.size() + (stored_crlf ? 2 : 1);
    written += line.size() + (crlf_in_tag ? 2 : 1);
    s.text += line + (stored_crlf ? "\r\n" : "\n");
    if (i % 3 == 2) s.tag.records.push_back({static_cast<std::uint32_t>(std::llround((t + 0.002) * 1000)),
                                             static_cast<std::uint32_t>(written)});
  }
  return s;
}

TEST(RtklibImuCsvTest, UnitsAreConvertedToMetresPerSecondSquaredAndRadiansPerSecond) {
  const SyntheticLog s = synthetic(30, false, false);
  const fs::path p = writeTemp("units.csv", s.text);
  std::string why;
  const auto data = readImuCsv(p.string(), s.tag, {});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  ASSERT_EQ(data->samples.size(), 30u);
  EXPECT_NEAR(data->samples[0].specific_force.z(), 1.011 * 9.80665, 1e-12);
  EXPECT_NEAR(data->samples[0].angular_rate.x(), 0.038 * M_PI / 180, 1e-15);
  EXPECT_FALSE(data->samples[0].orientation);  // no attitude: the INS factor does not use these
  fs::remove(p);
}

TEST(RtklibImuCsvTest, CounterMapsToGpsTimeWithinAMillisecondOfTheLowerEnvelope) {
  const SyntheticLog s = synthetic(3000, false, false);
  const fs::path p = writeTemp("map.csv", s.text);
  const auto data = readImuCsv(p.string(), s.tag);
  ASSERT_TRUE(data);
  ASSERT_EQ(data->samples.size(), s.truth.size());
  EXPECT_FALSE(data->summary.crlf_restored);
  EXPECT_NEAR(data->summary.clock.slope, 1 / (1 + 200e-6), 4e-5);
  // The smallest latency is the 2 ms of each write's last line: that much remains.
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    ASSERT_NEAR(secondsBetween(s.truth[i], data->samples[i].time), 0.002, 0.0008) << "sample " << i;
  }
  EXPECT_NEAR(data->summary.clock.max_latency_s, 0.014, 0.0015);  // first line of a write waits 14 ms more
  fs::remove(p);
}

TEST(RtklibImuCsvTest, CrlfLineEndsLostInACheckoutAreDetectedAndCountedBack) {
  const SyntheticLog s = synthetic(3000, false, true);  // stored with LF, tag counted CRLF
  const fs::path p = writeTemp("crlf.csv", s.text);
  const auto automatic = readImuCsv(p.string(), s.tag);
  ASSERT_TRUE(automatic);
  EXPECT_TRUE(automatic->summary.crlf_restored);
  for (std::size_t i = 0; i < s.truth.size(); i += 97) {
    EXPECT_NEAR(secondsBetween(s.truth[i], automatic->samples[i].time), 0.002, 0.0008) << "sample " << i;
  }
  ImuCsvOptions as_read;
  as_read.line_ends = TagLineEnds::AsRead;
  const auto wrong = readImuCsv(p.string(), s.tag, as_read);
  ASSERT_TRUE(wrong);
  // Read as it is, every line would seem to arrive earlier the further it is in the file: the
  // fitted clock rate is off by the share of the missing bytes (one per line of about 45).
  EXPECT_NEAR(automatic->summary.clock.slope, 1 / (1 + 200e-6), 4e-5);
  EXPECT_GT(std::abs(wrong->summary.clock.slope - 1), 0.01);
  // A file stored with CRLF matches the tag as it is.
  const SyntheticLog kept = synthetic(300, true, true);
  const fs::path q = writeTemp("kept.csv", kept.text);
  const auto crlf = readImuCsv(q.string(), kept.tag);
  ASSERT_TRUE(crlf);
  EXPECT_FALSE(crlf->summary.crlf_restored);
  EXPECT_NEAR(secondsBetween(kept.truth[100], crlf->samples[100].time), 0.002, 0.0008);
  fs::remove(p);
  fs::remove(q);
}

TEST(RtklibImuCsvTest, MalformedLinesAreSkippedWithFileLineAndReason) {
  SyntheticLog s = synthetic(12, false, false);
  std::istringstream lines(s.text);
  std::vector<std::string> l;
  for (std::string x; std::getline(lines, x);) l.push_back(x);
  l[0] = "0.007,1.011,0.038,-0.160,0.160,3326339";  // cut at the start of the log: 6 fields
  l[3] = "-0.017,-0.007,1.0x1,0.038,-0.160,0.160,3326366";
  l[5] = "-0.017,-0.007,1.011,0.038,-0.160,0.160,3326300";  // counter goes back
  l[7] = "-0.017,-0.007,1.011,0.038,-0.160,0.160,33263.5";
  std::string text;
  for (const auto& x : l) text += x + "\n";
  text += "-0.017,-0.007,1.011,0.038,";  // cut at the end, no newline
  const fs::path p = writeTemp("bad.csv", text);
  const auto data = readImuCsv(p.string(), s.tag);
  ASSERT_TRUE(data);
  EXPECT_EQ(data->summary.data_lines, 13);
  EXPECT_EQ(data->summary.malformed_lines, 5);
  EXPECT_EQ(data->samples.size(), 8u);
  const auto& pr = data->summary.problems;
  ASSERT_EQ(pr.size(), 5u);
  const std::string f = p.string();
  EXPECT_EQ(pr[0], f + ":1: 6 fields, expected 7 (ax,ay,az [g], gx,gy,gz [deg/s], counter [ms])");
  EXPECT_EQ(pr[1], f + ":4: az '1.0x1' is not a number");
  EXPECT_EQ(pr[2].rfind(f + ":6: counter 3326300 does not increase", 0), 0u) << pr[2];
  EXPECT_EQ(pr[3], f + ":8: counter '33263.5' is not an integer");
  EXPECT_NE(pr[4].find(":13: 5 fields"), std::string::npos) << pr[4];
  EXPECT_NE(pr[4].find("not ended by a newline"), std::string::npos) << pr[4];
  fs::remove(p);
}

TEST(RtklibImuCsvTest, TooFewTaggedLinesIsAnError) {
  SyntheticLog s = synthetic(5, false, false);
  s.tag.records.clear();
  const fs::path p = writeTemp("untagged.csv", s.text);
  std::string why;
  why = readImuCsv(p.string(), s.tag, {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("no records"), std::string::npos) << why;
  s.tag.records = {{5000, 1}};  // ends before the first line
  why = readImuCsv(p.string(), s.tag, {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("only 0 lines"), std::string::npos) << why;
  s.tag.records = {{5000, 100000}};  // one record covering every line: one arrival time, no clock rate
  why = readImuCsv(p.string(), s.tag, {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("not positive"), std::string::npos) << why;
  fs::remove(p);
}

fs::path walkDir() { return test::sharedData() / "rtklibexplorer_gnss_imu"; }

TEST(RtklibImuCsvTest, WalkMappingAgreesWithTheUpstreamConversionWithinTwentyMilliseconds) {
  const fs::path dir = walkDir() / "walk_0827";
  CANYON_NEEDS_DATA(fs::is_regular_file(dir / "imu_1730.csv"), "walk_0827 IMU", dir / "imu_1730.csv");
  std::string why;
  const auto tag = readRtklibTimeTag((dir / "imu_1730.csv.tag").string(), nullptr);
  why = tag.reason();
  ASSERT_TRUE(tag) << why;
  const auto data = readImuCsv((dir / "imu_1730.csv").string(), *tag, {});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  EXPECT_TRUE(data->summary.crlf_restored);
  EXPECT_EQ(data->summary.malformed_lines, 2);  // the first and the last line are cut
  // imu_1730_sf.csv: upstream times (GPST seconds since 1970), one row per complete line.
  std::ifstream upstream(dir / "imu_1730_sf.csv");
  std::vector<GpsNanos> theirs;
  for (std::string line; std::getline(upstream, line);) {
    const double t = std::stod(line.substr(0, line.find(',')));
    theirs.push_back(fromSeconds(t - 315964800.0));
  }
  ASSERT_EQ(theirs.size(), data->samples.size());
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    const double d = secondsBetween(theirs[i], data->samples[i].time);
    sum += d;
    worst = std::max(worst, std::abs(d));
  }
  const double mean = sum / theirs.size();
  const ImuClockFit& c = data->summary.clock;
  std::cout << fmt::format("[ walk_0827 ] IMU counter -> GPST: slope {:.7f}, fit residual RMS {:.1f} ms, shift {:.1f} ms; "
                           "canyon - upstream: mean {:+.1f} ms, largest {:.1f} ms over {} samples\n",
                           c.slope, c.residual_rms_s * 1e3, c.latency_shift_s * 1e3, mean * 1e3, worst * 1e3,
                           theirs.size());
  EXPECT_LT(worst, 0.020);
  EXPECT_LT(std::abs(mean), 0.010);
}

TEST(RtklibImuCsvTest, DriveImuMapsWithAClockSlopeNearOne) {
  const fs::path dir = walkDir() / "drive_0708";
  CANYON_NEEDS_DATA(fs::is_regular_file(dir / "imu_1934.csv"), "drive_0708 IMU", dir / "imu_1934.csv");
  std::string why;
  const auto tag = readRtklibTimeTag((dir / "imu_1934.csv.tag").string(), nullptr);
  why = tag.reason();
  ASSERT_TRUE(tag) << why;
  const auto data = readImuCsv((dir / "imu_1934.csv").string(), *tag, {});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  EXPECT_NEAR(data->summary.clock.slope, 1.0, 1e-3);
  EXPECT_LT(data->summary.clock.residual_rms_s, 0.05);
  EXPECT_GT(data->samples.size(), 50000u);  // 549 s at 100 Hz
  std::cout << fmt::format("[ drive_0708 ] IMU: {} samples, slope {:.7f}, fit residual RMS {:.1f} ms, {} malformed lines{}\n",
                           data->samples.size(), data->summary.clock.slope, data->summary.clock.residual_rms_s * 1e3,
                           data->summary.malformed_lines, data->summary.crlf_restored ? ", CRLF restored" : "");
}

}  // namespace
}  // namespace canyon

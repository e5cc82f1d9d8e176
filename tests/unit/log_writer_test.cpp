// LogWriter: what it writes reads back bit for bit, and it refuses what the reader would reject.
#include "solver/log/log_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "solver/log/log_angles.h"
#include "solver/log/log_reader.h"

namespace canyon {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult sameBits(const Vec3& a, const Vec3& b) {
  for (int i = 0; i < 3; ++i) {
    if (!sameBits(a[i], b[i])) {
      return ::testing::AssertionFailure() << "component " << i << ": " << a[i] << " vs " << b[i];
    }
  }
  return ::testing::AssertionSuccess();
}

void expectSame(const ImuSample& a, const ImuSample& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_TRUE(sameBits(a.specific_force, b.specific_force));
  EXPECT_TRUE(sameBits(a.angular_rate, b.angular_rate));
  ASSERT_EQ(a.orientation.has_value(), b.orientation.has_value());
  if (a.orientation) {
    EXPECT_TRUE(sameBits(a.orientation->vec(), b.orientation->vec()));
    EXPECT_TRUE(sameBits(a.orientation->w(), b.orientation->w()));
  }
}

void expectSame(const SatelliteObservation& a, const SatelliteObservation& b) {
  EXPECT_EQ(a.system, b.system);
  EXPECT_EQ(a.prn, b.prn);
  EXPECT_TRUE(sameBits(a.pseudorange, b.pseudorange));
  EXPECT_TRUE(sameBits(a.sat_position, b.sat_position));
  EXPECT_TRUE(sameBits(a.sat_velocity, b.sat_velocity));
  EXPECT_TRUE(sameBits(a.satellite_clock, b.satellite_clock));
  EXPECT_TRUE(sameBits(a.iono, b.iono));
  EXPECT_TRUE(sameBits(a.tropo, b.tropo));
  EXPECT_TRUE(sameBits(a.elevation, b.elevation)) << a.elevation << " vs " << b.elevation;
  EXPECT_TRUE(sameBits(a.azimuth, b.azimuth)) << a.azimuth << " vs " << b.azimuth;
  EXPECT_TRUE(sameBits(a.cn0, b.cn0));
  EXPECT_TRUE(sameBits(a.doppler, b.doppler));
}

void expectSame(const PseudorangeEpoch& a, const PseudorangeEpoch& b) {
  EXPECT_EQ(a.time, b.time);
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    expectSame(a.observations[i], b.observations[i]);
  }
}

void expectSame(const PositionFix& a, const PositionFix& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_TRUE(sameBits(a.position, b.position));
  EXPECT_TRUE(sameBits(a.hdop, b.hdop));
  EXPECT_EQ(a.num_satellites, b.num_satellites);
  ASSERT_EQ(a.covariance.has_value(), b.covariance.has_value());
  if (a.covariance) {
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(sameBits(a.covariance->col(c), b.covariance->col(c)));
  }
}

void expectSame(const GroundTruth& a, const GroundTruth& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_TRUE(sameBits(a.position, b.position));
  EXPECT_TRUE(sameBits(a.velocity, b.velocity));
  EXPECT_EQ(a.fixed, b.fixed);
}

void expectSame(const OdometrySample& a, const OdometrySample& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_TRUE(sameBits(a.speed, b.speed));
  EXPECT_TRUE(sameBits(a.yaw_rate, b.yaw_rate));
  EXPECT_TRUE(sameBits(a.speed_variance, b.speed_variance));
  EXPECT_TRUE(sameBits(a.yaw_rate_variance, b.yaw_rate_variance));
  ASSERT_EQ(a.body_velocity.has_value(), b.body_velocity.has_value());
  if (a.body_velocity) EXPECT_TRUE(sameBits(*a.body_velocity, *b.body_velocity));
}

void expectSame(const LogRecord& a, const LogRecord& b) {
  ASSERT_EQ(a.index(), b.index());
  std::visit([&](const auto& x) { expectSame(x, std::get<std::decay_t<decltype(x)>>(b)); }, a);
}

// Random values that stress the number formatting: all magnitudes, many digits, signed zeros.
class AwkwardNumbers {
 public:
  explicit AwkwardNumbers(unsigned seed) : rng_(seed) {}

  double any() {
    switch (std::uniform_int_distribution<int>(0, 9)(rng_)) {
      case 0: return -0.0;
      case 1: return std::numeric_limits<double>::denorm_min();
      case 2: return std::numeric_limits<double>::max();
      case 3: return std::numeric_limits<double>::lowest();
      case 4: return std::numeric_limits<double>::min();
      case 5: return 0.1;
      default: {
        const double mantissa = std::uniform_real_distribution<double>(-1, 1)(rng_);
        return std::ldexp(mantissa, std::uniform_int_distribution<int>(-60, 80)(rng_));
      }
    }
  }
  double between(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Vec3 vec() { return Vec3(any(), any(), any()); }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

std::vector<LogRecord> awkwardRecords(unsigned seed, int count) {
  AwkwardNumbers n(seed);
  std::vector<LogRecord> records;
  GpsNanos t = 1'400'000'000'000'000'000;
  for (int k = 0; k < count; ++k) {
    t += std::uniform_int_distribution<GpsNanos>(1, 50'000'000)(n.rng());
    ImuSample imu;
    imu.time = t;
    imu.specific_force = n.vec();
    imu.angular_rate = n.vec();
    if (k % 2 == 1) {
      Eigen::Vector4d c = Eigen::Vector4d::Random();
      imu.orientation = Eigen::Quaterniond(c[0], c[1], c[2], c[3]).normalized();
    }
    records.emplace_back(imu);

    PseudorangeEpoch epoch;
    epoch.time = t;
    for (int i = 0; i < 1 + k % 9; ++i) {
      SatelliteObservation o;
      o.system = kAllSystems[i % kNumSystems];
      o.prn = 1 + (7 * i + k) % 63;
      o.pseudorange = n.any();
      o.sat_position = n.vec();
      o.sat_velocity = n.vec();
      o.satellite_clock = n.any();
      o.iono = n.any();
      o.tropo = n.any();
      o.elevation = n.between(-M_PI / 2, M_PI / 2);
      o.azimuth = n.between(-2 * M_PI, 2 * M_PI);
      o.cn0 = std::fabs(n.any());
      o.doppler = n.any();
      epoch.observations.push_back(o);
    }
    records.emplace_back(epoch);

    PositionFix fix;
    fix.time = t;
    fix.position = n.vec();
    fix.hdop = std::fabs(n.any());
    fix.num_satellites = k % 40;
    if (k % 2 == 0) {
      const Mat3 a = Mat3::Random() * n.between(0.1, 100);
      const Mat3 product = a * a.transpose();
      fix.covariance = Mat3(0.5 * (product + product.transpose()));  // symmetric to the bit
    }
    records.emplace_back(fix);

    GroundTruth truth;
    truth.time = t;
    truth.position = n.vec();
    truth.velocity = n.vec();
    truth.fixed = k % 3 != 0;
    records.emplace_back(truth);

    OdometrySample odometry;
    odometry.time = t;
    odometry.speed = n.any();
    odometry.yaw_rate = n.any();
    odometry.speed_variance = std::fabs(n.any()) + std::numeric_limits<double>::denorm_min();
    odometry.yaw_rate_variance = n.between(1e-12, 1.0);
    if (k % 2 == 1) odometry.body_velocity = n.vec();
    records.emplace_back(odometry);
  }
  return records;
}

TEST(LogWriter, StartsWithTheVersionHeader) {
  std::ostringstream out;
  LogWriter writer(out);
  EXPECT_EQ(out.str(), "canyon-log 1\n");
}

TEST(LogWriter, WritesEveryCommentLineWithAHash) {
  std::ostringstream out;
  LogWriter writer(out);
  writer.comment("recorded on the test bench\n\nsecond paragraph");
  EXPECT_EQ(out.str(), "canyon-log 1\n# recorded on the test bench\n#\n# second paragraph\n");
  std::istringstream in(out.str());
  const Log log = readLog(in, "comments");
  EXPECT_TRUE(log.records.empty());
  EXPECT_TRUE(log.issues.empty());
}

TEST(LogWriter, RoundTripIsBitExactForEveryRecordTypeWithAndWithoutOptionalFields) {
  const std::vector<LogRecord> written = awkwardRecords(7, 200);
  std::stringstream file;
  LogWriter writer(file);
  for (const LogRecord& r : written) writer.write(r);
  ASSERT_TRUE(writer.good());

  const Log log = readLog(file, "round-trip");
  for (const LogIssue& i : log.issues) {
    // Epochs of one to three satellites are kept with a warning; nothing may be dropped.
    if (i.severity == IssueSeverity::Error) ADD_FAILURE() << describe(i);
  }
  ASSERT_EQ(log.records.size(), written.size());
  int with_orientation = 0, with_covariance = 0, with_body_velocity = 0;
  for (std::size_t k = 0; k < written.size(); ++k) {
    SCOPED_TRACE(k);
    expectSame(written[k], log.records[k]);
    if (auto* imu = std::get_if<ImuSample>(&written[k])) with_orientation += imu->orientation.has_value();
    if (auto* fix = std::get_if<PositionFix>(&written[k])) with_covariance += fix->covariance.has_value();
    if (auto* odometry = std::get_if<OdometrySample>(&written[k])) with_body_velocity += odometry->body_velocity.has_value();
  }
  EXPECT_EQ(with_orientation, 100);
  EXPECT_EQ(with_covariance, 100);
  EXPECT_EQ(with_body_velocity, 100);
}

TEST(LogWriter, PerTypeOverloadsWriteTheSameTextAsTheVariant) {
  const std::vector<LogRecord> records = awkwardRecords(11, 5);
  std::ostringstream by_variant, by_type;
  LogWriter a(by_variant), b(by_type);
  for (const LogRecord& r : records) {
    a.write(r);
    std::visit([&](const auto& sample) { b.write(sample); }, r);
  }
  EXPECT_EQ(by_variant.str(), by_type.str());
}

TEST(LogAngles, EveryRadianValueSurvivesTheTripThroughDegreeText) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-2 * M_PI, 2 * M_PI);
  int inexact = 0;
  for (int i = 0; i < 50000; ++i) {
    const double radians = angle(rng);
    const std::string text = logDegreesText(radians);
    const double back = radiansFromLogDegrees(std::strtold(text.c_str(), nullptr));
    inexact += !sameBits(radians, back);
  }
  EXPECT_EQ(inexact, 0);
  for (double special : {0.0, -0.0, M_PI / 2, -M_PI / 2, 2 * M_PI, 1e-300, 5e-324}) {
    const std::string text = logDegreesText(special);
    EXPECT_TRUE(sameBits(special, radiansFromLogDegrees(std::strtold(text.c_str(), nullptr))))
        << special << " -> " << text;
  }
}

TEST(LogAngles, RoundDegreeValuesAreWrittenShort) {
  EXPECT_EQ(logDegreesText(radiansFromLogDegrees(45)), "45");
  EXPECT_EQ(logDegreesText(radiansFromLogDegrees(-12.5)), "-12.5");
  EXPECT_EQ(logDegreesText(radiansFromLogDegrees(90)), "90");
}

TEST(LogWriter, RefusesRecordsTheReaderWouldRejectAndWritesNothingForThem) {
  std::ostringstream out;
  LogWriter writer(out);
  const std::string header = out.str();

  ImuSample nan_imu;
  nan_imu.time = 10;
  nan_imu.specific_force.y() = std::nan("");
  EXPECT_THROW(writer.write(nan_imu), std::invalid_argument);

  ImuSample tilted;
  tilted.time = 10;
  tilted.orientation = Eigen::Quaterniond(0.9, 0, 0, 0);
  EXPECT_THROW(writer.write(tilted), std::invalid_argument);

  PseudorangeEpoch empty;
  empty.time = 10;
  EXPECT_THROW(writer.write(empty), std::invalid_argument);

  PseudorangeEpoch twice;
  twice.time = 10;
  SatelliteObservation g5;
  g5.prn = 5;
  g5.cn0 = 40;
  twice.observations = {g5, g5};
  EXPECT_THROW(writer.write(twice), std::invalid_argument);

  PseudorangeEpoch too_high;
  too_high.time = 10;
  g5.elevation = 1.6;  // rad, above the zenith
  too_high.observations = {g5};
  EXPECT_THROW(writer.write(too_high), std::invalid_argument);

  PositionFix fix;
  fix.time = 10;
  fix.hdop = -1;
  EXPECT_THROW(writer.write(fix), std::invalid_argument);
  fix.hdop = 1;
  fix.covariance = Mat3::Identity();
  (*fix.covariance)(0, 1) = 5;  // not symmetric
  EXPECT_THROW(writer.write(fix), std::invalid_argument);

  GroundTruth before_epoch;
  before_epoch.time = -1;
  EXPECT_THROW(writer.write(before_epoch), std::invalid_argument);

  OdometrySample odometry;
  odometry.time = 10;
  odometry.yaw_rate_variance = 1e-4;
  EXPECT_THROW(writer.write(odometry), std::invalid_argument);  // speed variance 0
  odometry.speed_variance = 0.01;
  odometry.yaw_rate = std::nan("");
  EXPECT_THROW(writer.write(odometry), std::invalid_argument);
  odometry.yaw_rate = 0;
  odometry.body_velocity = Vec3(1, std::numeric_limits<double>::infinity(), 0);
  EXPECT_THROW(writer.write(odometry), std::invalid_argument);
  EXPECT_EQ(out.str(), header);
}

TEST(LogWriter, RefusesTimeThatDoesNotIncreaseWithinAKindButAllowsInterleaving) {
  std::ostringstream out;
  LogWriter writer(out);
  ImuSample imu;
  imu.time = 200;
  writer.write(imu);
  GroundTruth truth;
  truth.time = 100;  // earlier than the IMU, but another kind has another clock
  writer.write(truth);
  EXPECT_THROW(writer.write(imu), std::invalid_argument);  // duplicate time
  imu.time = 150;
  EXPECT_THROW(writer.write(imu), std::invalid_argument);  // backwards
  try {
    writer.write(imu);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time going backwards"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(writer.problemWith(LogRecord(imu)).has_value());
  imu.time = 201;
  EXPECT_FALSE(writer.problemWith(LogRecord(imu)).has_value());
}

}  // namespace
}  // namespace canyon

// Conversions between solver measurement types and wire samples: exact round trips, and every
// invalid wire sample rejected with a reason that names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "idl/conversions/diagnostic.h"
#include "idl/conversions/measurements.h"
#include "test_support.h"

namespace canyon {
namespace {

using test::bitsOf;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class Values {
 public:
  explicit Values(std::uint64_t seed) : rng_(seed) {}
  double any(double scale) { return std::uniform_real_distribution<double>(-scale, scale)(rng_); }
  double positive(double scale) { return std::uniform_real_distribution<double>(1e-9, scale)(rng_); }
  Vec3 vec(double scale) { return Vec3(any(scale), any(scale), any(scale)); }

 private:
  std::mt19937_64 rng_;
};

void expectSameBits(const Vec3& a, const Vec3& b, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(bitsOf(a[i]), bitsOf(b[i])) << what << "[" << i << "]";
}

ImuSample makeImu(Values& v) {
  ImuSample imu;
  imu.time = 1'234'567'890'123'456'789;
  imu.specific_force = v.vec(30.0);
  imu.specific_force[1] = -0.0;  // sign of zero must survive too
  imu.angular_rate = v.vec(3.0);
  imu.angular_rate[2] = std::numeric_limits<double>::denorm_min();
  imu.orientation = Eigen::Quaterniond(v.any(1), v.any(1), v.any(1), v.any(1)).normalized();
  return imu;
}

SatelliteObservation makeObservation(Values& v, GnssSystem system, int prn) {
  SatelliteObservation o;
  o.system = system;
  o.prn = prn;
  o.pseudorange = 2.0e7 + v.positive(5e6);
  o.sat_position = v.vec(2.6e7);
  o.sat_velocity = v.vec(4e3);
  o.satellite_clock = v.any(3e5);
  o.iono = v.positive(20);
  o.tropo = v.positive(10);
  o.elevation = v.any(1.5);
  o.azimuth = v.any(3.1);
  o.cn0 = v.positive(55);
  o.doppler = v.any(5e3);
  return o;
}

PseudorangeEpoch makeEpoch(Values& v, int satellites) {
  PseudorangeEpoch epoch;
  epoch.time = 1'400'000'000'000'000'000;
  for (int i = 0; i < satellites; ++i) {
    epoch.observations.push_back(makeObservation(v, kAllSystems[i % kNumSystems], 1 + i / kNumSystems));
  }
  return epoch;
}

void expectSameObservations(const PseudorangeEpoch& a, const PseudorangeEpoch& b) {
  EXPECT_EQ(a.time, b.time);
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t i = 0; i < a.observations.size(); ++i) {
    const SatelliteObservation& x = a.observations[i];
    const SatelliteObservation& y = b.observations[i];
    SCOPED_TRACE("observation " + std::to_string(i));
    EXPECT_EQ(x.system, y.system);
    EXPECT_EQ(x.prn, y.prn);
    EXPECT_EQ(bitsOf(x.pseudorange), bitsOf(y.pseudorange));
    expectSameBits(x.sat_position, y.sat_position, "sat_position");
    expectSameBits(x.sat_velocity, y.sat_velocity, "sat_velocity");
    EXPECT_EQ(bitsOf(x.satellite_clock), bitsOf(y.satellite_clock));
    EXPECT_EQ(bitsOf(x.iono), bitsOf(y.iono));
    EXPECT_EQ(bitsOf(x.tropo), bitsOf(y.tropo));
    EXPECT_EQ(bitsOf(x.elevation), bitsOf(y.elevation));
    EXPECT_EQ(bitsOf(x.azimuth), bitsOf(y.azimuth));
    EXPECT_EQ(bitsOf(x.cn0), bitsOf(y.cn0));
    EXPECT_EQ(bitsOf(x.doppler), bitsOf(y.doppler));
  }
}

// ---- round trips ------------------------------------------------------------------------------

TEST(Conversions, ImuRoundTripIsBitExactAndKeepsVehicleAndSeq) {
  Values v(1);
  const ImuSample imu = makeImu(v);
  const auto wire = toWire(imu, "car-7", 42);
  const Decoded<ImuSample> back = fromWire(*wire);
  ASSERT_TRUE(back.ok()) << back.reason();
  EXPECT_EQ(back.header().vehicle_id, "car-7");
  EXPECT_EQ(back.header().seq, 42u);
  EXPECT_EQ(back.header().time, imu.time);
  EXPECT_EQ(back.value().time, imu.time);
  expectSameBits(back.value().specific_force, imu.specific_force, "specific_force");
  expectSameBits(back.value().angular_rate, imu.angular_rate, "angular_rate");
  ASSERT_TRUE(back.value().orientation.has_value());
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(bitsOf(back.value().orientation->coeffs()[i]), bitsOf(imu.orientation->coeffs()[i]));
  }
}

TEST(Conversions, ImuWithoutOrientationArrivesWithout) {
  Values v(2);
  ImuSample imu = makeImu(v);
  imu.orientation.reset();
  const auto wire = toWire(imu, "car", 0);
  EXPECT_FALSE(wire->has_orientation);
  const Decoded<ImuSample> back = fromWire(*wire);
  ASSERT_TRUE(back.ok()) << back.reason();
  EXPECT_FALSE(back.value().orientation.has_value());
}

TEST(Conversions, PseudorangeEpochRoundTripIsBitExactForEverySystem) {
  Values v(3);
  const PseudorangeEpoch epoch = makeEpoch(v, 40);
  const auto wire = toWire(epoch, "car", 9);
  ASSERT_EQ(wire->observations._length, 40u);
  const Decoded<PseudorangeEpoch> back = fromWire(*wire);
  ASSERT_TRUE(back.ok()) << back.reason();
  expectSameObservations(back.value(), epoch);
}

TEST(Conversions, EmptyPseudorangeEpochIsValid) {
  PseudorangeEpoch epoch;
  epoch.time = 5;
  const Decoded<PseudorangeEpoch> back = fromWire(*toWire(epoch, "car", 0));
  ASSERT_TRUE(back.ok()) << back.reason();
  EXPECT_TRUE(back.value().observations.empty());
}

TEST(Conversions, PositionFixRoundTripIsBitExactWithAndWithoutCovariance) {
  Values v(4);
  PositionFix fix;
  fix.time = 77;
  fix.position = Vec3(-2418290.1234567, 5386410.7654321, 2404955.5);
  fix.hdop = 1.37;
  fix.num_satellites = 11;
  Mat3 a;
  for (int i = 0; i < 9; ++i) a.data()[i] = v.any(3);
  const Mat3 covariance = a * a.transpose();  // symmetric, as covariances are
  for (bool with_covariance : {false, true}) {
    SCOPED_TRACE(with_covariance ? "with covariance" : "without covariance");
    if (with_covariance) fix.covariance = covariance;
    const Decoded<PositionFix> back = fromWire(*toWire(fix, "car", 1));
    ASSERT_TRUE(back.ok()) << back.reason();
    EXPECT_EQ(back.value().time, fix.time);
    expectSameBits(back.value().position, fix.position, "position");
    EXPECT_EQ(bitsOf(back.value().hdop), bitsOf(fix.hdop));
    EXPECT_EQ(back.value().num_satellites, fix.num_satellites);
    ASSERT_EQ(back.value().covariance.has_value(), with_covariance);
    if (with_covariance) {
      for (int i = 0; i < 9; ++i) {
        EXPECT_EQ(bitsOf(back.value().covariance->data()[i]), bitsOf(covariance.data()[i])) << i;
      }
    }
  }
}

TEST(Conversions, OdometryRoundTripIsBitExactWithAndWithoutBodyVelocity) {
  Values v(41);
  OdometrySample odometry;
  odometry.time = 123456789;
  odometry.speed = v.any(1);
  odometry.yaw_rate = v.any(2);
  odometry.speed_variance = 0.0025;
  odometry.yaw_rate_variance = 3.0461741978670856e-06;
  for (bool with_velocity : {false, true}) {
    SCOPED_TRACE(with_velocity ? "with body velocity" : "without body velocity");
    if (with_velocity) odometry.body_velocity = v.vec(20);
    const auto wire = toWire(odometry, "car", 9);
    EXPECT_EQ(wire->seq, 9u);
    const Decoded<OdometrySample> back = fromWire(*wire);
    ASSERT_TRUE(back.ok()) << back.reason();
    EXPECT_EQ(back.header().vehicle_id, "car");
    EXPECT_EQ(back.value().time, odometry.time);
    EXPECT_EQ(bitsOf(back.value().speed), bitsOf(odometry.speed));
    EXPECT_EQ(bitsOf(back.value().yaw_rate), bitsOf(odometry.yaw_rate));
    EXPECT_EQ(bitsOf(back.value().speed_variance), bitsOf(odometry.speed_variance));
    EXPECT_EQ(bitsOf(back.value().yaw_rate_variance), bitsOf(odometry.yaw_rate_variance));
    ASSERT_EQ(back.value().body_velocity.has_value(), with_velocity);
    if (with_velocity) expectSameBits(*back.value().body_velocity, *odometry.body_velocity, "body_velocity");
  }
}

// ---- what cannot go on the wire -------------------------------------------------------------

TEST(Conversions, ToWireRefusesVehicleIdsTheWireCannotCarry) {
  ImuSample imu;
  EXPECT_THROW(toWire(imu, "", 0), std::invalid_argument);
  EXPECT_THROW(toWire(imu, std::string(33, 'x'), 0), std::invalid_argument);
  EXPECT_NO_THROW(toWire(imu, std::string(32, 'x'), 0));
}

TEST(Conversions, ToWireRefusesMoreSatellitesThanTheBound) {
  Values v(5);
  EXPECT_NO_THROW(toWire(makeEpoch(v, canyon_v1_MAX_SATELLITES), "car", 0));
  try {
    toWire(makeEpoch(v, canyon_v1_MAX_SATELLITES + 1), "car", 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("129 observations"), std::string::npos) << e.what();
  }
}

TEST(Conversions, ToWireRefusesPrnOutsideOneTo255) {
  Values v(6);
  PseudorangeEpoch epoch = makeEpoch(v, 2);
  epoch.observations[1].prn = 256;
  EXPECT_THROW(toWire(epoch, "car", 0), std::invalid_argument);
  epoch.observations[1].prn = 0;
  EXPECT_THROW(toWire(epoch, "car", 0), std::invalid_argument);
}

// ---- rejection on receipt -------------------------------------------------------------------

template <class T>
void expectRejected(const Decoded<T>& d, std::int32_t code, const std::string& mentions) {
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.code(), code) << d.reason();
  EXPECT_NE(d.reason().find(mentions), std::string::npos)
      << "reason '" << d.reason() << "' should mention '" << mentions << "'";
  EXPECT_THROW((void)d.value(), std::logic_error);
}

TEST(Conversions, NanSpecificForceIsRejectedNamingTheField) {
  Values v(7);
  auto wire = toWire(makeImu(v), "car", 3);
  wire->specific_force[2] = kNaN;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "specific_force[2] = nan");
}

TEST(Conversions, InfiniteAngularRateIsRejected) {
  Values v(8);
  auto wire = toWire(makeImu(v), "car", 3);
  wire->angular_rate[0] = -kInf;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "angular_rate[0] = -inf");
}

TEST(Conversions, NonUnitOrientationIsRejected) {
  Values v(9);
  auto wire = toWire(makeImu(v), "car", 3);
  for (double& q : wire->orientation_wxyz) q *= 2;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "unit quaternion");
}

TEST(Conversions, NegativeImuVarianceIsRejectedOnlyWhenTheCovarianceIsFlagged) {
  Values v(10);
  auto wire = toWire(makeImu(v), "car", 3);
  wire->angular_rate_covariance[4] = -1.0;
  EXPECT_TRUE(fromWire(*wire).ok()) << "an unflagged covariance is not read";
  wire->has_angular_rate_covariance = true;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "angular_rate_covariance[4]");
}

TEST(Conversions, EmptyVehicleIdIsRejected) {
  Values v(11);
  auto wire = toWire(makeImu(v), "car", 3);
  wire->vehicle_id[0] = '\0';
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_BAD_VEHICLE_ID, "vehicle_id");
}

TEST(Conversions, NegativeTimeIsRejected) {
  PositionFix fix;
  auto wire = toWire(fix, "car", 0);
  wire->time_ns = -1;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "time_ns = -1");
}

TEST(Conversions, UnknownSystemCodeIsRejected) {
  Values v(12);
  auto wire = toWire(makeEpoch(v, 6), "car", 0);
  wire->observations._buffer[4].system = 9;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_UNKNOWN_CODE, "observations[4].system = 9");
}

TEST(Conversions, SatelliteTwiceInOneEpochIsRejected) {
  Values v(13);
  auto wire = toWire(makeEpoch(v, 6), "car", 0);
  wire->observations._buffer[5].system = wire->observations._buffer[1].system;
  wire->observations._buffer[5].prn = wire->observations._buffer[1].prn;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_DUPLICATE, "appears twice");
}

TEST(Conversions, ObservationOutOfRangeIsRejectedNamingTheField) {
  Values v(14);
  struct Case {
    void (*spoil)(canyon_v1_SatelliteObservation&);
    const char* mentions;
  };
  const Case cases[] = {
      {[](canyon_v1_SatelliteObservation& o) { o.elevation_rad = 2.0; }, "elevation_rad = 2"},
      {[](canyon_v1_SatelliteObservation& o) { o.pseudorange_m = 0.0; }, "pseudorange_m = 0"},
      {[](canyon_v1_SatelliteObservation& o) { o.prn = 0; }, "prn = 0"},
      {[](canyon_v1_SatelliteObservation& o) { o.cn0_dbhz = -3; }, "cn0_dbhz = -3"},
      {[](canyon_v1_SatelliteObservation& o) { o.sat_velocity[1] = kNaN; }, "sat_velocity[1] = nan"},
      {[](canyon_v1_SatelliteObservation& o) { o.tropo_m = kInf; }, "tropo_m = inf"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.mentions);
    auto wire = toWire(makeEpoch(v, 3), "car", 0);
    c.spoil(wire->observations._buffer[2]);
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE,
                   std::string("observations[2].") + c.mentions);
  }
}

TEST(Conversions, SequenceLongerThanItsBoundIsRejected) {
  Values v(15);
  // Only a local, hand-built sample can exceed the bound: the deserializer refuses such data.
  auto wire = toWire(makeEpoch(v, canyon_v1_MAX_SATELLITES), "car", 0);
  wire->observations._length = canyon_v1_MAX_SATELLITES + 1;
  expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_BAD_COUNT, "129 satellites");
  wire->observations._length = canyon_v1_MAX_SATELLITES;
}

TEST(Conversions, InvalidPositionFixIsRejectedNamingTheField) {
  PositionFix fix;
  fix.covariance = Mat3::Identity();
  {
    auto wire = toWire(fix, "car", 0);
    wire->position[1] = kNaN;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "position[1] = nan");
  }
  {
    auto wire = toWire(fix, "car", 0);
    wire->covariance_upper[5] = -2;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "covariance_upper[5] = -2");
  }
  {
    auto wire = toWire(fix, "car", 0);
    wire->hdop = -1;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "hdop = -1");
  }
  {
    auto wire = toWire(fix, "car", 0);
    wire->num_satellites = -4;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "num_satellites = -4");
  }
}

TEST(Conversions, InvalidOdometryIsRejectedNamingTheField) {
  OdometrySample odometry;
  odometry.speed_variance = 0.01;
  odometry.yaw_rate_variance = 1e-4;
  odometry.body_velocity = Vec3::Zero();
  {
    auto wire = toWire(odometry, "car", 0);
    wire->speed_mps = kNaN;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "speed_mps = nan");
  }
  {
    auto wire = toWire(odometry, "car", 0);
    wire->yaw_rate_rps = std::numeric_limits<double>::infinity();
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "yaw_rate_rps = inf");
  }
  {
    auto wire = toWire(odometry, "car", 0);
    wire->speed_variance = 0;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "speed_variance = 0");
  }
  {
    auto wire = toWire(odometry, "car", 0);
    wire->yaw_rate_variance = -1e-6;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "yaw_rate_variance = -1e-06");
  }
  {
    auto wire = toWire(odometry, "car", 0);
    wire->body_velocity[2] = kNaN;
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_INVALID_VALUE, "body_velocity[2] = nan");
  }
  {
    // The velocity is not read when it is not flagged as present.
    auto wire = toWire(odometry, "car", 0);
    wire->has_body_velocity = false;
    wire->body_velocity[2] = kNaN;
    EXPECT_TRUE(fromWire(*wire).ok());
  }
  {
    auto wire = toWire(odometry, "car", 0);
    wire->vehicle_id[0] = '\0';
    expectRejected(fromWire(*wire), canyon_v1_DIAGNOSTIC_BAD_VEHICLE_ID, "vehicle_id is empty");
  }
}

TEST(Conversions, RejectionKeepsWhatADiagnosticNeeds) {
  Values v(16);
  auto wire = toWire(makeImu(v), "truck-2", 314);
  wire->specific_force[0] = kNaN;
  const Decoded<ImuSample> rejected = fromWire(*wire);
  ASSERT_FALSE(rejected.ok());
  EXPECT_EQ(rejected.header().vehicle_id, "truck-2");
  EXPECT_EQ(rejected.header().seq, 314u);
  EXPECT_EQ(rejected.header().time, wire->time_ns);

  const auto diagnostic = makeDiagnostic(topics::kImu, rejected, 5);
  EXPECT_STREQ(diagnostic->vehicle_id, "truck-2");
  EXPECT_STREQ(diagnostic->topic, topics::kImu);
  EXPECT_EQ(diagnostic->time_ns, wire->time_ns);
  EXPECT_EQ(diagnostic->seq, 5u);
  EXPECT_EQ(diagnostic->sample_seq, 314u);
  EXPECT_EQ(diagnostic->code, canyon_v1_DIAGNOSTIC_INVALID_VALUE);
  EXPECT_EQ(std::string(diagnostic->reason), rejected.reason());
}

TEST(Conversions, DiagnosticReasonIsCutToTheWireBound) {
  const std::string long_reason(1000, 'r');
  const auto diagnostic = makeDiagnostic("t", WireHeader{"car", 1, 2}, 1, long_reason, 0);
  EXPECT_EQ(std::string(diagnostic->reason), long_reason.substr(0, 256));
}

}  // namespace
}  // namespace canyon

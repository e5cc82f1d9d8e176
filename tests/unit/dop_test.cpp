#include "solver/gnss/dop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/geodesy.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;
const Vec3 kReceiver = geodeticToEcef({22.3 * kDeg, 114.17 * kDeg, 30.0});

SatelliteObservation satelliteAt(double elevation_deg, double azimuth_deg, GnssSystem system = GnssSystem::GPS,
                                 double distance = 2.2e7) {
  const double el = elevation_deg * kDeg, az = azimuth_deg * kDeg;
  const Vec3 enu(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
  SatelliteObservation obs;
  obs.system = system;
  obs.sat_position = kReceiver + distance * enuToEcefRotation(kReceiver) * enu;
  return obs;
}

// One satellite at the zenith and four at elevation e on the cardinal azimuths. With s = sin e and
// c = cos e, G^T G is diagonal in east and north (2c^2 each) and couples up with the clock:
// [[1 + 4s^2, -(1 + 4s)], [-(1 + 4s), 5]], determinant 4(1 - s)^2. Hence
//   HDOP = 1/c, VDOP = sqrt(5) / (2(1 - s)), clock variance (1 + 4s^2) / (4(1 - s)^2).
std::vector<SatelliteObservation> zenithAndFourAt(double e_deg) {
  return {satelliteAt(90, 0), satelliteAt(e_deg, 0), satelliteAt(e_deg, 90), satelliteAt(e_deg, 180),
          satelliteAt(e_deg, 270)};
}

TEST(Dop, MatchesClosedFormForZenithPlusFourCardinalSatellites) {
  for (double e_deg : {20.0, 30.0, 45.0}) {
    const double s = std::sin(e_deg * kDeg), c = std::cos(e_deg * kDeg);
    const double q_h = 1 / (c * c), q_u = 5 / (4 * (1 - s) * (1 - s)), q_clock = (1 + 4 * s * s) / (4 * (1 - s) * (1 - s));
    const Dop dop = computeDop(kReceiver, zenithAndFourAt(e_deg));
    ASSERT_TRUE(dop.valid);
    EXPECT_NEAR(dop.hdop, std::sqrt(q_h), 1e-9) << e_deg;
    EXPECT_NEAR(dop.vdop, std::sqrt(q_u), 1e-9) << e_deg;
    EXPECT_NEAR(dop.pdop, std::sqrt(q_h + q_u), 1e-9) << e_deg;
    EXPECT_NEAR(dop.gdop, std::sqrt(q_h + q_u + q_clock), 1e-9) << e_deg;
  }
  // At e = 30 deg: HDOP = 2/sqrt(3), VDOP = sqrt(5), GDOP = sqrt(4/3 + 5 + 2).
  const Dop at30 = computeDop(kReceiver, zenithAndFourAt(30));
  EXPECT_NEAR(at30.gdop, std::sqrt(4.0 / 3 + 7), 1e-9);
}

TEST(Dop, DistanceToTheSatelliteDoesNotMatter) {
  auto sats = zenithAndFourAt(30);
  const Dop near = computeDop(kReceiver, sats);
  sats[2] = satelliteAt(30, 90, GnssSystem::GPS, 3.5e7);
  EXPECT_NEAR(computeDop(kReceiver, sats).gdop, near.gdop, 1e-9);
}

TEST(Dop, LoneSatelliteOfASecondSystemOnlyFeedsItsOwnClock) {
  auto sats = zenithAndFourAt(30);
  const Dop one_system = computeDop(kReceiver, sats);
  sats.push_back(satelliteAt(60, 45, GnssSystem::Galileo));
  const Dop two_systems = computeDop(kReceiver, sats);
  ASSERT_TRUE(two_systems.valid);
  EXPECT_NEAR(two_systems.pdop, one_system.pdop, 1e-9);
  EXPECT_NEAR(two_systems.hdop, one_system.hdop, 1e-9);
  EXPECT_GT(two_systems.gdop, one_system.gdop);
}

TEST(Dop, MoreSatellitesNeverWorsenPdop) {
  auto sats = zenithAndFourAt(30);
  const double before = computeDop(kReceiver, sats).pdop;
  sats.push_back(satelliteAt(15, 135));
  EXPECT_LT(computeDop(kReceiver, sats).pdop, before);
}

TEST(Dop, InvalidWithTooFewSatellitesOrDegenerateGeometry) {
  EXPECT_FALSE(computeDop(kReceiver, {satelliteAt(90, 0), satelliteAt(30, 0), satelliteAt(30, 120)}).valid);
  // Two constellations need five satellites.
  EXPECT_FALSE(computeDop(kReceiver, {satelliteAt(90, 0), satelliteAt(30, 0), satelliteAt(30, 120),
                                      satelliteAt(30, 240, GnssSystem::BeiDou)})
                   .valid);
  // All in one direction: the position is not observable across the line of sight.
  EXPECT_FALSE(computeDop(kReceiver, {satelliteAt(50, 10, GnssSystem::GPS, 2e7), satelliteAt(50, 10, GnssSystem::GPS, 2.1e7),
                                      satelliteAt(50, 10, GnssSystem::GPS, 2.2e7), satelliteAt(50, 10, GnssSystem::GPS, 2.3e7)})
                   .valid);
  // A satellite on the receiver has no line of sight.
  auto sats = zenithAndFourAt(30);
  sats[0].sat_position = kReceiver;
  EXPECT_FALSE(computeDop(kReceiver, sats).valid);
  EXPECT_FALSE(computeDop(Vec3(std::nan(""), 0, 0), zenithAndFourAt(30)).valid);
}

}  // namespace
}  // namespace canyon

// The simulator's nominal constellations and atmospheric delays.
#include <gtest/gtest.h>

#include <cmath>

#include "clients/sim/atmosphere.h"
#include "clients/sim/constellation.h"
#include "solver/geodesy.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;

TEST(SimOrbit, ConstellationsHaveTheNominalSizesAndRadii) {
  const auto all = sim::nominalConstellation(true, true, true);
  int gps = 0, beidou = 0;
  for (const auto& o : all) {
    const double radius = sim::satelliteState(o, 12345.0).position.norm();
    if (o.system == GnssSystem::GPS) {
      ++gps;
      EXPECT_NEAR(radius, 26559.7e3, 1e-3);
      EXPECT_NEAR(2 * M_PI / o.mean_motion, 43082, 10);  // about half a sidereal day
    } else {
      ++beidou;
    }
  }
  EXPECT_EQ(gps, 24);
  EXPECT_EQ(beidou, 24 + 5 + 3);
  EXPECT_EQ(sim::nominalConstellation(false, true, false).size(), 24u);
}

TEST(SimOrbit, GlonassHasTwentyFourSlotsInThreePlanesAt64_8Degrees) {
  const auto glonass = sim::glonassConstellation();
  ASSERT_EQ(glonass.size(), 24u);
  for (const auto& o : glonass) {
    EXPECT_EQ(o.system, GnssSystem::GLONASS);
    EXPECT_NEAR(sim::satelliteState(o, 777.0).position.norm(), 25510e3, 1e-3);
    EXPECT_NEAR(o.inclination / kDeg, 64.8, 1e-12);
    // 17 revolutions in 8 sidereal days: 11 h 15 min 44 s.
    EXPECT_NEAR(2 * M_PI / o.mean_motion, 8 * 86164.1 / 17, 10);
    const Vec3 v = sim::satelliteState(o, 5000).velocity;
    const Vec3 numeric = (sim::satelliteState(o, 5000.01).position - sim::satelliteState(o, 4999.99).position) / 0.02;
    EXPECT_LT((v - numeric).norm(), 1e-4) << o.prn;
  }
  // Three planes: the ascending nodes take three values, 120 deg apart.
  EXPECT_NEAR(std::remainder(glonass[8].node_longitude - glonass[0].node_longitude, 2 * M_PI) / kDeg, 120, 1e-9);
  EXPECT_NEAR(std::remainder(glonass[16].node_longitude - glonass[8].node_longitude, 2 * M_PI) / kDeg, 120, 1e-9);
  EXPECT_EQ(glonass[7].node_longitude, glonass[0].node_longitude);
}

TEST(SimOrbit, VelocityIsTheDerivativeOfPosition) {
  for (const auto& o : sim::nominalConstellation(true, true, true)) {
    const double t = 5000, h = 0.01;
    const Vec3 numeric = (sim::satelliteState(o, t + h).position - sim::satelliteState(o, t - h).position) / (2 * h);
    EXPECT_LT((sim::satelliteState(o, t).velocity - numeric).norm(), 1e-4) << systemLetter(o.system) << o.prn;
  }
}

TEST(SimOrbit, GeostationarySatellitesStayAboveTheirLongitude) {
  for (const auto& o : sim::nominalConstellation(false, false, true)) {
    if (o.inclination != 0) continue;
    const Vec3 a = sim::satelliteState(o, 0).position, b = sim::satelliteState(o, 86400).position;
    EXPECT_LT((a - b).norm(), 1e-3);
    EXPECT_NEAR(sim::satelliteState(o, 0).velocity.norm(), 0, 1e-6);
  }
  const auto c01 = sim::nominalConstellation(false, false, true).front();
  const Vec3 p = sim::satelliteState(c01, 1000).position;
  EXPECT_NEAR(std::atan2(p.y(), p.x()) / kDeg, 140.0, 1e-9);
}

TEST(SimOrbit, InclinedGeosynchronousSatellitesCrossTheEquatorAt118East) {
  for (const auto& o : sim::nominalConstellation(false, false, true)) {
    if (o.inclination == 0) continue;
    // Satellite k crosses its ascending node k/3 of a sidereal day after the epoch.
    const double t = -o.argument_of_latitude / o.mean_motion;
    const Vec3 p = sim::satelliteState(o, t).position;
    EXPECT_NEAR(p.z(), 0, 1e-3);
    EXPECT_NEAR(std::remainder(std::atan2(p.y(), p.x()) / kDeg - 118.0, 360.0), 0, 1e-6);
  }
}

TEST(SimAtmosphere, TroposphereIsAboutTwoPointFourMetresAtZenithAndGrowsAsOneOverSinElevation) {
  AtmosphereOptions a;
  const double zenith = sim::troposphericDelay(a, 22.3 * kDeg, 10, M_PI / 2);
  EXPECT_NEAR(zenith, 2.4, 0.15);
  EXPECT_NEAR(sim::troposphericDelay(a, 22.3 * kDeg, 10, 30 * kDeg), 2 * zenith, 1e-9);
  EXPECT_LT(sim::troposphericDelay(a, 22.3 * kDeg, 2000, M_PI / 2), zenith);  // less air above
}

TEST(SimAtmosphere, IonospherePeaksInTheAfternoonAndGrowsTowardsTheHorizon) {
  AtmosphereOptions a;
  const double lon = 114.17 * kDeg;
  const double hours_to_gps = -lon / (2 * M_PI) * 24;  // local time = GPS time + longitude
  auto atLocalHour = [&](double hour, double el) {
    return sim::ionosphericDelay(a, (hour + hours_to_gps) * 3600 + 86400 * 10, lon, el, 1575.42e6);
  };
  const double zenith_obliquity = 1 + 16 * std::pow(0.53 - 0.5, 3);
  EXPECT_NEAR(atLocalHour(14, M_PI / 2), (a.iono_night_vertical_m + a.iono_day_amplitude_m) * zenith_obliquity, 1e-9);
  EXPECT_NEAR(atLocalHour(2, M_PI / 2), a.iono_night_vertical_m * zenith_obliquity, 1e-9);
  EXPECT_LT(atLocalHour(10, M_PI / 2), atLocalHour(14, M_PI / 2));
  EXPECT_GT(atLocalHour(14, 10 * kDeg), 2.5 * atLocalHour(14, M_PI / 2));  // obliquity near 2.7
  // BeiDou B1I is a little lower in frequency, so a little more delayed.
  const double t = (14 + hours_to_gps) * 3600;
  EXPECT_NEAR(sim::ionosphericDelay(a, t, lon, 1.0, 1561.098e6) / sim::ionosphericDelay(a, t, lon, 1.0, 1575.42e6),
              std::pow(1575.42 / 1561.098, 2), 1e-12);
}

}  // namespace
}  // namespace canyon

// Satellite position, velocity and clock from broadcast ephemerides (IS-GPS-200 and the BeiDou
// GEO branch): velocities are the derivative of positions, the relativistic and clock terms follow
// their formulas, a geostationary BeiDou satellite stays over one point.
#include "solver/gnss/ephemeris_orbit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/geodesy.h"
#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr GpsNanos kToe = 2381LL * kNanosPerWeek + 410400LL * kNanosPerSecond;  // a Thursday, 18:00

BroadcastEphemeris gpsLikeEphemeris() {
  BroadcastEphemeris e;
  e.system = GnssSystem::GPS;
  e.prn = 10;
  e.toe = e.toc = kToe;
  e.toe_sow = gpsTowOf(kToe);
  e.sqrt_a = 5153.6;
  e.e = 0.012;
  e.i0 = 0.96;
  e.omega0 = -1.2;
  e.omega = 0.7;
  e.m0 = 2.1;
  e.delta_n = 4.5e-9;
  e.omega_dot = -8.1e-9;
  e.idot = 3e-10;
  e.cuc = 2e-6;
  e.cus = 7e-6;
  e.cic = 1e-7;
  e.cis = -9e-8;
  e.crc = 250.0;
  e.crs = 40.0;
  e.af0 = 1.2e-4;
  e.af1 = -3e-12;
  e.af2 = 0;
  return e;
}

Vec3 numericVelocity(const BroadcastEphemeris& e, GpsNanos t) {
  const GpsNanos h = kNanosPerSecond / 2;
  return (satelliteState(e, t + h).position - satelliteState(e, t - h).position) / 1.0;
}

TEST(EphemerisOrbitTest, VelocityIsTheTimeDerivativeOfPosition) {
  const BroadcastEphemeris e = gpsLikeEphemeris();
  for (double dt : {-5400.0, -60.0, 0.0, 900.0, 7000.0}) {
    const GpsNanos t = kToe + fromSeconds(dt);
    const Vec3 analytic = satelliteState(e, t).velocity;
    const Vec3 numeric = numericVelocity(e, t);
    EXPECT_LT((analytic - numeric).norm(), 1e-3) << "at toe + " << dt << " s";
    EXPECT_GT(analytic.norm(), 1000.0);  // an ECEF MEO speed of a few km/s
  }
}

TEST(EphemerisOrbitTest, CircularOrbitWithoutPerturbationsHasTheSemiMajorAxisAsRadius) {
  BroadcastEphemeris e = gpsLikeEphemeris();
  e.e = 0;
  e.cuc = e.cus = e.cic = e.cis = e.crc = e.crs = 0;
  for (double dt : {0.0, 3000.0, -3000.0}) {
    const SatelliteState s = satelliteState(e, kToe + fromSeconds(dt));
    EXPECT_NEAR(s.position.norm(), e.sqrt_a * e.sqrt_a, 1e-6);
    EXPECT_EQ(s.relativistic, 0.0);
  }
}

TEST(EphemerisOrbitTest, RelativisticTermIsFTimesESqrtASinE) {
  const BroadcastEphemeris e = gpsLikeEphemeris();
  const SatelliteState s = satelliteState(e, kToe);
  // At toe the eccentric anomaly solves E - e sin E = M0.
  double ek = e.m0;
  for (int i = 0; i < 50; ++i) ek = e.m0 + e.e * std::sin(ek);
  const double expected = -4.442807633e-10 * e.e * e.sqrt_a * std::sin(ek);
  EXPECT_NEAR(s.relativistic, expected, 1e-15);
  EXPECT_NEAR(s.clock_bias, e.af0 + expected, 1e-15);
  EXPECT_GT(std::abs(s.relativistic) * kSpeedOfLight, 1.0);  // metres: not negligible
}

TEST(EphemerisOrbitTest, ClockPolynomialIsEvaluatedFromToc) {
  BroadcastEphemeris e = gpsLikeEphemeris();
  e.e = 0;  // no relativistic part
  e.af1 = 2e-11;
  e.af2 = 1e-18;
  e.toc = kToe - fromSeconds(600);
  const SatelliteState s = satelliteState(e, kToe + fromSeconds(1200));
  const double dt = 1800;
  EXPECT_NEAR(s.clock_bias, e.af0 + e.af1 * dt + e.af2 * dt * dt, 1e-16);
  EXPECT_NEAR(s.clock_drift, e.af1 + 2 * e.af2 * dt, 1e-20);
}

TEST(EphemerisOrbitTest, TimeFromToeWrapsAcrossTheWeekBoundary) {
  BroadcastEphemeris e = gpsLikeEphemeris();
  e.toe = e.toc = 2381LL * kNanosPerWeek + 604000LL * kNanosPerSecond;  // near the end of the week
  e.toe_sow = 604000;
  const GpsNanos after = 2382LL * kNanosPerWeek + 200LL * kNanosPerSecond;  // 1000 s later, next week
  const SatelliteState s = satelliteState(e, after);
  EXPECT_NEAR(s.clock_bias - s.relativistic, e.af0 + e.af1 * 1000.0, 1e-15);
}

// Geostationary elements as the BeiDou ICD's GEO branch expects them: the orbit is described in a
// frame that R_X(-5 deg) turns into the equatorial one, so an equatorial orbit appears inclined
// by 5 deg with its ascending node at 180 deg of that frame (fixed there: Omega0 = pi +
// omega_e toe); mean motion = the Earth's rotation.
BroadcastEphemeris beidouGeoEphemeris(double longitude) {
  BroadcastEphemeris e;
  e.system = GnssSystem::BeiDou;
  e.prn = 3;
  e.toe = e.toc = kToe;
  e.toe_sow = beidouSowOf(kToe);
  const double mu = orbitConstants(GnssSystem::BeiDou).mu;
  const double w = orbitConstants(GnssSystem::BeiDou).earth_rotation;
  const double a = std::cbrt(mu / (w * w));
  e.sqrt_a = std::sqrt(a);
  e.i0 = 5.0 * M_PI / 180.0;
  e.omega0 = M_PI + w * e.toe_sow;
  e.omega = 0;
  e.m0 = longitude - M_PI;  // argument of latitude from that node: at tk = 0 the satellite is at `longitude`
  return e;
}

TEST(EphemerisOrbitTest, BeidouGeostationarySatelliteStaysAboveOnePointOfTheEquator) {
  const BroadcastEphemeris e = beidouGeoEphemeris(140.0 * M_PI / 180.0);
  ASSERT_TRUE(isBeidouGeostationary(e.system, e.prn));
  const SatelliteState first = satelliteState(e, kToe);
  const Geodetic g = ecefToGeodetic(first.position);
  EXPECT_NEAR(g.latitude, 0.0, 1e-9);
  EXPECT_NEAR(g.longitude, 140.0 * M_PI / 180.0, 1e-9);
  for (double dt : {600.0, 3600.0, -3600.0}) {
    const SatelliteState s = satelliteState(e, kToe + fromSeconds(dt));
    EXPECT_LT((s.position - first.position).norm(), 1.0) << "at toe + " << dt << " s";
    EXPECT_LT(s.velocity.norm(), 1e-3);
    EXPECT_LT((s.velocity - numericVelocity(e, kToe + fromSeconds(dt))).norm(), 1e-4);
  }
}

TEST(EphemerisOrbitTest, TheGeoBranchAppliesOnlyToBeidouGeostationaryPrns) {
  EXPECT_TRUE(isBeidouGeostationary(GnssSystem::BeiDou, 1));
  EXPECT_TRUE(isBeidouGeostationary(GnssSystem::BeiDou, 5));
  EXPECT_TRUE(isBeidouGeostationary(GnssSystem::BeiDou, 60));
  EXPECT_FALSE(isBeidouGeostationary(GnssSystem::BeiDou, 6));   // IGSO
  EXPECT_FALSE(isBeidouGeostationary(GnssSystem::BeiDou, 42));  // MEO
  EXPECT_FALSE(isBeidouGeostationary(GnssSystem::GPS, 3));
  // The same elements through the MEO/IGSO equations do not stay put: the branch matters.
  BroadcastEphemeris e = beidouGeoEphemeris(140.0 * M_PI / 180.0);
  e.prn = 30;
  const Vec3 p0 = satelliteState(e, kToe).position;
  const Vec3 p1 = satelliteState(e, kToe + fromSeconds(3600)).position;
  EXPECT_GT((p1 - p0).norm(), 1000.0);
}

}  // namespace
}  // namespace canyon

// The broadcast ionosphere models (GPS and BeiDou Klobuchar) and the Saastamoinen troposphere:
// night-time floors, daytime growth, elevation mapping, frequency scaling, height dependence.
#include <gtest/gtest.h>

#include <cmath>

#include "clients/adapters/ubx_signals.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/gnss/klobuchar.h"
#include "solver/gnss/saastamoinen.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Geodetic kBoulder{40.0967 * kDeg, -105.1472 * kDeg, 1601.4};

// Typical broadcast values (order of magnitude of real GPS page 18 data).
KlobucharCoefficients typicalCoefficients() {
  KlobucharCoefficients k;
  k.alpha = {1.2e-8, 1.5e-8, -6.0e-8, -1.2e-7};
  k.beta = {1.1e5, 1.3e5, -6.6e4, -4.0e5};
  return k;
}

// GPS time of week at which the local time at longitude lon (rad) is `hour`.
double towAtLocalHour(double lon, double hour) {
  double t = hour * 3600.0 - lon / M_PI * 43200.0;
  t = std::fmod(t, 86400.0);
  return (t < 0 ? t + 86400.0 : t) + 4 * 86400.0;  // a Thursday
}

TEST(EphemerisAtmosphereTest, GpsKlobucharAtNightIsTheFiveNanosecondFloor) {
  const double tow = towAtLocalHour(kBoulder.longitude, 2.0);
  const double zenith = gpsKlobucharDelay(typicalCoefficients(), kBoulder, 90 * kDeg, 0, tow);
  const double f = 1 + 16 * std::pow(0.53 - 0.5, 3);
  EXPECT_NEAR(zenith, 5e-9 * f * kSpeedOfLight, 1e-9);
}

TEST(EphemerisAtmosphereTest, GpsKlobucharGrowsTowardsAfternoonAndLowElevation) {
  const KlobucharCoefficients k = typicalCoefficients();
  const double night = gpsKlobucharDelay(k, kBoulder, 90 * kDeg, 0, towAtLocalHour(kBoulder.longitude, 2.0));
  const double afternoon = gpsKlobucharDelay(k, kBoulder, 90 * kDeg, 0, towAtLocalHour(kBoulder.longitude, 14.0));
  const double low = gpsKlobucharDelay(k, kBoulder, 15 * kDeg, 0, towAtLocalHour(kBoulder.longitude, 14.0));
  EXPECT_GT(afternoon, night + 1.0);
  EXPECT_GT(low, 1.5 * afternoon);  // the obliquity factor F is 2.4 at 15 deg; the pierce point moves too
  EXPECT_LT(low, 40.0);
}

TEST(EphemerisAtmosphereTest, BeidouKlobucharAtNightIsTheFloorMappedToTheSlant) {
  const KlobucharCoefficients k = typicalCoefficients();
  const double bdt = towAtLocalHour(kBoulder.longitude, 2.0);
  EXPECT_NEAR(beidouKlobucharDelay(k, kBoulder, 90 * kDeg, 0, bdt), 5e-9 * kSpeedOfLight, 1e-6);
  const double el = 30 * kDeg;
  const double ratio = 6378.0 / (6378.0 + 375.0) * std::cos(el);
  EXPECT_NEAR(beidouKlobucharDelay(k, kBoulder, el, 0, bdt), 5e-9 * kSpeedOfLight / std::sqrt(1 - ratio * ratio), 1e-6);
  EXPECT_GT(beidouKlobucharDelay(k, kBoulder, 90 * kDeg, 0, towAtLocalHour(kBoulder.longitude, 14.0)),
            5e-9 * kSpeedOfLight + 1.0);
}

TEST(EphemerisAtmosphereTest, IonosphereDelayScalesWithTheInverseSquareOfTheFrequency) {
  IonosphereCoefficients c;
  c.gps = typicalCoefficients();
  const GpsNanos t = 2381LL * 604800 * kNanosPerSecond + fromSeconds(towAtLocalHour(kBoulder.longitude, 13.0));
  const double l1 = *ionosphereDelay(c, kBoulder, 40 * kDeg, 1.0, t, kFrequencyL1);
  const double l5 = *ionosphereDelay(c, kBoulder, 40 * kDeg, 1.0, t, 1176.45e6);
  EXPECT_NEAR(l5 / l1, std::pow(1575.42 / 1176.45, 2), 1e-12);
}

TEST(EphemerisAtmosphereTest, IonosphereDelayFallsBackToBeidouCoefficientsAndElseToNothing) {
  IonosphereCoefficients c;
  const GpsNanos t = 2381LL * 604800 * kNanosPerSecond;
  EXPECT_FALSE(ionosphereDelay(c, kBoulder, 40 * kDeg, 0, t, kFrequencyL1));
  c.beidou = typicalCoefficients();
  const auto from_beidou = ionosphereDelay(c, kBoulder, 40 * kDeg, 0, t, kFrequencyB1I);
  ASSERT_TRUE(from_beidou);
  EXPECT_DOUBLE_EQ(*from_beidou, beidouKlobucharDelay(*c.beidou, kBoulder, 40 * kDeg, 0, beidouSowOf(t)));
  EXPECT_FALSE(ionosphereDelay(c, kBoulder, 40 * kDeg, 0, t, 0.0));
}

TEST(EphemerisAtmosphereTest, SaastamoinenZenithDelayIsAboutTwoPointThreeMetresAtSeaLevel) {
  const Geodetic sea{45 * kDeg, 0, 0};
  const double zenith = saastamoinenDelay(sea, 90 * kDeg);
  EXPECT_GT(zenith, 2.3);
  EXPECT_LT(zenith, 2.6);
  // Hydrostatic part at 1013.25 hPa and 45 deg latitude: 0.0022768 * 1013.25 = 2.307 m.
  SaastamoinenOptions dry;
  dry.relative_humidity = 0;
  EXPECT_NEAR(saastamoinenDelay(sea, 90 * kDeg, dry), 0.0022768 * 1013.25, 1e-3);
}

TEST(EphemerisAtmosphereTest, SaastamoinenShrinksWithHeightAndGrowsAsOneOverSinElevation) {
  const double at_boulder = saastamoinenDelay(kBoulder, 90 * kDeg);
  EXPECT_LT(at_boulder, saastamoinenDelay(Geodetic{kBoulder.latitude, kBoulder.longitude, 0}, 90 * kDeg) - 0.3);
  EXPECT_NEAR(saastamoinenDelay(kBoulder, 30 * kDeg), at_boulder / std::sin(30 * kDeg), 1e-9);
  EXPECT_EQ(saastamoinenDelay(kBoulder, -1 * kDeg), 0.0);
  EXPECT_EQ(saastamoinenDelay(Geodetic{0, 0, 20000}, 90 * kDeg), 0.0);
  EXPECT_NEAR(saastamoinenDelay(kBoulder, 0.5 * kDeg), saastamoinenDelay(kBoulder, 3 * kDeg), 1e-12);
}

}  // namespace
}  // namespace canyon

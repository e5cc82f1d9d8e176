#include "solver/geodesy.h"

#include <gtest/gtest.h>

namespace canyon {
namespace {

TEST(Geodesy, EcefGeodeticRoundTripIsExact) {
  const Geodetic hk{22.3 * M_PI / 180, 114.17 * M_PI / 180, 30.0};
  const Vec3 ecef = geodeticToEcef(hk);
  const Geodetic back = ecefToGeodetic(ecef);
  EXPECT_NEAR(back.latitude, hk.latitude, 1e-12);
  EXPECT_NEAR(back.longitude, hk.longitude, 1e-12);
  EXPECT_NEAR(back.height, hk.height, 1e-6);
}

TEST(Geodesy, EnuRotationIsOrthonormalWithUpAlongEllipsoidNormal) {
  const Mat3 r = enuToEcefRotation(0.4, 2.0);
  EXPECT_TRUE((r.transpose() * r).isIdentity(1e-14));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  const Geodetic g{0.4, 2.0, 0.0};
  const Vec3 up_by_height = (geodeticToEcef({0.4, 2.0, 1.0}) - geodeticToEcef(g));
  EXPECT_TRUE(up_by_height.isApprox(r.col(2), 1e-7));
}

TEST(Geodesy, NormalGravityPointsDownWithNormalMagnitude) {
  const Vec3 p = geodeticToEcef({22.3 * M_PI / 180, 114.17 * M_PI / 180, 0.0});
  const Vec3 g = normalGravityEcef(p);
  const Vec3 up = enuToEcefRotation(p).col(2);
  EXPECT_NEAR(g.norm(), 9.788, 0.002);      // normal gravity at 22.3 deg latitude
  EXPECT_LT(g.normalized().dot(up), -0.99999);
}

TEST(Geodesy, LookAnglesOfSatelliteOverheadAndNorth) {
  const Vec3 rx = geodeticToEcef({0.5, 1.0, 0.0});
  const Mat3 r = enuToEcefRotation(rx);
  const LookAngles up = lookAngles(rx, rx + 2e7 * r.col(2));
  EXPECT_NEAR(up.elevation, M_PI / 2, 1e-9);
  const LookAngles north = lookAngles(rx, rx + 2e7 * r.col(1) + 1e6 * r.col(2));
  EXPECT_NEAR(north.azimuth, 0.0, 1e-9);
  EXPECT_NEAR(north.elevation, std::atan2(1e6, 2e7), 1e-9);
}

TEST(EnuFrame, RoundTrip) {
  const EnuFrame f(geodeticToEcef({0.39, 1.99, 10.0}));
  const Vec3 enu(120.0, -45.0, 3.0);
  EXPECT_TRUE(f.toEnu(f.toEcef(enu)).isApprox(enu, 1e-9));
}

}  // namespace
}  // namespace canyon

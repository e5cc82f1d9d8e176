#include "solver/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

namespace canyon {
namespace {
constexpr double kDeg = M_PI / 180.0;
const GeographicLib::Geocentric& earth() { return GeographicLib::Geocentric::WGS84(); }
const GeographicLib::NormalGravity& gravityModel() { return GeographicLib::NormalGravity::WGS84(); }
}  // namespace

Geodetic ecefToGeodetic(const Vec3& ecef) {
  double lat, lon, h;
  earth().Reverse(ecef.x(), ecef.y(), ecef.z(), lat, lon, h);
  return {lat * kDeg, lon * kDeg, h};
}

Vec3 geodeticToEcef(const Geodetic& g) {
  Vec3 out;
  earth().Forward(g.latitude / kDeg, g.longitude / kDeg, g.height, out.x(), out.y(), out.z());
  return out;
}

Mat3 enuToEcefRotation(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Mat3 r;
  r << -so, -sl * co, cl * co,
        co, -sl * so, cl * so,
        0.0, cl, sl;
  return r;
}

Mat3 enuToEcefRotation(const Vec3& ecef_origin) {
  const Geodetic g = ecefToGeodetic(ecef_origin);
  return enuToEcefRotation(g.latitude, g.longitude);
}

EnuFrame::EnuFrame(const Vec3& ecef_origin) : origin_(ecef_origin), r_gl_(enuToEcefRotation(ecef_origin)) {}
Vec3 EnuFrame::toEnu(const Vec3& ecef) const { return r_gl_.transpose() * (ecef - origin_); }
Vec3 EnuFrame::toEcef(const Vec3& enu) const { return origin_ + r_gl_ * enu; }

Vec3 normalGravityEcef(const Vec3& ecef) {
  Vec3 g;
  // U() returns gravity (gravitational plus centrifugal) in the Earth-fixed frame.
  gravityModel().U(ecef.x(), ecef.y(), ecef.z(), g.x(), g.y(), g.z());
  return g;
}

LookAngles lookAngles(const Vec3& receiver_ecef, const Vec3& satellite_ecef) {
  const Vec3 enu = enuToEcefRotation(receiver_ecef).transpose() * (satellite_ecef - receiver_ecef);
  LookAngles out;
  out.elevation = std::atan2(enu.z(), std::hypot(enu.x(), enu.y()));
  out.azimuth = std::atan2(enu.x(), enu.y());
  if (out.azimuth < 0) out.azimuth += 2 * M_PI;
  if (out.azimuth >= 2 * M_PI) out.azimuth = 0;  // -0 rounds up to exactly 2 pi
  return out;
}

}  // namespace canyon

#pragma once
// WGS84 geodesy on GeographicLib: ECEF <-> geodetic <-> ENU, the local-to-ECEF rotation R_GL of
// the paper's (5), and normal gravity expressed in ECEF.
#include "solver/measurements.h"

namespace canyon {

struct Geodetic {
  double latitude = 0;   // rad
  double longitude = 0;  // rad
  double height = 0;     // m above the ellipsoid
};

constexpr double kSpeedOfLight = 299792458.0;       // m/s
constexpr double kEarthRotationRate = 7.2921151467e-5;  // rad/s (WGS84)

Geodetic ecefToGeodetic(const Vec3& ecef);
Vec3 geodeticToEcef(const Geodetic& g);

// Columns are the east, north and up unit vectors at (lat, lon) in ECEF: v_ecef = R_GL * v_enu.
Mat3 enuToEcefRotation(double latitude, double longitude);
Mat3 enuToEcefRotation(const Vec3& ecef_origin);

// A fixed local tangent frame for evaluation and plots.
class EnuFrame {
 public:
  explicit EnuFrame(const Vec3& ecef_origin);
  Vec3 toEnu(const Vec3& ecef) const;
  Vec3 toEcef(const Vec3& enu) const;
  const Vec3& origin() const { return origin_; }

 private:
  Vec3 origin_;
  Mat3 r_gl_;
};

// Normal gravity (gravitation plus centrifugal) of the WGS84 ellipsoid at an ECEF point, in ECEF,
// m/s^2. A stationary accelerometer measures -gravity.
Vec3 normalGravityEcef(const Vec3& ecef);

// Elevation and azimuth (rad) of a satellite seen from a receiver.
struct LookAngles {
  double elevation = 0;
  double azimuth = 0;
};
LookAngles lookAngles(const Vec3& receiver_ecef, const Vec3& satellite_ecef);

}  // namespace canyon

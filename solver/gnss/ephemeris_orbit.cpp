#include "solver/gnss/ephemeris_orbit.h"

#include <cmath>

#include "solver/geodesy.h"

namespace canyon {
namespace {

constexpr double kHalfWeek = 302400.0;

double wrapHalfWeek(double dt) {
  if (dt > kHalfWeek) return dt - 2 * kHalfWeek;
  if (dt < -kHalfWeek) return dt + 2 * kHalfWeek;
  return dt;
}

// Rotation of a vector about x / z by `angle` in the ICDs' frame-rotation convention:
// R(angle) = [[1, 0, 0], [0, cos, sin], [0, -sin, cos]] (and its z counterpart).
Mat3 frameRotationX(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 r;
  r << 1, 0, 0, 0, c, s, 0, -s, c;
  return r;
}
Mat3 frameRotationZ(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 r;
  r << c, s, 0, -s, c, 0, 0, 0, 1;
  return r;
}

struct OrbitPlane {
  Vec3 position_inertial_node;  // in the frame whose x axis points at the node (before the Omega rotation)
  double radius = 0, argument_of_latitude = 0, inclination = 0;
  double eccentric_anomaly = 0;
  // time derivatives
  double radius_rate = 0, argument_rate = 0, inclination_rate = 0;
};

OrbitPlane orbitInPlane(const BroadcastEphemeris& eph, double tk, double mu) {
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double n = std::sqrt(mu / (a * a * a)) + eph.delta_n;
  const double mk = eph.m0 + n * tk;
  double ek = mk;
  for (int i = 0; i < 30; ++i) {
    const double step = (ek - eph.e * std::sin(ek) - mk) / (1 - eph.e * std::cos(ek));
    ek -= step;
    if (std::abs(step) < 1e-13) break;
  }
  const double sin_e = std::sin(ek), cos_e = std::cos(ek);
  const double one_minus = 1 - eph.e * cos_e;
  const double root = std::sqrt(1 - eph.e * eph.e);
  const double nu = std::atan2(root * sin_e, cos_e - eph.e);
  const double phi = nu + eph.omega;
  const double s2 = std::sin(2 * phi), c2 = std::cos(2 * phi);

  OrbitPlane p;
  p.eccentric_anomaly = ek;
  p.argument_of_latitude = phi + eph.cus * s2 + eph.cuc * c2;
  p.radius = a * one_minus + eph.crs * s2 + eph.crc * c2;
  p.inclination = eph.i0 + eph.cis * s2 + eph.cic * c2 + eph.idot * tk;

  const double e_rate = n / one_minus;
  const double nu_rate = e_rate * root / one_minus;
  p.argument_rate = nu_rate * (1 + 2 * (eph.cus * c2 - eph.cuc * s2));
  p.radius_rate = a * eph.e * sin_e * e_rate + 2 * nu_rate * (eph.crs * c2 - eph.crc * s2);
  p.inclination_rate = eph.idot + 2 * nu_rate * (eph.cis * c2 - eph.cic * s2);
  return p;
}

// Position and velocity for a right ascension of the node `node` changing at `node_rate`.
void placeOrbit(const OrbitPlane& p, double node, double node_rate, Vec3& position, Vec3& velocity) {
  const double cu = std::cos(p.argument_of_latitude), su = std::sin(p.argument_of_latitude);
  const double x_plane = p.radius * cu, y_plane = p.radius * su;
  const double x_rate = p.radius_rate * cu - p.radius * p.argument_rate * su;
  const double y_rate = p.radius_rate * su + p.radius * p.argument_rate * cu;
  const double ci = std::cos(p.inclination), si = std::sin(p.inclination);
  const double co = std::cos(node), so = std::sin(node);
  position = Vec3(x_plane * co - y_plane * ci * so, x_plane * so + y_plane * ci * co, y_plane * si);
  velocity = Vec3(x_rate * co - y_rate * ci * so + y_plane * si * so * p.inclination_rate - position.y() * node_rate,
                  x_rate * so + y_rate * ci * co - y_plane * si * co * p.inclination_rate + position.x() * node_rate,
                  y_rate * si + y_plane * ci * p.inclination_rate);
}

}  // namespace

OrbitConstants orbitConstants(GnssSystem system) {
  switch (system) {
    case GnssSystem::GPS: return {3.986005e14, 7.2921151467e-5};
    case GnssSystem::Galileo: return {3.986004418e14, 7.2921151467e-5};
    case GnssSystem::BeiDou: return {3.986004418e14, 7.2921150e-5};
    case GnssSystem::GLONASS: return {3.9860044e14, 7.292115e-5};
  }
  return {3.986005e14, 7.2921151467e-5};
}

bool isBeidouGeostationary(GnssSystem system, int prn) {
  return system == GnssSystem::BeiDou && ((prn >= 1 && prn <= 5) || (prn >= 59 && prn <= 63));
}

SatelliteState satelliteState(const BroadcastEphemeris& eph, GpsNanos t) {
  const OrbitConstants k = orbitConstants(eph.system);
  const double tk = wrapHalfWeek(secondsBetween(eph.toe, t));
  const OrbitPlane plane = orbitInPlane(eph, tk, k.mu);

  SatelliteState s;
  if (isBeidouGeostationary(eph.system, eph.prn)) {
    // The GEO elements describe the orbit in an inertial-like frame tilted by 5 degrees; rotate
    // into CGCS2000 with R_Z(omega_e tk) R_X(-5 deg) (BeiDou ICD table 5-11).
    const double node = eph.omega0 + eph.omega_dot * tk - k.earth_rotation * eph.toe_sow;
    Vec3 p_gk, v_gk;
    placeOrbit(plane, node, eph.omega_dot, p_gk, v_gk);
    const double angle = k.earth_rotation * tk;
    const Mat3 rx = frameRotationX(-5.0 * M_PI / 180.0);
    const Mat3 rz = frameRotationZ(angle);
    s.position = rz * rx * p_gk;
    // d/dt of R_Z(w t): w * dR_Z/dangle, with dR_Z/dangle = [[-s, c, 0], [-c, -s, 0], [0, 0, 0]].
    Mat3 drz;
    drz << -std::sin(angle), std::cos(angle), 0, -std::cos(angle), -std::sin(angle), 0, 0, 0, 0;
    s.velocity = rz * rx * v_gk + k.earth_rotation * drz * rx * p_gk;
  } else {
    const double node_rate = eph.omega_dot - k.earth_rotation;
    const double node = eph.omega0 + node_rate * tk - k.earth_rotation * eph.toe_sow;
    placeOrbit(plane, node, node_rate, s.position, s.velocity);
  }

  // Relativistic correction F e sqrt(A) sin(E), F = -2 sqrt(mu) / c^2 (IS-GPS-200 20.3.3.3.3.1).
  const double f = -2.0 * std::sqrt(k.mu) / (kSpeedOfLight * kSpeedOfLight);
  s.relativistic = f * eph.e * eph.sqrt_a * std::sin(plane.eccentric_anomaly);
  const double dtc = wrapHalfWeek(secondsBetween(eph.toc, t));
  s.clock_bias = eph.af0 + eph.af1 * dtc + eph.af2 * dtc * dtc + s.relativistic;
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double n = std::sqrt(k.mu / (a * a * a)) + eph.delta_n;
  const double e_rate = n / (1 - eph.e * std::cos(plane.eccentric_anomaly));
  s.clock_drift = eph.af1 + 2 * eph.af2 * dtc + f * eph.e * eph.sqrt_a * std::cos(plane.eccentric_anomaly) * e_rate;
  return s;
}

}  // namespace canyon

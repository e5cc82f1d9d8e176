#include "clients/sim/constellation.h"

#include <cmath>

#include "solver/geodesy.h"

namespace canyon::sim {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kGm = 3.986004418e14;  // WGS84 gravitational constant, m^3/s^2

// GPS SPS Performance Standard reference orbit slots: RAAN and argument of latitude (deg) at its
// epoch, whose Greenwich hour angle was 18 h 36 min 14.4 s.
struct Slot {
  double raan, argument_of_latitude;
};
constexpr Slot kGpsSlots[24] = {
    {272.847, 268.126}, {272.847, 161.786}, {272.847, 11.676},  {272.847, 41.806},   // A1-A4
    {332.847, 80.956},  {332.847, 173.336}, {332.847, 309.976}, {332.847, 204.376},  // B1-B4
    {32.847, 111.876},  {32.847, 11.796},   {32.847, 339.666},  {32.847, 241.556},   // C1-C4
    {92.847, 135.226},  {92.847, 265.446},  {92.847, 35.156},   {92.847, 167.356},   // D1-D4
    {152.847, 197.046}, {152.847, 302.596}, {152.847, 66.066},  {152.847, 333.686},  // E1-E4
    {212.847, 238.886}, {212.847, 345.226}, {212.847, 105.206}, {212.847, 135.346},  // F1-F4
};
constexpr double kGpsGreenwichHourAngleDeg = (18 + 36 / 60.0 + 14.4 / 3600.0) * 15;
constexpr double kGpsSemiMajorAxis = 26559.7e3;
constexpr double kBeidouMeoSemiMajorAxis = 27906.1e3;
constexpr double kBeidouGeoLongitudesDeg[5] = {140.0, 80.0, 110.5, 160.0, 58.75};  // C01-C05
constexpr double kBeidouIgsoNodeLongitudeDeg = 118.0;
constexpr double kGlonassSemiMajorAxis = 25510.0e3;  // 19 100 km altitude: 17 revolutions in 8 sidereal days
constexpr double kGlonassInclinationDeg = 64.8;

double meanMotion(double a) { return std::sqrt(kGm / (a * a * a)); }

SatelliteOrbit orbit(GnssSystem system, int prn, double a, double inclination_deg, double node_deg, double u_deg) {
  SatelliteOrbit o;
  o.system = system;
  o.prn = prn;
  o.semi_major_axis = a;
  o.inclination = inclination_deg * kDeg;
  o.node_longitude = node_deg * kDeg;
  o.argument_of_latitude = u_deg * kDeg;
  o.mean_motion = meanMotion(a);
  return o;
}

}  // namespace

SatelliteState satelliteState(const SatelliteOrbit& o, double t) {
  const double u = o.argument_of_latitude + o.mean_motion * t;
  const double node = o.node_longitude - kEarthRotationRate * t;  // the Earth turns under the plane
  const double cu = std::cos(u), su = std::sin(u), cn = std::cos(node), sn = std::sin(node);
  const double ci = std::cos(o.inclination), si = std::sin(o.inclination);
  const double a = o.semi_major_axis;
  SatelliteState s;
  s.position = a * Vec3(cu * cn - su * ci * sn, cu * sn + su * ci * cn, su * si);
  // d/dt through u (rate n) and through the node (rate -omega_e).
  const Vec3 along_orbit(-su * cn - cu * ci * sn, -su * sn + cu * ci * cn, cu * si);
  const Vec3 node_turn(-cu * sn - su * ci * cn, cu * cn - su * ci * sn, 0);
  s.velocity = a * (o.mean_motion * along_orbit - kEarthRotationRate * node_turn);
  return s;
}

std::vector<SatelliteOrbit> nominalConstellation(bool gps, bool beidou_meo, bool beidou_geo_igso) {
  std::vector<SatelliteOrbit> out;
  if (gps) {
    for (int i = 0; i < 24; ++i) {
      out.push_back(orbit(GnssSystem::GPS, i + 1, kGpsSemiMajorAxis, 55, kGpsSlots[i].raan - kGpsGreenwichHourAngleDeg,
                          kGpsSlots[i].argument_of_latitude));
    }
  }
  if (beidou_geo_igso) {
    // Geosynchronous: the mean motion equals the Earth's rotation rate exactly, so a GEO stays put.
    const double a_geo = std::cbrt(kGm / (kEarthRotationRate * kEarthRotationRate));
    for (int i = 0; i < 5; ++i) {
      SatelliteOrbit o = orbit(GnssSystem::BeiDou, i + 1, a_geo, 0, 0, kBeidouGeoLongitudesDeg[i]);
      o.mean_motion = kEarthRotationRate;
      out.push_back(o);
    }
    // Satellite k crosses the node at 118 E one third of a sidereal day after satellite k - 1.
    for (int k = 0; k < 3; ++k) {
      SatelliteOrbit o = orbit(GnssSystem::BeiDou, 6 + k, a_geo, 55, kBeidouIgsoNodeLongitudeDeg + 120.0 * k, -120.0 * k);
      o.mean_motion = kEarthRotationRate;
      out.push_back(o);
    }
  }
  if (beidou_meo) {
    // Walker 24/3/1: planes 120 deg apart, 8 satellites 45 deg apart, phased 15 deg between planes.
    for (int plane = 0; plane < 3; ++plane) {
      for (int k = 0; k < 8; ++k) {
        out.push_back(orbit(GnssSystem::BeiDou, 11 + plane * 8 + k, kBeidouMeoSemiMajorAxis, 55,
                            15.0 + 120.0 * plane, 45.0 * k + 15.0 * plane));
      }
    }
  }
  return out;
}

std::vector<SatelliteOrbit> glonassConstellation() {
  // Three planes 120 deg apart, eight slots 45 deg apart in each, phased 15 deg between planes
  // (slots 1-8, 9-16, 17-24 of the GLONASS ICD), placed like the BeiDou MEO Walker pattern.
  std::vector<SatelliteOrbit> out;
  for (int plane = 0; plane < 3; ++plane)
    for (int k = 0; k < 8; ++k)
      out.push_back(orbit(GnssSystem::GLONASS, 1 + plane * 8 + k, kGlonassSemiMajorAxis, kGlonassInclinationDeg,
                          60.0 + 120.0 * plane, 45.0 * k + 15.0 * plane));
  return out;
}

double carrierFrequency(GnssSystem system) {
  switch (system) {
    case GnssSystem::BeiDou: return 1561.098e6;
    case GnssSystem::GLONASS: return 1602.0e6;
    default: return 1575.42e6;  // GPS L1, Galileo E1
  }
}

}  // namespace canyon::sim

#pragma once
// Satellite position, velocity and clock from a broadcast ephemeris (IS-GPS-200 table 20-IV and
// 20.3.3.3.3.1, Galileo OS SIS ICD 5.1.1 and 5.1.4, BeiDou B1I ICD 5.2.4.12 with its rotation for
// geostationary satellites). Positions are ECEF at the given time (the frame of that instant:
// the caller passes the transmission time, the pseudorange model applies the Earth rotation
// during the signal's flight).
#include "solver/gnss/gnss_ephemeris.h"

namespace canyon {

struct SatelliteState {
  Vec3 position = Vec3::Zero();  // ECEF, m
  Vec3 velocity = Vec3::Zero();  // ECEF, m/s
  // Satellite clock offset from system time, s: af0 + af1 dt + af2 dt^2 plus the relativistic
  // term F e sqrt(A) sin(E). Group delays are NOT included (they depend on the signal).
  double clock_bias = 0;
  double clock_drift = 0;        // s/s
  double relativistic = 0;       // s, the relativistic part of clock_bias
};

// Orbit constants of the system's reference frame (WGS84, GTRF, CGCS2000).
struct OrbitConstants {
  double mu = 0;               // m^3/s^2
  double earth_rotation = 0;   // rad/s
};
OrbitConstants orbitConstants(GnssSystem system);

// BeiDou geostationary satellites (PRN 1-5 and 59-63) use the GEO branch of the BeiDou ICD.
bool isBeidouGeostationary(GnssSystem system, int prn);

// State at GPS time t. The time from toe is wrapped into +-half a week as the ICDs prescribe.
// Kepler's equation is solved to 1e-13 rad (at most 30 iterations).
SatelliteState satelliteState(const BroadcastEphemeris& eph, GpsNanos t);

}  // namespace canyon

#pragma once
// Nominal GNSS constellations on circular Keplerian orbits, propagated in ECEF with the Earth's
// rotation (no J2, no perturbations): good enough geometry for simulation, not for real positioning.
//   GPS: the 24 reference slots of the GPS SPS Performance Standard (RAAN and argument of latitude
//     at its epoch, 55 deg, a = 26 559.7 km), placed at kConstellationEpoch.
//   BeiDou MEO: Walker 24/3/1 at 55 deg, a = 27 906.1 km. BeiDou GEO: the five BDS-2 slots
//   (58.75, 80, 110.5, 140, 160 deg E). BeiDou IGSO: three on one figure-eight ground track
//   (55 deg, ascending node at 118 deg E), as seen from East Asia.
//   GLONASS (off by default): 24 slots in three planes at 64.8 deg, a = 25 510 km, one carrier
//     for all (1602 MHz, no FDMA channels: the simulated ranges do not need them).
// PRNs: GPS by slot (A1..F4 -> 1..24); BeiDou GEO 1-5, IGSO 6-8, MEO 11-34; GLONASS slots 1-24.
#include <vector>

#include "solver/measurements.h"

namespace canyon::sim {

// The orbits are defined at this GPS time: the start of GPS week 2200.
constexpr GpsNanos kConstellationEpoch = static_cast<GpsNanos>(2200) * 604800 * kNanosPerSecond;

struct SatelliteOrbit {
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  double semi_major_axis = 0;  // m
  double inclination = 0;      // rad
  double node_longitude = 0;   // rad, Earth-fixed longitude of the ascending node at the epoch
  double argument_of_latitude = 0;  // rad, at the epoch
  double mean_motion = 0;      // rad/s
};

struct SatelliteState {
  Vec3 position = Vec3::Zero();  // ECEF, m
  Vec3 velocity = Vec3::Zero();  // ECEF, m/s (relative to the rotating Earth)
};

// The satellite at `seconds` after kConstellationEpoch.
SatelliteState satelliteState(const SatelliteOrbit& orbit, double seconds);

std::vector<SatelliteOrbit> nominalConstellation(bool gps, bool beidou_meo, bool beidou_geo_igso);
std::vector<SatelliteOrbit> glonassConstellation();

// Carrier frequency of the simulated signal (GPS L1 C/A, BeiDou B1I, GLONASS L1 centre), Hz.
double carrierFrequency(GnssSystem system);

}  // namespace canyon::sim

#pragma once
// Broadcast ionosphere models (single-layer, Klobuchar): the GPS model of IS-GPS-200
// 20.3.3.5.2.5 and the BeiDou variant of BDS-SIS-ICD-B1I 5.2.4.7 (375 km shell, geographic
// latitude, different mapping). Each gives the slant delay on its reference frequency (GPS L1,
// BeiDou B1I); ionosphereDelay() scales it to any carrier by (f_ref / f)^2.
#include <optional>

#include "solver/geodesy.h"
#include "solver/gnss/gnss_ephemeris.h"

namespace canyon {

// Slant delay on GPS L1 in metres. gps_tow_s: GPS time of week (any value; taken modulo a day).
double gpsKlobucharDelay(const KlobucharCoefficients& k, const Geodetic& receiver, double elevation, double azimuth,
                         double gps_tow_s);

// Slant delay on BeiDou B1I in metres. bdt_sow_s: BeiDou time of week.
double beidouKlobucharDelay(const KlobucharCoefficients& k, const Geodetic& receiver, double elevation,
                            double azimuth, double bdt_sow_s);

// The coefficients a receiver has decoded so far.
struct IonosphereCoefficients {
  std::optional<KlobucharCoefficients> gps;     // GPS subframe 4 page 18
  std::optional<KlobucharCoefficients> beidou;  // BeiDou D1 subframe 1
};

// Delay on a carrier of `frequency_hz` at GPS time t, m: the GPS model when its coefficients are
// known, else the BeiDou model with BeiDou's, else nullopt (no coefficients received).
std::optional<double> ionosphereDelay(const IonosphereCoefficients& c, const Geodetic& receiver, double elevation,
                                      double azimuth, GpsNanos t, double frequency_hz);

}  // namespace canyon

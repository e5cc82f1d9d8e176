#pragma once
// Tropospheric delay from the Saastamoinen model with a standard atmosphere: pressure and
// temperature from the receiver's height (ISO/ICAO lapse rates), water vapour from a relative
// humidity, zenith hydrostatic and wet delays mapped to the slant by 1 / sin(elevation). The
// same formulation RTKLIB uses for single point positioning.
#include "solver/geodesy.h"

namespace canyon {

struct SaastamoinenOptions {
  double relative_humidity = 0.7;  // 0..1
  // Elevations below this are evaluated here (the 1/sin mapping grows without bound at 0), rad.
  double min_elevation = 3.0 * M_PI / 180.0;
};

// Slant delay in metres. Receivers below -100 m or above 10 km, or satellites below the
// horizon, get 0 (the standard atmosphere does not hold there).
double saastamoinenDelay(const Geodetic& receiver, double elevation, const SaastamoinenOptions& options = {});

}  // namespace canyon

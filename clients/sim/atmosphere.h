#pragma once
// Atmospheric delays of the simulated signals (metres, positive: they lengthen the pseudorange).
//   Ionosphere, Klobuchar-like: vertical delay  night + day_amplitude * cos(2 pi (t - 14 h) / period)
//     while the cosine is positive, else night; local time at the receiver's longitude; slant factor
//     F = 1 + 16 (0.53 - E)^3 (E: elevation in semicircles); scaled by (f_L1 / f)^2 per carrier.
//   Troposphere, Saastamoinen with a standard atmosphere (1013.25 hPa, 15 C at sea level, given
//     relative humidity), hydrostatic plus wet, mapped by 1 / sin(elevation) (about 2.4 m at zenith).
#include "clients/sim/scenario.h"

namespace canyon::sim {

// gps_seconds: GPS time of the signal; longitude and elevation in rad; frequency in Hz.
double ionosphericDelay(const AtmosphereOptions& options, double gps_seconds, double longitude, double elevation,
                        double frequency_hz);

// latitude and elevation in rad, height in m above the ellipsoid (taken as above sea level).
double troposphericDelay(const AtmosphereOptions& options, double latitude, double height, double elevation);

}  // namespace canyon::sim

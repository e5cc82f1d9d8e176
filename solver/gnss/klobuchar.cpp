#include "solver/gnss/klobuchar.h"

#include <algorithm>
#include <cmath>

#include "solver/gnss/frequencies.h"
#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr double kSecondsPerDay = 86400.0;

double polynomial(const std::array<double, 4>& c, double x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); }

double wrapDay(double t) {
  t = std::fmod(t, kSecondsPerDay);
  return t < 0 ? t + kSecondsPerDay : t;
}

}  // namespace

double gpsKlobucharDelay(const KlobucharCoefficients& k, const Geodetic& receiver, double elevation, double azimuth,
                         double gps_tow_s) {
  // Everything in semicircles, as IS-GPS-200 writes it.
  const double el = std::max(elevation, 0.0) / M_PI;
  const double lat = receiver.latitude / M_PI;
  const double lon = receiver.longitude / M_PI;
  const double psi = 0.0137 / (el + 0.11) - 0.022;  // Earth's central angle to the pierce point
  const double ipp_lat = std::clamp(lat + psi * std::cos(azimuth), -0.416, 0.416);
  const double ipp_lon = lon + psi * std::sin(azimuth) / std::cos(ipp_lat * M_PI);
  const double geomagnetic_lat = ipp_lat + 0.064 * std::cos((ipp_lon - 1.617) * M_PI);
  const double local_time = wrapDay(4.32e4 * ipp_lon + gps_tow_s);
  const double slant = 1.0 + 16.0 * std::pow(0.53 - el, 3);
  const double amplitude = std::max(polynomial(k.alpha, geomagnetic_lat), 0.0);
  const double period = std::max(polynomial(k.beta, geomagnetic_lat), 72000.0);
  const double x = 2 * M_PI * (local_time - 50400.0) / period;
  const double delay_s = std::abs(x) < 1.57
                             ? slant * (5e-9 + amplitude * (1 - x * x / 2 + x * x * x * x / 24))
                             : slant * 5e-9;
  return delay_s * kSpeedOfLight;
}

double beidouKlobucharDelay(const KlobucharCoefficients& k, const Geodetic& receiver, double elevation,
                            double azimuth, double bdt_sow_s) {
  constexpr double kEarthRadius = 6378e3, kShellHeight = 375e3;
  const double el = std::max(elevation, 0.0);
  const double ratio = kEarthRadius / (kEarthRadius + kShellHeight) * std::cos(el);
  const double psi = M_PI / 2 - el - std::asin(ratio);  // rad
  const double ipp_lat = std::asin(std::sin(receiver.latitude) * std::cos(psi) +
                                   std::cos(receiver.latitude) * std::sin(psi) * std::cos(azimuth));
  const double ipp_lon = receiver.longitude + std::asin(std::sin(psi) * std::sin(azimuth) / std::cos(ipp_lat));
  const double lat_semicircles = std::abs(ipp_lat / M_PI);
  const double amplitude = std::max(polynomial(k.alpha, lat_semicircles), 0.0);
  const double period = std::clamp(polynomial(k.beta, lat_semicircles), 72000.0, 172800.0);
  const double local_time = wrapDay(bdt_sow_s + ipp_lon * 43200.0 / M_PI);
  double vertical_s = 5e-9;
  if (std::abs(local_time - 50400.0) < period / 4) vertical_s += amplitude * std::cos(2 * M_PI * (local_time - 50400.0) / period);
  return vertical_s / std::sqrt(1 - ratio * ratio) * kSpeedOfLight;
}

std::optional<double> ionosphereDelay(const IonosphereCoefficients& c, const Geodetic& receiver, double elevation,
                                      double azimuth, GpsNanos t, double frequency_hz) {
  if (!(frequency_hz > 0)) return std::nullopt;
  if (c.gps) {
    const double scale = (kFrequencyL1 / frequency_hz) * (kFrequencyL1 / frequency_hz);
    return gpsKlobucharDelay(*c.gps, receiver, elevation, azimuth, gpsTowOf(t)) * scale;
  }
  if (c.beidou) {
    const double scale = (kFrequencyB1I / frequency_hz) * (kFrequencyB1I / frequency_hz);
    return beidouKlobucharDelay(*c.beidou, receiver, elevation, azimuth, beidouSowOf(t)) * scale;
  }
  return std::nullopt;
}

}  // namespace canyon

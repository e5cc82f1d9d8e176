#include "clients/sim/atmosphere.h"

#include <algorithm>
#include <cmath>

namespace canyon::sim {
namespace {
constexpr double kSecondsPerDay = 86400;
constexpr double kPeakLocalTime = 14 * 3600.0;  // Klobuchar's afternoon maximum
constexpr double kL1 = 1575.42e6;
}  // namespace

double ionosphericDelay(const AtmosphereOptions& o, double gps_seconds, double longitude, double elevation,
                        double frequency_hz) {
  double local = std::fmod(gps_seconds + longitude / (2 * M_PI) * kSecondsPerDay, kSecondsPerDay);
  if (local < 0) local += kSecondsPerDay;
  double x = 2 * M_PI * (local - kPeakLocalTime) / o.iono_period_s;
  // Wrap the phase to the nearest peak so that just after midnight reads as night, not as a peak.
  x = std::remainder(x, 2 * M_PI * kSecondsPerDay / o.iono_period_s);
  double vertical = o.iono_night_vertical_m;
  if (std::abs(x) < M_PI / 2) vertical += o.iono_day_amplitude_m * std::cos(x);
  const double e = std::max(elevation, 0.0) / M_PI;  // semicircles
  const double slant = 1 + 16 * std::pow(0.53 - e, 3);
  const double ratio = kL1 / frequency_hz;
  return vertical * slant * ratio * ratio;
}

double troposphericDelay(const AtmosphereOptions& o, double latitude, double height, double elevation) {
  const double h = std::clamp(height, -500.0, 10000.0);
  const double pressure = 1013.25 * std::pow(1 - 2.2557e-5 * h, 5.2568);  // hPa
  const double temperature = 15.0 - 6.5e-3 * h + 273.16;                  // K
  const double vapour = 6.108 * o.relative_humidity *
                        std::exp((17.15 * temperature - 4684.0) / (temperature - 38.45));  // hPa
  const double zenith_hydrostatic = 0.0022768 * pressure / (1 - 0.00266 * std::cos(2 * latitude) - 0.00028 * h / 1e3);
  const double zenith_wet = 0.002277 * (1255.0 / temperature + 0.05) * vapour;
  const double s = std::sin(std::max(elevation, 1e-3));
  return (zenith_hydrostatic + zenith_wet) / s;
}

}  // namespace canyon::sim

#include "solver/gnss/saastamoinen.h"

#include <algorithm>
#include <cmath>

namespace canyon {

double saastamoinenDelay(const Geodetic& receiver, double elevation, const SaastamoinenOptions& options) {
  if (receiver.height < -100.0 || receiver.height > 1e4 || elevation <= 0) return 0.0;
  const double h = std::max(receiver.height, 0.0);
  const double el = std::max(elevation, options.min_elevation);
  const double pressure = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);        // hPa
  const double temperature = 15.0 - 6.5e-3 * h + 273.16;                          // K
  const double vapour = 6.108 * std::clamp(options.relative_humidity, 0.0, 1.0) *
                        std::exp((17.15 * temperature - 4684.0) / (temperature - 38.45));  // hPa
  const double zenith_angle = M_PI / 2 - el;
  const double hydrostatic = 0.0022768 * pressure /
                             (1.0 - 0.00266 * std::cos(2.0 * receiver.latitude) - 0.00028 * h / 1e3) /
                             std::cos(zenith_angle);
  const double wet = 0.002277 * (1255.0 / temperature + 0.05) * vapour / std::cos(zenith_angle);
  return hydrostatic + wet;
}

}  // namespace canyon

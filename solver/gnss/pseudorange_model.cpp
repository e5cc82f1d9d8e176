#include "solver/gnss/pseudorange_model.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/geodesy.h"

namespace canyon {
namespace {
// WGS84 equatorial radius: no GNSS satellite can be closer to the Earth's centre than this.
constexpr double kEarthEquatorialRadius = 6378137.0;

bool allFinite(const Vec3& v) { return v.allFinite(); }
}  // namespace

double correctedPseudorange(const SatelliteObservation& obs) {
  return obs.pseudorange + obs.satellite_clock - obs.iono - obs.tropo;
}

double sagnacCorrection(const Vec3& sat, const Vec3& rx) {
  return kEarthRotationRate / kSpeedOfLight * (sat.x() * rx.y() - sat.y() * rx.x());
}

RangePrediction predictRange(const Vec3& sat, const Vec3& rx) {
  const Vec3 to_satellite = sat - rx;
  const double distance = to_satellite.norm();
  RangePrediction out;
  out.range = distance + sagnacCorrection(sat, rx);
  if (distance > 0) out.gradient = -to_satellite / distance;
  // d/d(rx) of (omega/c)(sx*ry - sy*rx) = (omega/c) * (-sy, sx, 0).
  const double k = kEarthRotationRate / kSpeedOfLight;
  out.gradient += Vec3(-k * sat.y(), k * sat.x(), 0.0);
  return out;
}

std::string satelliteLabel(const SatelliteObservation& obs) {
  const bool known = index(obs.system) >= 0 && index(obs.system) < kNumSystems;
  return fmt::format("{}{:02d}", known ? systemLetter(obs.system) : '?', obs.prn);
}

std::optional<std::string> observationProblem(const SatelliteObservation& obs) {
  if (index(obs.system) < 0 || index(obs.system) >= kNumSystems) {
    return fmt::format("satellite PRN {}: unknown constellation code {}", obs.prn, index(obs.system));
  }
  const std::string sat = satelliteLabel(obs);
  const struct {
    const char* name;
    double value;
  } scalars[] = {{"pseudorange", obs.pseudorange}, {"satellite_clock", obs.satellite_clock},
                 {"iono", obs.iono},               {"tropo", obs.tropo},
                 {"elevation", obs.elevation},     {"azimuth", obs.azimuth},
                 {"cn0", obs.cn0},                 {"doppler", obs.doppler}};
  for (const auto& s : scalars) {
    if (!std::isfinite(s.value)) return fmt::format("{}: {} is not finite ({})", sat, s.name, s.value);
  }
  if (!allFinite(obs.sat_position)) return fmt::format("{}: satellite position is not finite", sat);
  if (!allFinite(obs.sat_velocity)) return fmt::format("{}: satellite velocity is not finite", sat);
  if (!(obs.pseudorange > 0)) return fmt::format("{}: pseudorange {} m is not positive", sat, obs.pseudorange);
  if (!(correctedPseudorange(obs) > 0)) {
    return fmt::format("{}: corrected pseudorange {} m is not positive", sat, correctedPseudorange(obs));
  }
  if (obs.sat_position.norm() < kEarthEquatorialRadius) {
    return fmt::format("{}: satellite position is {:.0f} m from the Earth's centre, inside the Earth "
                       "(missing ephemeris?)", sat, obs.sat_position.norm());
  }
  if (std::abs(obs.elevation) > M_PI / 2) {
    return fmt::format("{}: elevation {} rad is outside [-pi/2, pi/2]", sat, obs.elevation);
  }
  if (obs.cn0 < 0) return fmt::format("{}: C/N0 {} dB-Hz is negative", sat, obs.cn0);
  return std::nullopt;
}

}  // namespace canyon

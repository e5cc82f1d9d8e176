#include "clients/sim/gnss_simulator.h"

#include <algorithm>
#include <cmath>

#include "clients/sim/atmosphere.h"
#include "solver/geodesy.h"
#include "solver/gnss/pseudorange_model.h"

namespace canyon::sim {
namespace {
constexpr double kDeg = M_PI / 180;
constexpr double kMinCn0 = 15, kMaxCn0 = 55;  // dB-Hz, what a receiver reports at most / tracks at least
constexpr int kLightTimeIterations = 4;       // converges to well below a picosecond
}  // namespace

GnssSimulator::GnssSimulator(const ScenarioOptions& options, const CityModel& city, const StreetGrid& grid,
                             std::mt19937_64 satellite_clock_rng, std::mt19937_64 signal_rng)
    : options_(options), city_(city), grid_(grid), rng_(std::move(signal_rng)) {
  const auto& k = options.constellation;
  const double step = 1.0 / options.gnss_rate_hz;
  const auto& s = options.signal;
  std::uniform_real_distribution<double> clock(-k.satellite_clock_max_s, k.satellite_clock_max_s);
  std::uniform_real_distribution<double> drift(-k.satellite_clock_drift_max, k.satellite_clock_drift_max);
  std::normal_distribution<double> normal;
  std::vector<SatelliteOrbit> orbits = nominalConstellation(k.gps, k.beidou, k.beidou && k.beidou_geo_igso);
  if (k.glonass) {
    // After the others, so that a scenario without GLONASS draws the random numbers it always did.
    const std::vector<SatelliteOrbit> glonass = glonassConstellation();
    orbits.insert(orbits.end(), glonass.begin(), glonass.end());
  }
  for (const SatelliteOrbit& orbit : orbits) {
    Channel c;
    c.orbit = orbit;
    c.clock_offset_s = clock(satellite_clock_rng);
    c.clock_drift = drift(satellite_clock_rng);
    c.iono_residual_fraction = options.atmosphere.iono_residual_fraction * normal(satellite_clock_rng);
    c.tropo_residual_fraction = options.atmosphere.tropo_residual_fraction * normal(satellite_clock_rng);
    c.reception = GaussMarkov(s.reception_correlation_s, step, rng_);
    c.multipath_choice = GaussMarkov(s.reception_correlation_s, step, rng_);
    c.multipath_error = GaussMarkov(s.multipath_correlation_s, step, rng_);
    c.nlos_error = GaussMarkov(s.nlos_correlation_s, step, rng_);
    channels_.push_back(c);
  }
}

double GnssSimulator::losSigma(const SignalOptions& signal, double elevation, double cn0) {
  ElevationCn0Weighting w;  // the paper's Table 1 shape
  w.sigma0 = signal.los_sigma0_m;
  return std::sqrt(pseudorangeVariance(elevation, cn0, w));
}

SimulatedEpoch GnssSimulator::simulate(GpsNanos time, const Vec3& rx, const Vec3& rx_velocity,
                                       const Eigen::Vector2d& grid_position, const ReceiverClock& clock) {
  const auto& s = options_.signal;
  const double mask = options_.constellation.elevation_mask_deg * kDeg;
  const double t_epoch = secondsBetween(kConstellationEpoch, time);
  const double gps_seconds = toSeconds(time);
  const Geodetic where = ecefToGeodetic(rx);

  SimulatedEpoch out;
  out.epoch.time = time;
  for (Channel& c : channels_) {
    // Every channel draws the same numbers every epoch, visible or not, so that the noise of one
    // satellite does not depend on what happened to the others.
    const double reception = standardNormalCdf(c.reception.step(rng_));
    const double multipath_choice = standardNormalCdf(c.multipath_choice.step(rng_));
    const double multipath_z = c.multipath_error.step(rng_);
    const double nlos_z = c.nlos_error.step(rng_);
    const double los_z = normal_(rng_);
    const double cn0_z = normal_(rng_);
    const double nlos_loss_u = unit_(rng_);
    const double doppler_z = normal_(rng_);

    // Light time: the satellite is where it was when the signal left it.
    double travel = 0.075;
    SatelliteState sat;
    for (int i = 0; i < kLightTimeIterations; ++i) {
      sat = satelliteState(c.orbit, t_epoch - travel);
      travel = predictRange(sat.position, rx).range / kSpeedOfLight;
    }
    const LookAngles look = lookAngles(rx, sat.position);
    if (look.elevation < mask) continue;
    ++out.above_mask;

    double skyline = 0;
    SignalPath path = SignalPath::LineOfSight;
    if (city_.hasBuildings()) {
      const double direction = grid_.gridAngleFromAzimuth(look.azimuth);
      skyline = city_.skylineElevation(grid_position, direction, look.elevation);
      if (skyline >= look.elevation) {
        // Deep in a building's shadow a reflection is less and less likely to reach the antenna.
        const double depth = skyline - look.elevation;
        const double p_receive = s.nlos_probability * std::exp(-depth / (s.nlos_depth_scale_deg * kDeg));
        if (!s.nlos || reception >= p_receive) {
          ++out.blocked_not_received;
          continue;
        }
        path = SignalPath::NonLineOfSight;
      } else if (s.multipath && look.elevation - skyline < s.multipath_margin_deg * kDeg &&
                 multipath_choice < s.multipath_probability) {
        path = SignalPath::Multipath;
      }
    }

    double cn0 = s.cn0_horizon_dbhz + (s.cn0_zenith_dbhz - s.cn0_horizon_dbhz) * std::sin(look.elevation) +
                 s.cn0_noise_db * cn0_z;
    if (path == SignalPath::Multipath) cn0 -= s.multipath_cn0_loss_db;
    if (path == SignalPath::NonLineOfSight) {
      cn0 -= s.nlos_cn0_loss_min_db + (s.nlos_cn0_loss_max_db - s.nlos_cn0_loss_min_db) * nlos_loss_u;
    }
    cn0 = std::clamp(cn0, kMinCn0, kMaxCn0);

    ObservationTruth truth;
    truth.time = time;
    truth.system = c.orbit.system;
    truth.prn = c.orbit.prn;
    truth.path = path;
    truth.skyline_elevation = skyline;
    truth.los_sigma = losSigma(s, look.elevation, cn0);
    switch (path) {
      case SignalPath::LineOfSight: truth.mixture_error = truth.los_sigma * los_z; break;
      case SignalPath::Multipath: truth.mixture_error = s.multipath_mean_m + s.multipath_sigma_m * multipath_z; break;
      case SignalPath::NonLineOfSight: {
        const double mean = c.orbit.system == GnssSystem::BeiDou ? s.nlos_mean_beidou_m : s.nlos_mean_gps_m;
        // A reflection only ever lengthens the path: fold the rare negative draw.
        truth.mixture_error = std::abs(mean + s.nlos_sigma_m * nlos_z);
        break;
      }
    }

    const double frequency = carrierFrequency(c.orbit.system);
    const double iono = ionosphericDelay(options_.atmosphere, gps_seconds, where.longitude, look.elevation, frequency);
    const double tropo = troposphericDelay(options_.atmosphere, where.latitude, where.height, look.elevation);
    truth.iono_residual = c.iono_residual_fraction * iono;
    truth.tropo_residual = c.tropo_residual_fraction * tropo;
    truth.total_error = truth.mixture_error + truth.iono_residual + truth.tropo_residual;

    const double sat_clock_s = c.clock_offset_s + c.clock_drift * t_epoch;
    SatelliteObservation obs;
    obs.system = c.orbit.system;
    obs.prn = c.orbit.prn;
    obs.sat_position = sat.position;
    obs.sat_velocity = sat.velocity;
    obs.satellite_clock = kSpeedOfLight * sat_clock_s;
    obs.iono = iono;
    obs.tropo = tropo;
    obs.elevation = look.elevation;
    obs.azimuth = look.azimuth;
    obs.cn0 = cn0;
    // The applied delays are the reported ones plus their residuals, which total_error includes.
    obs.pseudorange = predictRange(sat.position, rx).range + clock.bias(obs.system) - obs.satellite_clock + iono +
                      tropo + truth.total_error;
    const Vec3 line_of_sight = (sat.position - rx).normalized();
    const double range_rate = line_of_sight.dot(sat.velocity - rx_velocity) + clock.drift() -
                              kSpeedOfLight * c.clock_drift + s.doppler_noise_mps * doppler_z;
    obs.doppler = -range_rate * frequency / kSpeedOfLight;
    out.epoch.observations.push_back(obs);
    out.truth.push_back(truth);
  }
  return out;
}

}  // namespace canyon::sim

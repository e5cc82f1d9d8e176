#include "clients/sim/simulator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "clients/sim/city_model.h"
#include "clients/sim/drive.h"
#include "clients/sim/gnss_simulator.h"
#include "clients/sim/imu_model.h"
#include "clients/sim/odometry_model.h"
#include "clients/sim/random_streams.h"
#include "clients/sim/receiver_clock.h"
#include "clients/sim/street_grid.h"
#include "solver/geodesy.h"
#include "solver/gnss/spp.h"
#include "solver/log/log_writer.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;
// A receiver drops solutions this far from the Earth's surface (heights above the ellipsoid, m):
// with few, reflected signals least squares can converge to a false solution far away.
constexpr double kMinPlausibleHeight = -1000, kMaxPlausibleHeight = 10000;

bool plausible(const SppSolution& s) {
  const double h = ecefToGeodetic(s.position).height;
  return std::isfinite(h) && h >= kMinPlausibleHeight && h <= kMaxPlausibleHeight;
}

// Sample times k * period for k * period <= duration (the end is included when it falls on a sample).
int sampleCount(double duration_s, GpsNanos period) {
  return static_cast<int>(fromSeconds(duration_s) / period) + 1;
}

struct EpochGroup {
  GpsNanos time = 0;
  std::optional<PseudorangeEpoch> gnss;
  std::optional<PositionFix> fix;
  GroundTruth truth;
};

// Everything about the run that the IMU and the GNSS share.
struct World {
  Vec3 origin_ecef;
  Mat3 origin_to_ecef;  // R_GL at the origin: origin ENU -> ECEF
  GpsNanos start = 0;
};

std::vector<ImuSample> simulateImu(const ScenarioOptions& o, const World& world, const sim::Drive& drive,
                                   std::vector<EpochTruth>& epoch_truth) {
  std::vector<ImuSample> out;
  if (!o.imu.enabled) return out;
  sim::ImuModel imu(o.imu, sim::makeStream(o.seed, sim::RandomStream::Imu),
                    sim::makeStream(o.seed, sim::RandomStream::ImuScaleFactor));
  const GpsNanos period = fromSeconds(1.0 / o.imu.rate_hz);
  const int n = sampleCount(o.drive.duration_s, period);
  out.reserve(n);
  const Vec3 earth_rate_ecef(0, 0, kEarthRotationRate);
  std::size_t next_epoch = 0;
  for (int i = 0; i < n; ++i) {
    const GpsNanos offset = static_cast<GpsNanos>(i) * period;
    const double t = toSeconds(offset);
    const sim::VehicleState state = drive.at(t);
    const Vec3 position = world.origin_ecef + world.origin_to_ecef * state.position;
    const Mat3 body_to_origin = state.attitude.toRotationMatrix();
    // Specific force: what the accelerometer feels in the body frame. The trajectory is Earth-fixed
    // (a, v relative to the Earth), and in the rotating frame a = f - 2 w_ie x v + g, with g the
    // normal gravity (gravitation plus centrifugal): f = a + 2 w_ie x v - g.
    const Vec3 earth_rate_origin = world.origin_to_ecef.transpose() * earth_rate_ecef;
    const Vec3 gravity_origin = world.origin_to_ecef.transpose() * normalGravityEcef(position);
    const Vec3 coriolis_origin = 2 * earth_rate_origin.cross(state.velocity);
    const Vec3 specific_force = body_to_origin.transpose() * (state.acceleration + coriolis_origin - gravity_origin);
    const Vec3 earth_rate_body = body_to_origin.transpose() * earth_rate_origin;
    const Vec3 angular_rate = drive.angularRate(t) + earth_rate_body;
    // The AHRS reports the attitude relative to the local ENU frame where the car is.
    const Mat3 local_from_origin = enuToEcefRotation(position).transpose() * world.origin_to_ecef;
    const Eigen::Quaterniond attitude(local_from_origin * body_to_origin);

    // Epochs in [t_i, t_i+1) see the biases of sample i.
    const GpsNanos next_time = world.start + offset + period;
    while (next_epoch < epoch_truth.size() && epoch_truth[next_epoch].time < next_time) {
      epoch_truth[next_epoch].accel_bias = imu.accelBias();
      epoch_truth[next_epoch].gyro_bias = imu.gyroBias();
      ++next_epoch;
    }
    out.push_back(imu.measure(world.start + offset, specific_force, angular_rate, attitude));
  }
  return out;
}

std::vector<OdometrySample> simulateOdometry(const ScenarioOptions& o, const World& world, const sim::Drive& drive) {
  std::vector<OdometrySample> out;
  if (!o.odometry.enabled) return out;
  sim::OdometryModel odometry(o.odometry, sim::makeStream(o.seed, sim::RandomStream::Odometry));
  const GpsNanos period = fromSeconds(1.0 / o.odometry.rate_hz);
  const int n = sampleCount(o.drive.duration_s, period);
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const GpsNanos offset = static_cast<GpsNanos>(i) * period;
    const double t = toSeconds(offset);
    const sim::VehicleState state = drive.at(t);
    // Forward speed is the body x component (negative when reversing); yaw about the body up axis.
    const double forward = (state.attitude.toRotationMatrix().transpose() * state.velocity).x();
    out.push_back(odometry.measure(world.start + offset, forward, drive.angularRate(t).z()));
  }
  return out;
}

double horizontalError(const Vec3& fix, const Vec3& truth) {
  const Vec3 enu = enuToEcefRotation(truth).transpose() * (fix - truth);
  return std::hypot(enu.x(), enu.y());
}

void summariseFixErrors(std::vector<double> errors, SimulationStats& stats) {
  if (errors.empty()) return;
  double sum = 0, sum_squares = 0;
  for (double e : errors) {
    sum += e;
    sum_squares += e * e;
  }
  std::sort(errors.begin(), errors.end());
  const auto n = errors.size();
  stats.fix_error_2d_mean = sum / n;
  stats.fix_error_2d_rms = std::sqrt(sum_squares / n);
  stats.fix_error_2d_median = errors[n / 2];
  stats.fix_error_2d_p95 = errors[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.95 * n)) - 1)];
  stats.fix_error_2d_max = errors.back();
}

}  // namespace

SimulatedLog simulate(const ScenarioOptions& o) {
  validateScenario(o);
  SimulatedLog log;
  log.scenario = o;
  SimulationStats& stats = log.stats;

  World world;
  const Geodetic origin{o.origin_latitude_deg * kDeg, o.origin_longitude_deg * kDeg, o.origin_height_m};
  world.origin_ecef = geodeticToEcef(origin);
  world.origin_to_ecef = enuToEcefRotation(origin.latitude, origin.longitude);
  world.start = static_cast<GpsNanos>(o.start_gps_week) * 604800 * kNanosPerSecond + fromSeconds(o.start_time_of_week_s);
  log.origin_ecef = world.origin_ecef;

  const sim::StreetGrid grid(o.city.grid_bearing_deg * kDeg, o.city.block_length_m);
  std::mt19937_64 drive_rng = sim::makeStream(o.seed, sim::RandomStream::Drive);
  const sim::Drive drive(o.drive, o.city, grid, drive_rng);
  // The route turns back outside the area, so it never gets further than a leg beyond it.
  const double reach = o.drive.area_half_size_m + (o.drive.blocks_per_leg_max + 1) * o.city.block_length_m;
  std::mt19937_64 city_rng = sim::makeStream(o.seed, sim::RandomStream::City);
  const sim::CityModel city(o.city, reach, city_rng);
  std::mt19937_64 clock_rng = sim::makeStream(o.seed, sim::RandomStream::ReceiverClock);
  sim::ReceiverClock clock(o.clock, clock_rng);
  sim::GnssSimulator gnss(o, city, grid, sim::makeStream(o.seed, sim::RandomStream::SatelliteClocks),
                          sim::makeStream(o.seed, sim::RandomStream::Signals));

  const GpsNanos period = fromSeconds(1.0 / o.gnss_rate_hz);
  const int epochs = sampleCount(o.drive.duration_s, period);
  std::vector<EpochGroup> groups;
  groups.reserve(epochs);
  log.epoch_truth.reserve(epochs);
  double received = 0, above_mask = 0;
  std::vector<double> fix_errors;
  for (int k = 0; k < epochs; ++k) {
    const GpsNanos offset = static_cast<GpsNanos>(k) * period;
    const GpsNanos time = world.start + offset;
    if (k > 0) clock.advance(toSeconds(period), clock_rng);
    const sim::VehicleState state = drive.at(toSeconds(offset));
    EpochGroup group;
    group.time = time;
    group.truth.time = time;
    group.truth.position = world.origin_ecef + world.origin_to_ecef * state.position;
    group.truth.velocity = world.origin_to_ecef * state.velocity;
    stats.max_speed_mps = std::max(stats.max_speed_mps, state.velocity.norm());

    sim::SimulatedEpoch sim_epoch =
        gnss.simulate(time, group.truth.position, group.truth.velocity, state.grid_position, clock);
    EpochTruth truth;
    truth.time = time;
    for (GnssSystem s : kAllSystems) truth.receiver_clock[index(s)] = clock.bias(s);
    truth.receiver_clock_drift = clock.drift();
    truth.satellites_above_mask = sim_epoch.above_mask;
    truth.blocked_not_received = sim_epoch.blocked_not_received;
    log.epoch_truth.push_back(truth);

    const int n = static_cast<int>(sim_epoch.epoch.observations.size());
    received += n;
    above_mask += sim_epoch.above_mask;
    stats.blocked_not_received += sim_epoch.blocked_not_received;
    int nlos = 0;
    for (const ObservationTruth& t : sim_epoch.truth) {
      if (t.path == SignalPath::LineOfSight) ++stats.los;
      if (t.path == SignalPath::Multipath) ++stats.multipath;
      if (t.path == SignalPath::NonLineOfSight) ++nlos;
    }
    stats.nlos += nlos;
    if (nlos >= 3) ++stats.epochs_with_three_nlos;
    if (n < 4) ++stats.epochs_below_four;
    if (n == 0) {
      ++stats.empty_epochs;
    } else {
      if (o.position_fixes) {
        const auto spp = solveSpp(sim_epoch.epoch, SppOptions{});
        if (!spp) {
          ++stats.failed_fixes;
        } else if (!plausible(*spp)) {
          ++stats.implausible_fixes;
        } else {
          group.fix = toPositionFix(*spp);
          ++stats.fixes;
          fix_errors.push_back(horizontalError(group.fix->position, group.truth.position));
        }
      }
      log.observation_truth.insert(log.observation_truth.end(), sim_epoch.truth.begin(), sim_epoch.truth.end());
      group.gnss = std::move(sim_epoch.epoch);
    }
    groups.push_back(std::move(group));
  }
  stats.gnss_epochs = epochs;
  stats.mean_satellites = received / epochs;
  stats.mean_above_mask = above_mask / epochs;
  stats.nlos_share = received > 0 ? stats.nlos / received : 0;
  summariseFixErrors(std::move(fix_errors), stats);
  stats.distance_m = drive.profile().at(o.drive.duration_s).s;

  std::vector<ImuSample> imu = simulateImu(o, world, drive, log.epoch_truth);
  stats.imu_samples = static_cast<int>(imu.size());

  std::vector<OdometrySample> odometry = simulateOdometry(o, world, drive);
  stats.odometry_samples = static_cast<int>(odometry.size());

  // Merge by time; IMU and odometry samples go before the epoch records of the same time.
  log.records.reserve(imu.size() + odometry.size() + 3 * groups.size());
  std::size_t i = 0, w = 0;
  auto samplesUpTo = [&](GpsNanos t) {
    while ((i < imu.size() && imu[i].time <= t) || (w < odometry.size() && odometry[w].time <= t)) {
      if (w >= odometry.size() || (i < imu.size() && imu[i].time <= odometry[w].time))
        log.records.emplace_back(std::move(imu[i++]));
      else
        log.records.emplace_back(std::move(odometry[w++]));
    }
  };
  for (EpochGroup& g : groups) {
    samplesUpTo(g.time);
    if (g.gnss) log.records.emplace_back(std::move(*g.gnss));
    if (g.fix) log.records.emplace_back(*g.fix);
    log.records.emplace_back(g.truth);
  }
  samplesUpTo(std::numeric_limits<GpsNanos>::max());
  return log;
}

namespace {

std::string systemsText(const ConstellationOptions& k) {
  std::string text;
  for (const auto& [on, name] : {std::pair{k.gps, "GPS"}, std::pair{k.beidou, "BeiDou"}, std::pair{k.glonass, "GLONASS"}})
    if (on) text += (text.empty() ? "" : " + ") + std::string(name);
  return text;
}

}  // namespace

void writeLog(const SimulatedLog& log, std::ostream& out) {
  const ScenarioOptions& o = log.scenario;
  LogWriter writer(out);
  writer.comment(fmt::format(
      "canyon-sim: simulated urban-canyon drive, seed {}, {} s from GPS week {} TOW {} s\n"
      "origin {} deg N {} deg E {} m; GNSS {} Hz ({}); IMU {}\n"
      "buildings {}, multipath {}, NLOS {}; TRUTH lines are the simulated ground truth",
      o.seed, o.drive.duration_s, o.start_gps_week, o.start_time_of_week_s, o.origin_latitude_deg,
      o.origin_longitude_deg, o.origin_height_m, o.gnss_rate_hz, systemsText(o.constellation),
      o.imu.enabled ? fmt::format("{} Hz", o.imu.rate_hz) : std::string("off"), o.city.buildings ? "on" : "off",
      o.signal.multipath ? "on" : "off", o.signal.nlos ? "on" : "off"));
  for (const LogRecord& r : log.records) writer.write(r);
  out.flush();
  if (!writer.good()) throw std::runtime_error("writing the simulated log failed (disk full or closed stream?)");
}

std::string describeStats(const SimulationStats& s) {
  const int received = s.los + s.multipath + s.nlos;
  auto share = [&](int n) { return received > 0 ? 100.0 * n / received : 0.0; };
  return fmt::format(
      "GNSS epochs        {} ({} without any satellite, {} with fewer than 4)\n"
      "IMU samples        {}\n"
      "odometry samples   {}\n"
      "satellites/epoch   {:.1f} received of {:.1f} above the mask ({} blocked signals not received)\n"
      "signal paths       LOS {:.1f} %, multipath {:.1f} %, NLOS {:.1f} %; {} epochs with 3+ NLOS\n"
      "SPP fixes          {} ({} epochs failed, {} implausible fixes dropped)\n"
      "SPP 2D error       mean {:.2f} m, median {:.2f} m, 95 % {:.2f} m, RMS {:.2f} m, max {:.2f} m\n"
      "drive              {:.0f} m, top speed {:.1f} m/s\n",
      s.gnss_epochs, s.empty_epochs, s.epochs_below_four, s.imu_samples, s.odometry_samples, s.mean_satellites, s.mean_above_mask,
      s.blocked_not_received, share(s.los), share(s.multipath), share(s.nlos), s.epochs_with_three_nlos, s.fixes,
      s.failed_fixes, s.implausible_fixes, s.fix_error_2d_mean, s.fix_error_2d_median, s.fix_error_2d_p95,
      s.fix_error_2d_rms, s.fix_error_2d_max, s.distance_m, s.max_speed_mps);
}

}  // namespace canyon

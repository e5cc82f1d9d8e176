#include "clients/sim/drive.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace canyon::sim {
namespace {

constexpr double kDeg = M_PI / 180;
// The plan runs this much past the requested duration so that no sample falls off its end.
constexpr double kPlanMarginS = 30;
// Bound on planned legs (a leg is at least one block): far more than any valid duration needs.
constexpr int kMaxLegs = 1'000'000;

Eigen::Vector2d axisDirection(int dir) {
  static const Eigen::Vector2d kDirections[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  return kDirections[((dir % 4) + 4) % 4];
}

// Gentle hills h(u, v) = A (sin(k u) + sin(k v)) with gradient and (diagonal) Hessian.
struct Terrain {
  double amplitude, k;
  double height(const Eigen::Vector2d& p) const { return amplitude * (std::sin(k * p.x()) + std::sin(k * p.y())); }
  Eigen::Vector2d gradient(const Eigen::Vector2d& p) const {
    return amplitude * k * Eigen::Vector2d(std::cos(k * p.x()), std::cos(k * p.y()));
  }
  Eigen::Vector2d hessianDiagonal(const Eigen::Vector2d& p) const {
    return -amplitude * k * k * Eigen::Vector2d(std::sin(k * p.x()), std::sin(k * p.y()));
  }
};

}  // namespace

double stopLineOffset(const CityOptions& city) { return city.street_width_max_m / 2 + 2; }

Drive::Drive(const DriveOptions& options, const CityOptions& city, const StreetGrid& grid, std::mt19937_64& rng)
    : options_(options), grid_(grid), route_(Eigen::Vector2d::Zero(), 0) {
  const double L = city.block_length_m;
  const double extent = StreetRoute::turnExtent(options.turn_length_m);
  const double stop_offset = stopLineOffset(city);
  std::uniform_int_distribution<int> blocks(options.blocks_per_leg_min, options.blocks_per_leg_max);
  std::uniform_real_distribution<double> unit(0, 1);
  std::uniform_real_distribution<double> cruise_speed(options.cruise_speed_min_mps, options.max_speed_mps);
  std::uniform_real_distribution<double> stop_duration(options.stop_duration_min_s, options.stop_duration_max_s);

  auto peak = [&](double from, double to) { return to > from ? options.acceleration_mps2 : options.braking_mps2; };
  // Drive from the current end of the profile to path position s_end, arriving at v_end: speed up
  // to a cruise speed, cruise, slow down; on a short stretch the cruise speed is lowered.
  auto section = [&](double s_end, double v_end) {
    const double distance = s_end - profile_.endDistance();
    const double v0 = profile_.endSpeed();
    auto needed = [&](double vc) {
      return SpeedProfile::changeDistance(v0, vc, peak(v0, vc)) + SpeedProfile::changeDistance(vc, v_end, peak(vc, v_end));
    };
    double vc = cruise_speed(rng);
    if (needed(vc) > distance) {
      double lo = std::max(v0, v_end), hi = vc;
      if (needed(lo) > distance) {
        profile_.changeOver(v_end, distance);  // validateScenario keeps this path for oddities only
        return;
      }
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (needed(mid) > distance ? hi : lo) = mid;
      }
      vc = lo;
    }
    profile_.change(vc, peak(v0, vc));
    profile_.cruise(distance - needed(vc));
    profile_.change(v_end, peak(vc, v_end));
  };

  profile_.hold(options.initial_rest_s);
  Eigen::Vector2d intersection = Eigen::Vector2d::Zero();  // where the current leg started
  int dir = 0;
  double past_intersection = 0;  // path length already driven beyond the leg's first intersection
  for (int leg = 0; profile_.endTime() < options.duration_s + kPlanMarginS; ++leg) {
    if (leg >= kMaxLegs) throw std::runtime_error("drive: the route planner did not reach the requested duration");
    const int n = blocks(rng);
    const double s_leg = route_.length() - past_intersection;  // path position of the first intersection
    route_.addStraight(n * L - past_intersection - extent);
    for (int j = 1; j < n; ++j) {
      if (unit(rng) < options.stop_probability) {
        section(s_leg + j * L - stop_offset, 0);
        profile_.hold(stop_duration(rng));
      }
    }
    section(route_.length(), options.turn_speed_mps);

    // Turn left or right; outside the area, more and more likely back towards the start.
    intersection += n * L * axisDirection(dir);
    const int left_dir = dir + 1;
    const Eigen::Vector2d left_vec = axisDirection(left_dir);
    const double coordinate = left_vec.dot(intersection) * (left_vec.x() + left_vec.y());  // along the new axis
    const double left_sign = left_vec.x() + left_vec.y();
    const double toward_probability = 0.5 + 0.5 * std::min(1.0, std::abs(coordinate) / options.area_half_size_m);
    const double r = unit(rng);
    double wanted_sign;
    if (coordinate == 0) {
      wanted_sign = r < 0.5 ? 1 : -1;
    } else {
      const double toward = coordinate > 0 ? -1 : 1;
      wanted_sign = r < toward_probability ? toward : -toward;
    }
    const bool left = left_sign == wanted_sign;
    route_.addTurn(left, options.turn_length_m);
    profile_.cruise(options.turn_length_m);
    dir = left ? dir + 1 : dir + 3;
    past_intersection = extent;
  }
}

VehicleState Drive::at(double t) const {
  const MotionAlongPath m = profile_.at(t);
  const PathPoint p = route_.at(m.s);
  const Eigen::Vector2d tangent(std::cos(p.heading), std::sin(p.heading));
  const Eigen::Vector2d normal(-tangent.y(), tangent.x());
  const Eigen::Vector2d velocity = m.v * tangent;
  const Eigen::Vector2d acceleration = m.a * tangent + m.v * m.v * p.curvature * normal;

  const Terrain terrain{options_.terrain_amplitude_m,
                        options_.terrain_wavelength_m > 0 ? 2 * M_PI / options_.terrain_wavelength_m : 0.0};
  const Eigen::Vector2d gradient = terrain.gradient(p.position);
  const Eigen::Vector2d hessian = terrain.hessianDiagonal(p.position);

  VehicleState out;
  out.grid_position = p.position;
  out.speed = m.v;
  out.along_track_acceleration = m.a;
  out.curvature = p.curvature;
  out.position << grid_.toEastNorth(p.position), terrain.height(p.position);
  out.velocity << grid_.toEastNorth(velocity), gradient.dot(velocity);
  out.acceleration << grid_.toEastNorth(acceleration),
      gradient.dot(acceleration) + hessian.dot(velocity.cwiseProduct(velocity));

  const double yaw = grid_.yawFromGridAngle(p.heading);
  const double pitch = std::atan(gradient.dot(tangent)) + options_.pitch_per_longitudinal_acceleration_deg * kDeg * m.a;
  const double roll = std::atan(gradient.dot(normal)) +
                      options_.roll_per_lateral_acceleration_deg * kDeg * m.v * m.v * p.curvature;
  // Nose up is a negative rotation about the left-pointing y axis.
  out.attitude = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return out;
}

Eigen::Vector3d Drive::angularRate(double t) const {
  constexpr double kHalfStep = 1e-3;
  const Eigen::Quaterniond before = at(t - kHalfStep).attitude;
  const Eigen::Quaterniond after = at(t + kHalfStep).attitude;
  const Eigen::AngleAxisd delta(before.conjugate() * after);  // body frame rotation over 2 ms
  return delta.axis() * (delta.angle() / (2 * kHalfStep));
}

}  // namespace canyon::sim

#pragma once
// The simulated car drive: a random route on the street grid (legs of a few blocks, 90-degree
// turns, an occasional red-light stop, a rest at the start), a smooth speed profile, gentle terrain,
// and the body attitude that goes with it (yaw along the track, pitch from grade and squat/dive,
// roll from cross slope and cornering). Body axes: x forward, y left, z up.
//
// Kinematics are exact functions of time in the origin's ENU frame (the tangent plane at the
// scenario origin, fixed to the Earth): velocity is the derivative of position and acceleration of
// velocity. Nothing here is random after construction.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>

#include "clients/sim/scenario.h"
#include "clients/sim/speed_profile.h"
#include "clients/sim/street_grid.h"
#include "clients/sim/street_route.h"

namespace canyon::sim {

struct VehicleState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // origin ENU, m
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // origin ENU, m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // origin ENU, m/s^2
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> origin ENU
  Eigen::Vector2d grid_position = Eigen::Vector2d::Zero();  // on the street grid, m
  double speed = 0;              // horizontal, m/s
  double along_track_acceleration = 0;  // m/s^2
  double curvature = 0;          // 1/m, positive left
};

class Drive {
 public:
  // Plans a drive that covers at least options.duration_s. Throws std::runtime_error when the
  // options make an infeasible plan (validateScenario rejects those first).
  Drive(const DriveOptions& options, const CityOptions& city, const StreetGrid& grid, std::mt19937_64& rng);

  VehicleState at(double t) const;  // t in seconds since the start

  // Angular rate of the body relative to the Earth, in the body frame (rad/s), by a central
  // difference of the attitude over +-1 ms (the attitude is smooth, so the error is ~1e-9 rad/s).
  Eigen::Vector3d angularRate(double t) const;

  const StreetRoute& route() const { return route_; }
  const SpeedProfile& profile() const { return profile_; }
  double plannedDuration() const { return profile_.endTime(); }

 private:
  DriveOptions options_;
  StreetGrid grid_;
  StreetRoute route_;
  SpeedProfile profile_;
};

// The stop line of a red-light stop: this far before the centre of the intersection.
double stopLineOffset(const CityOptions& city);

}  // namespace canyon::sim

#pragma once
// The frame of the simulated city: a Manhattan-like grid on the tangent plane at the scenario
// origin. Grid coordinates (u, v) are metres along the two street axes: u points at grid_bearing
// (clockwise from north), v 90 degrees to its left, so (u, v, up) is right-handed. Streets run along
// u at v = j * block_length and along v at u = i * block_length. Grid angles are counterclockwise
// from +u; ENU yaw is counterclockwise from east; azimuth is clockwise from north.
#include <Eigen/Core>

namespace canyon::sim {

class StreetGrid {
 public:
  StreetGrid(double bearing_rad, double block_length_m);

  double blockLength() const { return block_length_; }

  // Grid coordinates -> east/north (a rotation; directions convert the same way).
  Eigen::Vector2d toEastNorth(const Eigen::Vector2d& uv) const;
  Eigen::Vector2d toGrid(const Eigen::Vector2d& east_north) const;

  double yawFromGridAngle(double grid_angle) const;  // ENU yaw of a grid direction
  double gridAngleFromAzimuth(double azimuth) const;  // grid angle of a compass direction

 private:
  double bearing_;
  double block_length_;
  Eigen::Matrix2d grid_to_en_;
};

}  // namespace canyon::sim

#include "clients/sim/street_grid.h"

#include <cmath>

namespace canyon::sim {

StreetGrid::StreetGrid(double bearing_rad, double block_length_m)
    : bearing_(bearing_rad), block_length_(block_length_m) {
  const double s = std::sin(bearing_rad), c = std::cos(bearing_rad);
  // Columns: the u axis (azimuth = bearing) and the v axis (u turned 90 degrees to the left).
  grid_to_en_ << s, -c,
                 c, s;
}

Eigen::Vector2d StreetGrid::toEastNorth(const Eigen::Vector2d& uv) const { return grid_to_en_ * uv; }
Eigen::Vector2d StreetGrid::toGrid(const Eigen::Vector2d& en) const { return grid_to_en_.transpose() * en; }

double StreetGrid::yawFromGridAngle(double grid_angle) const { return grid_angle + M_PI / 2 - bearing_; }
double StreetGrid::gridAngleFromAzimuth(double azimuth) const { return bearing_ - azimuth; }

}  // namespace canyon::sim

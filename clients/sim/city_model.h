#pragma once
// The buildings of the simulated city, on the street grid (see street_grid.h). Every street has its
// own width; every block between streets is divided into lots x lots buildings, each a prism of its
// own height, or an open gap. Heights, widths and gaps are drawn once, at construction.
//
// skylineElevation traces a horizontal ray from a point through the lot grid and returns the highest
// elevation angle of any building edge it meets: a satellite below it is blocked.
#include <Eigen/Core>
#include <random>
#include <vector>

#include "clients/sim/scenario.h"

namespace canyon::sim {

class CityModel {
 public:
  // Buildings are drawn wherever the trace from a point within drive_reach_m of the origin (on
  // either grid axis) can meet one; beyond is open land. With city.buildings false there are none.
  CityModel(const CityOptions& city, double drive_reach_m, std::mt19937_64& rng);

  // Buildings farther than where the tallest one rises kMinRelevantElevation above the antenna
  // are ignored: such low elevations are below any sensible elevation mask.
  static constexpr double kMinRelevantElevation = 5 * M_PI / 180;
  double traceRange() const;

  // Highest elevation (rad) of the buildings seen from grid point p (at antenna height) towards the
  // grid angle `direction`, or 0 where there are none. The trace stops early once the skyline
  // reaches `stop_at` (a caller that only asks "is this elevation blocked?" passes it).
  double skylineElevation(const Eigen::Vector2d& p, double direction, double stop_at = M_PI / 2) const;

  // Height of the building at grid point p, 0 in streets, gaps and beyond the city.
  double heightAt(const Eigen::Vector2d& p) const;

  // Width of the street along u at v = index * block (axis 1) or along v at u = index * block (axis 0).
  double streetWidth(int axis, int index) const;

  bool hasBuildings() const { return options_.buildings; }

 private:
  // One axis of the lot grid: the street at index i is centred on i * block_length.
  struct Cell {
    int block = 0;
    int lot = -1;  // -1: in a street
  };
  Cell locate(int axis, double x) const;
  // Next cell boundary strictly beyond x in direction sign (+1 or -1).
  double nextBoundary(int axis, double x, int sign) const;
  void boundariesOfBlock(int axis, int block, std::vector<double>& out) const;
  double lotHeight(const Cell& cu, const Cell& cv) const;

  CityOptions options_;
  int half_extent_;
  int lots_;
  std::vector<double> widths_[2];   // by street index + half_extent (one more than blocks)
  std::vector<double> heights_;     // [block_u][block_v][lot_u][lot_v]
  double max_height_ = 0;
};

}  // namespace canyon::sim

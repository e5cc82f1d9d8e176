#include "clients/sim/city_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace canyon::sim {
namespace {
// Cells are identified just past a boundary, by this much (m), so rounding never revisits a cell.
constexpr double kNudge = 1e-7;
// Bound on the cells one trace visits; a trace crosses at most a few hundred.
constexpr int kMaxTraceSteps = 100000;
}  // namespace

CityModel::CityModel(const CityOptions& city, double drive_reach_m, std::mt19937_64& rng)
    : options_(city), lots_(std::max(1, city.lots_per_block_side)) {
  max_height_ = city.buildings ? city.building_height_max_m : 0;
  half_extent_ = static_cast<int>(std::ceil((drive_reach_m + traceRange()) / city.block_length_m)) + 1;
  if (!city.buildings) half_extent_ = 0;
  std::uniform_real_distribution<double> width(city.street_width_min_m, city.street_width_max_m);
  std::uniform_real_distribution<double> unit(0, 1);
  std::uniform_real_distribution<double> height(city.building_height_min_m, city.building_height_max_m);
  for (auto& w : widths_) {
    w.resize(2 * half_extent_ + 1);
    for (double& x : w) x = width(rng);
  }
  const std::size_t blocks = static_cast<std::size_t>(2 * half_extent_);
  heights_.resize(blocks * blocks * lots_ * lots_);
  for (double& h : heights_) {
    const bool gap = unit(rng) < city.gap_probability;
    const double drawn = height(rng);  // drawn either way: the stream does not depend on the gaps
    h = gap ? 0.0 : drawn;
  }
}

double CityModel::traceRange() const {
  return std::max(0.0, max_height_ - options_.antenna_height_m) / std::tan(kMinRelevantElevation);
}

double CityModel::streetWidth(int axis, int index) const {
  const int i = index + half_extent_;
  if (i < 0 || i >= static_cast<int>(widths_[axis].size())) return options_.street_width_min_m;
  return widths_[axis][i];
}

CityModel::Cell CityModel::locate(int axis, double x) const {
  const double L = options_.block_length_m;
  Cell c;
  c.block = static_cast<int>(std::floor(x / L));
  const double r = x - c.block * L;
  const double low = streetWidth(axis, c.block) / 2;
  const double high = L - streetWidth(axis, c.block + 1) / 2;
  if (r < low || r >= high) return c;
  c.lot = std::min(lots_ - 1, static_cast<int>((r - low) / ((high - low) / lots_)));
  return c;
}

void CityModel::boundariesOfBlock(int axis, int block, std::vector<double>& out) const {
  const double L = options_.block_length_m;
  const double start = block * L;
  const double low = start + streetWidth(axis, block) / 2;
  const double high = start + L - streetWidth(axis, block + 1) / 2;
  out.clear();
  out.push_back(start);
  for (int m = 0; m <= lots_; ++m) out.push_back(low + (high - low) * m / lots_);
  out.push_back(start + L);
}

double CityModel::nextBoundary(int axis, double x, int sign) const {
  const int block = static_cast<int>(std::floor(x / options_.block_length_m));
  thread_local std::vector<double> bounds;
  if (sign > 0) {
    for (int b = block; b <= block + 1; ++b) {
      boundariesOfBlock(axis, b, bounds);
      for (double v : bounds) {
        if (v > x) return v;
      }
    }
  } else {
    for (int b = block; b >= block - 1; --b) {
      boundariesOfBlock(axis, b, bounds);
      for (auto it = bounds.rbegin(); it != bounds.rend(); ++it) {
        if (*it < x) return *it;
      }
    }
  }
  return x + sign * options_.block_length_m;  // unreachable: a block always has a boundary beyond x
}

double CityModel::lotHeight(const Cell& cu, const Cell& cv) const {
  if (cu.lot < 0 || cv.lot < 0) return 0;
  const int bu = cu.block + half_extent_, bv = cv.block + half_extent_;
  const int n = 2 * half_extent_;
  if (bu < 0 || bv < 0 || bu >= n || bv >= n) return 0;
  return heights_[((static_cast<std::size_t>(bu) * n + bv) * lots_ + cu.lot) * lots_ + cv.lot];
}

double CityModel::heightAt(const Eigen::Vector2d& p) const {
  if (!options_.buildings) return 0;
  return lotHeight(locate(0, p.x()), locate(1, p.y()));
}

double CityModel::skylineElevation(const Eigen::Vector2d& p, double direction, double stop_at) const {
  if (!options_.buildings) return 0;
  const Eigen::Vector2d d(std::cos(direction), std::sin(direction));
  const double antenna = options_.antenna_height_m;
  const double range = traceRange();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double skyline = 0;
  double reach = range;  // no building beyond this can raise the skyline
  double t = 0;
  for (int step = 0; step < kMaxTraceSteps; ++step) {
    const Eigen::Vector2d x = p + (t + kNudge) * d;
    const double tu = d.x() != 0 ? (nextBoundary(0, x.x(), d.x() > 0 ? 1 : -1) - p.x()) / d.x() : kInf;
    const double tv = d.y() != 0 ? (nextBoundary(1, x.y(), d.y() > 0 ? 1 : -1) - p.y()) / d.y() : kInf;
    t = std::min(tu, tv);
    if (!(t <= reach)) break;
    // The ray enters a new cell at distance t: a building there hides everything below its top edge.
    const double h = heightAt(p + (t + kNudge) * d);
    if (h > antenna) {
      const double elevation = std::atan2(h - antenna, t);
      if (elevation > skyline) {
        skyline = elevation;
        if (skyline >= stop_at) return skyline;
        reach = std::min(range, (max_height_ - antenna) / std::tan(skyline));
      }
    }
  }
  return skyline;
}

}  // namespace canyon::sim

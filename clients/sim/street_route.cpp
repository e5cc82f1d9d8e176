#include "clients/sim/street_route.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace canyon::sim {
namespace {

// Heading change after arc length s of a left turn of length L: the integral of (pi/L) sin^2.
double turnAngle(double s, double L) { return M_PI * s / (2 * L) - std::sin(2 * M_PI * s / L) / 4; }

// Nodes and weights of n-point Gauss-Legendre quadrature on [-1, 1], by Newton's method on P_n.
template <int N>
struct GaussLegendre {
  std::array<double, N> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < N; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (N + 0.5));
      double dp = 1;
      for (int iteration = 0; iteration < 100; ++iteration) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= N; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (z * p1 - p0) / (z * z - 1);
        const double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-15) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};
const GaussLegendre<20>& quadrature() {
  static const GaussLegendre<20> q;
  return q;
}

// Displacement after arc length s of a left turn of length L, in the turn's entry frame.
Eigen::Vector2d turnDisplacement(double s, double L) {
  const auto& q = quadrature();
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < q.x.size(); ++i) {
    const double u = 0.5 * s * (q.x[i] + 1);
    const double a = turnAngle(u, L);
    sum += q.w[i] * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return 0.5 * s * sum;
}

Eigen::Vector2d direction(double heading) { return {std::cos(heading), std::sin(heading)}; }

}  // namespace

StreetRoute::StreetRoute(const Eigen::Vector2d& start, double heading) : end_(start), end_heading_(heading) {}

void StreetRoute::addStraight(double length) {
  if (!(length > 0)) return;
  pieces_.push_back({length_, length, end_, end_heading_, 0});
  length_ += length;
  end_ += length * direction(end_heading_);
}

void StreetRoute::addTurn(bool left, double length) {
  const Piece piece{length_, length, end_, end_heading_, left ? 1 : -1};
  pieces_.push_back(piece);
  const PathPoint exit = pointOnPiece(piece, length);
  length_ += length;
  end_ = exit.position;
  // Streets run along the grid axes: keep the exit heading an exact multiple of 90 degrees so that
  // rounding does not accumulate over hundreds of turns.
  end_heading_ = std::round(exit.heading / (M_PI / 2)) * (M_PI / 2);
}

PathPoint StreetRoute::pointOnPiece(const Piece& p, double ds) const {
  PathPoint out;
  if (p.turn == 0) {
    out.position = p.start + ds * direction(p.heading0);
    out.heading = p.heading0;
    return out;
  }
  const double sign = p.turn;
  const Eigen::Vector2d local = turnDisplacement(ds, p.length);
  const Eigen::Vector2d t = direction(p.heading0);
  const Eigen::Vector2d n(-t.y(), t.x());  // left of the entry direction
  out.position = p.start + local.x() * t + sign * local.y() * n;
  out.heading = p.heading0 + sign * turnAngle(ds, p.length);
  const double sn = std::sin(M_PI * ds / p.length);
  out.curvature = sign * M_PI / p.length * sn * sn;
  return out;
}

PathPoint StreetRoute::at(double s) const {
  if (pieces_.empty() || s >= length_) {
    PathPoint out;
    out.position = end_ + std::max(0.0, s - length_) * direction(end_heading_);
    out.heading = end_heading_;
    return out;
  }
  s = std::max(s, 0.0);
  // The last piece starting at or before s.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                             [](double value, const Piece& p) { return value < p.s0; });
  const Piece& p = *(it - 1);
  return pointOnPiece(p, std::min(s - p.s0, p.length));
}

double StreetRoute::turnExtent(double turn_length) { return turnDisplacement(turn_length, turn_length).x(); }

}  // namespace canyon::sim

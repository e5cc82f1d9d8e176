#pragma once
// The geometric path of a drive in grid coordinates, as a function of arc length s: straight pieces
// joined by 90-degree turns. In a turn of length L the curvature is (pi / L) sin^2(pi s / L), so
// curvature and its derivative are continuous: at any smooth speed the lateral acceleration and
// the yaw rate are continuous, as in a real car. Positions inside turns are integrated with
// Gauss-Legendre quadrature (exact to rounding for this smooth integrand).
#include <Eigen/Core>
#include <vector>

namespace canyon::sim {

struct PathPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // grid, m
  double heading = 0;    // grid angle of the direction of travel, rad
  double curvature = 0;  // 1/m, positive when turning left
};

class StreetRoute {
 public:
  // A route starts at `start` heading along `heading` (grid angle).
  StreetRoute(const Eigen::Vector2d& start, double heading);

  void addStraight(double length);
  void addTurn(bool left, double length);  // a 90-degree turn

  double length() const { return length_; }

  // The point at arc length s; s beyond the end continues straight, s < 0 is the start.
  PathPoint at(double s) const;

  // How far a 90-degree turn of the given arc length reaches along its entry direction (equal to
  // how far it reaches along its exit direction, by symmetry): a turn centred on an intersection
  // starts this far before it and ends this far after it.
  static double turnExtent(double turn_length);

 private:
  struct Piece {
    double s0 = 0, length = 0;
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    double heading0 = 0;
    int turn = 0;  // 0 straight, +1 left, -1 right
  };
  PathPoint pointOnPiece(const Piece& p, double ds) const;

  std::vector<Piece> pieces_;
  Eigen::Vector2d end_;
  double end_heading_;
  double length_ = 0;
};

}  // namespace canyon::sim

#include "solver/gnss/dop.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "solver/geodesy.h"

namespace canyon {
namespace {
// Smallest accepted eigenvalue of G^T G relative to its largest: below this the geometry is
// degenerate (e.g. all satellites on one line) and the DOPs would be numerical noise.
constexpr double kMinRelativeEigenvalue = 1e-12;
}  // namespace

Dop computeDop(const Vec3& receiver_ecef, const std::vector<SatelliteObservation>& sats) {
  Dop dop;
  if (!receiver_ecef.allFinite()) return dop;
  std::array<int, kNumSystems> column{};
  column.fill(-1);
  int num_columns = 3;
  for (const auto& s : sats) {
    const int sys = index(s.system);
    if (sys < 0 || sys >= kNumSystems) return dop;
    if (column[sys] < 0) column[sys] = num_columns++;
  }
  const int n = static_cast<int>(sats.size());
  if (n < num_columns) return dop;

  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, num_columns);
  for (int i = 0; i < n; ++i) {
    const Vec3 los = sats[i].sat_position - receiver_ecef;
    const double distance = los.norm();
    if (!std::isfinite(distance) || distance <= 0) return dop;
    g.block<1, 3>(i, 0) = -los.transpose() / distance;
    g(i, column[index(sats[i].system)]) = 1.0;
  }
  const Eigen::MatrixXd normal = g.transpose() * g;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(normal);
  if (eig.info() != Eigen::Success) return dop;
  const Eigen::VectorXd values = eig.eigenvalues();  // ascending
  if (!(values(0) > kMinRelativeEigenvalue * values(num_columns - 1))) return dop;
  const Eigen::MatrixXd q = eig.eigenvectors() * values.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();

  const Mat3 r_gl = enuToEcefRotation(receiver_ecef);
  const Mat3 q_enu = r_gl.transpose() * q.topLeftCorner<3, 3>() * r_gl;
  dop.gdop = std::sqrt(q.trace());
  dop.pdop = std::sqrt(q_enu.trace());
  dop.hdop = std::sqrt(q_enu(0, 0) + q_enu(1, 1));
  dop.vdop = std::sqrt(q_enu(2, 2));
  dop.valid = true;
  return dop;
}

}  // namespace canyon

#include "solver/ins/so3.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace canyon::ins {
namespace {
// Below this angle the closed forms lose digits to cancellation; their series are exact to rounding.
constexpr double kSmallAngle = 1e-5;
}  // namespace

Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Mat3 expMap(const Vec3& phi) {
  const double angle = phi.norm();
  const Mat3 k = skew(phi);
  if (angle < kSmallAngle) return Mat3::Identity() + k + 0.5 * k * k;
  return Mat3::Identity() + std::sin(angle) / angle * k + (1 - std::cos(angle)) / (angle * angle) * k * k;
}

Vec3 logMap(const Mat3& r) {
  const double cos_angle = std::clamp(0.5 * (r.trace() - 1), -1.0, 1.0);
  const Vec3 axial(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));  // 2 sin(angle) axis
  // atan2 rather than acos: acos loses half the digits where the cosine is near +-1.
  const double angle = std::atan2(0.5 * axial.norm(), cos_angle);
  if (angle < kSmallAngle) return 0.5 * axial;
  if (M_PI - angle > 1e-3) return angle / axial.norm() * axial;
  // Near pi the axial part vanishes: take the axis from the symmetric part,
  // (R + R^T) / 2 = cos(angle) I + (1 - cos(angle)) a a^T, and its sign from the axial part.
  const Mat3 aat = (0.5 * (r + r.transpose()) - cos_angle * Mat3::Identity()) / (1 - cos_angle);
  int k = 0;
  aat.diagonal().maxCoeff(&k);
  Vec3 axis = aat.col(k) / std::sqrt(aat(k, k));
  if (axis.dot(axial) < 0) axis = -axis;
  return angle * axis.normalized();
}

Mat3 rightJacobian(const Vec3& phi) {
  const double angle = phi.norm();
  const Mat3 k = skew(phi);
  if (angle < kSmallAngle) return Mat3::Identity() - 0.5 * k + k * k / 6.0;
  const double a2 = angle * angle;
  return Mat3::Identity() - (1 - std::cos(angle)) / a2 * k + (angle - std::sin(angle)) / (a2 * angle) * k * k;
}

Mat3 rightJacobianInverse(const Vec3& phi) {
  const double angle = phi.norm();
  const Mat3 k = skew(phi);
  if (angle < kSmallAngle) return Mat3::Identity() + 0.5 * k + k * k / 12.0;
  const double a2 = angle * angle;
  const double c = 1 / a2 - (1 + std::cos(angle)) / (2 * angle * std::sin(angle));
  return Mat3::Identity() + 0.5 * k + c * k * k;
}

Mat3 orthonormalize(const Mat3& m) {
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Mat3 u = svd.matrixU();
    u.col(2) = -u.col(2);
    r = u * svd.matrixV().transpose();
  }
  return r;
}

Mat3 retract(const Mat3& rotation, const Vec3& dphi) { return orthonormalize(rotation * expMap(dphi)); }

}  // namespace canyon::ins

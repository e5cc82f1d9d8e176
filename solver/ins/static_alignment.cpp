#include "solver/ins/static_alignment.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/geodesy.h"

namespace canyon::ins {
namespace {

StaticAlignmentResult refuse(std::string reason) {
  StaticAlignmentResult out;
  out.refusal = Refusal{RefusalCode::RejectedByModel, "static alignment: " + std::move(reason)};
  return out;
}

// Per-axis standard deviation around the mean.
Vec3 spread(const std::vector<ImuSample>& samples, const Vec3& mean, Vec3 (*value)(const ImuSample&)) {
  Vec3 sum = Vec3::Zero();
  for (const ImuSample& s : samples) sum += (value(s) - mean).cwiseAbs2();
  return (sum / static_cast<double>(samples.size())).cwiseSqrt();
}

Vec3 forceOf(const ImuSample& s) { return s.specific_force; }
Vec3 rateOf(const ImuSample& s) { return s.angular_rate; }

}  // namespace

Mat3 localAttitude(double roll, double pitch, double heading) {
  return (Eigen::AngleAxisd(heading, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

StaticAlignmentResult alignStatic(const std::vector<ImuSample>& at_rest, const Vec3& position, double heading,
                                  const StaticAlignmentOptions& options) {
  const int n = static_cast<int>(at_rest.size());
  if (n < options.min_samples) return refuse(fmt::format("{} samples, at least {} needed", n, options.min_samples));
  Vec3 force = Vec3::Zero(), rate = Vec3::Zero();
  for (const ImuSample& s : at_rest) {
    if (!s.specific_force.allFinite() || !s.angular_rate.allFinite())
      return refuse(fmt::format("sample at {} ns is not finite", s.time));
    force += s.specific_force;
    rate += s.angular_rate;
  }
  force /= n;
  rate /= n;
  const Vec3 force_spread = spread(at_rest, force, forceOf), rate_spread = spread(at_rest, rate, rateOf);
  if (force_spread.maxCoeff() > options.max_force_spread)
    return refuse(fmt::format("specific force varies by {:.3f} m/s^2 (over {:.3f}): not at rest",
                              force_spread.maxCoeff(), options.max_force_spread));
  if (rate_spread.maxCoeff() > options.max_rate_spread)
    return refuse(fmt::format("angular rate varies by {:.4f} rad/s (over {:.4f}): not at rest",
                              rate_spread.maxCoeff(), options.max_rate_spread));
  const double gravity = normalGravityEcef(position).norm();
  if (std::abs(force.norm() - gravity) > options.max_gravity_mismatch)
    return refuse(fmt::format("mean specific force {:.3f} m/s^2 is not gravity ({:.3f} m/s^2)", force.norm(), gravity));

  // At rest f_b = R_LB^T (0, 0, g): f = g (-sin pitch, cos pitch sin roll, cos pitch cos roll).
  StaticAlignment a;
  a.roll = std::atan2(force.y(), force.z());
  a.pitch = std::atan2(-force.x(), std::hypot(force.y(), force.z()));
  a.heading = heading;
  a.attitude = enuToEcefRotation(position) * localAttitude(a.roll, a.pitch, heading);
  a.gyro_bias = rate - a.attitude.transpose() * earthRotationEcef();
  a.mean_force = force;
  a.samples = n;
  StaticAlignmentResult out;
  out.alignment = a;
  return out;
}

}  // namespace canyon::ins

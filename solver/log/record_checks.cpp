#include "solver/log/record_checks.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

#include "solver/log/log_angles.h"
#include "solver/log/log_format.h"

namespace canyon {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;  // the double nearest pi/2
constexpr double kTwoPi = 6.28318530717958647692;

std::optional<std::string> timeProblem(GpsNanos t) {
  if (t < 0) return fmt::format("t_ns {} is negative (GPS time starts at the GPS epoch)", t);
  return std::nullopt;
}

std::optional<std::string> nonFinite(const char* name, double value) {
  if (!std::isfinite(value)) return fmt::format("{} is NaN or infinite", name);
  return std::nullopt;
}

std::optional<std::string> nonFinite(const std::array<const char*, 3>& names, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (auto p = nonFinite(names[i], v[i])) return p;
  }
  return std::nullopt;
}

bool validSystem(GnssSystem s) { return index(s) >= 0 && index(s) < kNumSystems; }

std::optional<std::string> covarianceProblem(const Mat3& c) {
  static constexpr const char* kNames[3][3] = {
      {"cxx", "cxy", "cxz"}, {"cxy", "cyy", "cyz"}, {"cxz", "cyz", "czz"}};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (auto p = nonFinite(kNames[i][j], c(i, j))) return p;
    }
  }
  // The file holds the upper triangle only; anything else would not survive a write.
  const double scale = c.cwiseAbs().maxCoeff();
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > kCovarianceEigenTolerance * scale) {
    return std::string("covariance is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(c, Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success || !eigen.eigenvalues().allFinite()) {
    return std::string("covariance eigenvalues could not be computed");
  }
  const double smallest = eigen.eigenvalues().minCoeff();
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  if (smallest < -kCovarianceEigenTolerance * largest) {
    return fmt::format(
        "covariance is not symmetric positive semi-definite (smallest eigenvalue {:.6g} m^2)",
        smallest);
  }
  return std::nullopt;
}

}  // namespace

std::string satelliteName(const SatelliteObservation& o) {
  const char letter = validSystem(o.system) ? systemLetter(o.system) : '?';
  return fmt::format("{}{:02d}", letter, o.prn);
}

std::optional<std::string> recordProblem(const ImuSample& s) {
  if (auto p = timeProblem(s.time)) return p;
  if (auto p = nonFinite({"fx", "fy", "fz"}, s.specific_force)) return p;
  if (auto p = nonFinite({"wx", "wy", "wz"}, s.angular_rate)) return p;
  if (s.orientation) {
    const Eigen::Quaterniond& q = *s.orientation;
    if (auto p = nonFinite("qw", q.w())) return p;
    if (auto p = nonFinite({"qx", "qy", "qz"}, q.vec())) return p;
    const double norm = q.norm();
    if (!(std::fabs(norm - 1.0) <= kQuaternionNormTolerance)) {
      return fmt::format("quaternion norm {:.6g} is not within {} of 1 (not a rotation)", norm,
                         kQuaternionNormTolerance);
    }
  }
  return std::nullopt;
}

std::optional<std::string> satelliteProblem(const SatelliteObservation& o) {
  if (!validSystem(o.system)) {
    return fmt::format("constellation code {} is not G, R, E or C", index(o.system));
  }
  if (o.prn < kMinPrn || o.prn > kMaxPrn) {
    return fmt::format("PRN {} is out of range {}..{}", o.prn, kMinPrn, kMaxPrn);
  }
  if (auto p = nonFinite("pr_m", o.pseudorange)) return p;
  if (auto p = nonFinite({"sx", "sy", "sz"}, o.sat_position)) return p;
  if (auto p = nonFinite({"svx", "svy", "svz"}, o.sat_velocity)) return p;
  if (auto p = nonFinite("satclk_m", o.satellite_clock)) return p;
  if (auto p = nonFinite("iono_m", o.iono)) return p;
  if (auto p = nonFinite("tropo_m", o.tropo)) return p;
  if (auto p = nonFinite("el_deg", o.elevation)) return p;
  if (auto p = nonFinite("az_deg", o.azimuth)) return p;
  if (auto p = nonFinite("cn0_dbhz", o.cn0)) return p;
  if (auto p = nonFinite("doppler_hz", o.doppler)) return p;
  if (o.elevation < -kHalfPi || o.elevation > kHalfPi) {
    return fmt::format("el_deg {} is outside [-90, 90] deg", logDegreesText(o.elevation));
  }
  if (o.azimuth < -kTwoPi || o.azimuth > kTwoPi) {
    return fmt::format("az_deg {} is outside [-360, 360] deg", logDegreesText(o.azimuth));
  }
  if (o.cn0 < 0) return fmt::format("cn0_dbhz {} is negative", o.cn0);
  return std::nullopt;
}

std::optional<std::string> recordProblem(const PseudorangeEpoch& e) {
  if (auto p = timeProblem(e.time)) return p;
  if (e.observations.empty()) return std::string("GNSS epoch has no satellites");
  if (e.observations.size() > static_cast<std::size_t>(kMaxSatellitesPerEpoch)) {
    return fmt::format("GNSS epoch has {} satellites, more than the {} distinct ones possible",
                       e.observations.size(), kMaxSatellitesPerEpoch);
  }
  for (std::size_t i = 0; i < e.observations.size(); ++i) {
    const SatelliteObservation& o = e.observations[i];
    if (auto p = satelliteProblem(o)) return fmt::format("SAT {}: {}", satelliteName(o), *p);
    for (std::size_t j = 0; j < i; ++j) {
      if (e.observations[j].system == o.system && e.observations[j].prn == o.prn) {
        return fmt::format("SAT {} appears twice in the epoch (duplicate satellite)",
                           satelliteName(o));
      }
    }
  }
  return std::nullopt;
}

std::optional<std::string> recordProblem(const PositionFix& f) {
  if (auto p = timeProblem(f.time)) return p;
  if (auto p = nonFinite({"x", "y", "z"}, f.position)) return p;
  if (auto p = nonFinite("hdop", f.hdop)) return p;
  if (f.hdop < 0) return fmt::format("hdop {} is negative", f.hdop);
  if (f.num_satellites < 0) return fmt::format("nsat {} is negative", f.num_satellites);
  if (f.covariance) return covarianceProblem(*f.covariance);
  return std::nullopt;
}

std::optional<std::string> recordProblem(const GroundTruth& t) {
  if (auto p = timeProblem(t.time)) return p;
  if (auto p = nonFinite({"x", "y", "z"}, t.position)) return p;
  if (auto p = nonFinite({"vx", "vy", "vz"}, t.velocity)) return p;
  return std::nullopt;
}

std::optional<std::string> recordProblem(const OdometrySample& s) {
  if (auto p = timeProblem(s.time)) return p;
  if (auto p = nonFinite("speed", s.speed)) return p;
  if (auto p = nonFinite("yaw_rate", s.yaw_rate)) return p;
  if (auto p = nonFinite("speed_var", s.speed_variance)) return p;
  if (auto p = nonFinite("yaw_rate_var", s.yaw_rate_variance)) return p;
  if (!(s.speed_variance > 0)) return fmt::format("speed_var {} must be > 0", s.speed_variance);
  if (!(s.yaw_rate_variance > 0)) return fmt::format("yaw_rate_var {} must be > 0", s.yaw_rate_variance);
  if (s.body_velocity) return nonFinite({"vx", "vy", "vz"}, *s.body_velocity);
  return std::nullopt;
}

std::optional<std::string> recordProblem(const LogRecord& r) {
  return std::visit([](const auto& sample) { return recordProblem(sample); }, r);
}

}  // namespace canyon

#include "idl/conversions/measurements.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "idl/bounded_string.h"
#include "idl/conversions/system_code.h"

// GCC 12 reports -Wmaybe-uninitialized when a disengaged std::optional of a fixed-size Eigen type
// is moved (its storage is copied bytewise whether engaged or not). The values are never read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace canyon {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// ---- to the wire ------------------------------------------------------------------------------

template <class Sample>
void stampHeader(Sample& sample, const char* type, std::string_view vehicle_id, GpsNanos time,
                 std::uint64_t seq) {
  if (vehicle_id.empty()) {
    throw std::invalid_argument(std::string("toWire(") + type + "): vehicle_id is empty");
  }
  if (!copyBounded(sample.vehicle_id, vehicle_id)) {
    throw std::invalid_argument(fmt::format(
        "toWire({}): vehicle_id '{}' does not fit the wire's string<{}> (or contains a NUL)", type,
        vehicle_id, sizeof(sample.vehicle_id) - 1));
  }
  sample.time_ns = time;
  sample.seq = seq;
}

void put3(double (&dst)[3], const Vec3& v) {
  for (int i = 0; i < 3; ++i) dst[i] = v[i];
}

Vec3 get3(const double (&src)[3]) { return Vec3(src[0], src[1], src[2]); }

// ---- from the wire: checks --------------------------------------------------------------------

struct Failure {
  std::string reason;
  std::int32_t code;
};
using Check = std::optional<Failure>;

Check invalid(std::string reason) { return Failure{std::move(reason), canyon_v1_DIAGNOSTIC_INVALID_VALUE}; }

Check finite(const std::string& field, double v) {
  if (std::isfinite(v)) return std::nullopt;
  return invalid(fmt::format("{} = {} (must be finite)", field, v));
}

template <std::size_t N>
Check finiteArray(const std::string& field, const double (&v)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) return invalid(fmt::format("{}[{}] = {} (must be finite)", field, i, v[i]));
  }
  return std::nullopt;
}

Check atLeast(const std::string& field, double v, double lo) {
  if (auto f = finite(field, v)) return f;
  if (v >= lo) return std::nullopt;
  return invalid(fmt::format("{} = {} (must be >= {})", field, v, lo));
}

// A variance a factor divides by: zero would give it an infinite weight.
Check positive(const std::string& field, double v) {
  if (auto f = finite(field, v)) return f;
  if (v > 0) return std::nullopt;
  return invalid(fmt::format("{} = {} (must be > 0)", field, v));
}

Check within(const std::string& field, double v, double lo, double hi, std::string_view bounds) {
  if (auto f = finite(field, v)) return f;
  if (v >= lo && v <= hi) return std::nullopt;
  return invalid(fmt::format("{} = {} (must be within {})", field, v, bounds));
}

// A row-major 3x3 (n = 9) or upper-triangle (xx xy xz yy yz zz) covariance: finite, variances >= 0.
Check covariance(const std::string& field, const double* v, int n) {
  static constexpr int kDiagonal9[] = {0, 4, 8};
  static constexpr int kDiagonal6[] = {0, 3, 5};
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return invalid(fmt::format("{}[{}] = {} (must be finite)", field, i, v[i]));
  }
  for (int d : (n == 9 ? kDiagonal9 : kDiagonal6)) {
    if (v[d] < 0) return invalid(fmt::format("{}[{}] = {} (a variance, must be >= 0)", field, d, v[d]));
  }
  return std::nullopt;
}

template <class Sample>
WireHeader headerOf(const Sample& sample) {
  return WireHeader{std::string(boundedView(sample.vehicle_id)), sample.time_ns, sample.seq};
}

Check checkHeader(const WireHeader& header) {
  if (header.vehicle_id.empty()) {
    return Failure{"vehicle_id is empty (every sample names its vehicle)",
                   canyon_v1_DIAGNOSTIC_BAD_VEHICLE_ID};
  }
  if (header.time < 0) {
    return invalid(fmt::format("time_ns = {} (GPS time, must be >= 0)", header.time));
  }
  return std::nullopt;
}

template <class T>
Decoded<T> rejected(Failure failure, WireHeader header) {
  return Decoded<T>::reject(std::move(failure.reason), failure.code, std::move(header));
}

Check checkObservation(const canyon_v1_SatelliteObservation& o, std::size_t i) {
  const std::string at = fmt::format("observations[{}]", i);
  if (!wire::systemFromCode(o.system)) {
    return Failure{fmt::format("{}.system = {} (unknown system code; known: 0..{})", at, o.system,
                               kNumSystems - 1),
                   canyon_v1_DIAGNOSTIC_UNKNOWN_CODE};
  }
  if (o.prn == 0) return invalid(at + ".prn = 0 (PRNs start at 1)");
  if (auto f = finite(at + ".pseudorange_m", o.pseudorange_m)) return f;
  if (o.pseudorange_m <= 0) {
    return invalid(fmt::format("{}.pseudorange_m = {} (must be > 0)", at, o.pseudorange_m));
  }
  if (auto f = finiteArray(at + ".sat_position", o.sat_position)) return f;
  if (auto f = finiteArray(at + ".sat_velocity", o.sat_velocity)) return f;
  if (auto f = finite(at + ".satellite_clock_m", o.satellite_clock_m)) return f;
  if (auto f = finite(at + ".iono_m", o.iono_m)) return f;
  if (auto f = finite(at + ".tropo_m", o.tropo_m)) return f;
  if (auto f = within(at + ".elevation_rad", o.elevation_rad, -kHalfPi, kHalfPi, "[-pi/2, pi/2]")) {
    return f;
  }
  if (auto f = finite(at + ".azimuth_rad", o.azimuth_rad)) return f;
  if (auto f = atLeast(at + ".cn0_dbhz", o.cn0_dbhz, 0.0)) return f;
  if (auto f = finite(at + ".doppler_hz", o.doppler_hz)) return f;
  return std::nullopt;
}

}  // namespace

// ---- IMU --------------------------------------------------------------------------------------

OwnedSample<canyon_v1_ImuSample> toWire(const ImuSample& imu, std::string_view vehicle_id,
                                        std::uint64_t seq) {
  OwnedSample<canyon_v1_ImuSample> out;
  stampHeader(*out, "ImuSample", vehicle_id, imu.time, seq);
  put3(out->specific_force, imu.specific_force);
  put3(out->angular_rate, imu.angular_rate);
  out->has_orientation = imu.orientation.has_value();
  if (imu.orientation) {
    const Eigen::Quaterniond& q = *imu.orientation;
    out->orientation_wxyz[0] = q.w();
    out->orientation_wxyz[1] = q.x();
    out->orientation_wxyz[2] = q.y();
    out->orientation_wxyz[3] = q.z();
  }
  return out;
}

Decoded<ImuSample> fromWire(const canyon_v1_ImuSample& s) {
  WireHeader header = headerOf(s);
  if (auto f = checkHeader(header)) return rejected<ImuSample>(*f, std::move(header));
  Check check = finiteArray("specific_force", s.specific_force);
  if (!check) check = finiteArray("angular_rate", s.angular_rate);
  if (!check && s.has_orientation) {
    check = finiteArray("orientation_wxyz", s.orientation_wxyz);
    if (!check) {
      const double* q = s.orientation_wxyz;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
        check = invalid(fmt::format("orientation_wxyz has norm {} (must be a unit quaternion, within {})",
                                    norm, kQuaternionNormTolerance));
      }
    }
  }
  if (!check && s.has_specific_force_covariance) {
    check = covariance("specific_force_covariance", s.specific_force_covariance, 9);
  }
  if (!check && s.has_angular_rate_covariance) {
    check = covariance("angular_rate_covariance", s.angular_rate_covariance, 9);
  }
  if (!check && s.has_orientation_covariance) {
    check = covariance("orientation_covariance", s.orientation_covariance, 9);
  }
  if (check) return rejected<ImuSample>(*check, std::move(header));

  ImuSample imu;
  imu.time = s.time_ns;
  imu.specific_force = get3(s.specific_force);
  imu.angular_rate = get3(s.angular_rate);
  if (s.has_orientation) {
    const double* q = s.orientation_wxyz;
    imu.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  return Decoded<ImuSample>::accept(std::move(imu), std::move(header));
}

// ---- pseudorange epoch ------------------------------------------------------------------------

OwnedSample<canyon_v1_PseudorangeEpoch> toWire(const PseudorangeEpoch& epoch,
                                               std::string_view vehicle_id, std::uint64_t seq) {
  if (epoch.observations.size() > canyon_v1_MAX_SATELLITES) {
    throw std::invalid_argument(fmt::format(
        "toWire(PseudorangeEpoch): {} observations, the wire carries at most {} per epoch",
        epoch.observations.size(), canyon_v1_MAX_SATELLITES));
  }
  OwnedSample<canyon_v1_PseudorangeEpoch> out;
  stampHeader(*out, "PseudorangeEpoch", vehicle_id, epoch.time, seq);
  allocateSequence(out->observations, static_cast<std::uint32_t>(epoch.observations.size()));
  for (std::size_t i = 0; i < epoch.observations.size(); ++i) {
    const SatelliteObservation& in = epoch.observations[i];
    if (in.prn < 1 || in.prn > 255) {
      throw std::invalid_argument(fmt::format(
          "toWire(PseudorangeEpoch): observations[{}].prn = {} (the wire carries 1..255)", i, in.prn));
    }
    if (!wire::systemFromCode(wire::systemCode(in.system))) {
      throw std::invalid_argument(fmt::format(
          "toWire(PseudorangeEpoch): observations[{}].system = {} (not a known GnssSystem)", i,
          index(in.system)));
    }
    canyon_v1_SatelliteObservation& o = out->observations._buffer[i];
    o.system = wire::systemCode(in.system);
    o.prn = static_cast<std::uint8_t>(in.prn);
    o.pseudorange_m = in.pseudorange;
    put3(o.sat_position, in.sat_position);
    put3(o.sat_velocity, in.sat_velocity);
    o.satellite_clock_m = in.satellite_clock;
    o.iono_m = in.iono;
    o.tropo_m = in.tropo;
    o.elevation_rad = in.elevation;
    o.azimuth_rad = in.azimuth;
    o.cn0_dbhz = in.cn0;
    o.doppler_hz = in.doppler;
  }
  return out;
}

Decoded<PseudorangeEpoch> fromWire(const canyon_v1_PseudorangeEpoch& s) {
  WireHeader header = headerOf(s);
  if (auto f = checkHeader(header)) return rejected<PseudorangeEpoch>(*f, std::move(header));
  const std::uint32_t count = s.observations._length;
  if (count > canyon_v1_MAX_SATELLITES) {
    return rejected<PseudorangeEpoch>(
        Failure{fmt::format("observations: {} satellites (at most {})", count, canyon_v1_MAX_SATELLITES),
                canyon_v1_DIAGNOSTIC_BAD_COUNT},
        std::move(header));
  }
  if (count > 0 && s.observations._buffer == nullptr) {
    return rejected<PseudorangeEpoch>(
        Failure{fmt::format("observations: length {} but no buffer", count), canyon_v1_DIAGNOSTIC_BAD_COUNT},
        std::move(header));
  }
  std::set<std::pair<std::uint8_t, std::uint8_t>> seen;
  PseudorangeEpoch epoch;
  epoch.time = s.time_ns;
  epoch.observations.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    const canyon_v1_SatelliteObservation& o = s.observations._buffer[i];
    if (auto f = checkObservation(o, i)) return rejected<PseudorangeEpoch>(*f, std::move(header));
    const GnssSystem system = *wire::systemFromCode(o.system);
    if (!seen.emplace(o.system, o.prn).second) {
      return rejected<PseudorangeEpoch>(
          Failure{fmt::format("observations[{}]: satellite {}{:02d} appears twice in one epoch", i,
                              systemLetter(system), o.prn),
                  canyon_v1_DIAGNOSTIC_DUPLICATE},
          std::move(header));
    }
    SatelliteObservation& out = epoch.observations.emplace_back();
    out.system = system;
    out.prn = o.prn;
    out.pseudorange = o.pseudorange_m;
    out.sat_position = get3(o.sat_position);
    out.sat_velocity = get3(o.sat_velocity);
    out.satellite_clock = o.satellite_clock_m;
    out.iono = o.iono_m;
    out.tropo = o.tropo_m;
    out.elevation = o.elevation_rad;
    out.azimuth = o.azimuth_rad;
    out.cn0 = o.cn0_dbhz;
    out.doppler = o.doppler_hz;
  }
  return Decoded<PseudorangeEpoch>::accept(std::move(epoch), std::move(header));
}

// ---- position fix -----------------------------------------------------------------------------

OwnedSample<canyon_v1_PositionFix> toWire(const PositionFix& fix, std::string_view vehicle_id,
                                          std::uint64_t seq) {
  OwnedSample<canyon_v1_PositionFix> out;
  stampHeader(*out, "PositionFix", vehicle_id, fix.time, seq);
  put3(out->position, fix.position);
  out->has_covariance = fix.covariance.has_value();
  if (fix.covariance) {
    const Mat3& c = *fix.covariance;
    const double upper[6] = {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)};
    for (int i = 0; i < 6; ++i) out->covariance_upper[i] = upper[i];
  }
  out->hdop = fix.hdop;
  out->num_satellites = fix.num_satellites;
  return out;
}

Decoded<PositionFix> fromWire(const canyon_v1_PositionFix& s) {
  WireHeader header = headerOf(s);
  if (auto f = checkHeader(header)) return rejected<PositionFix>(*f, std::move(header));
  Check check = finiteArray("position", s.position);
  if (!check && s.has_covariance) check = covariance("covariance_upper", s.covariance_upper, 6);
  if (!check) check = atLeast("hdop", s.hdop, 0.0);
  if (!check && s.num_satellites < 0) {
    check = invalid(fmt::format("num_satellites = {} (must be >= 0)", s.num_satellites));
  }
  if (check) return rejected<PositionFix>(*check, std::move(header));

  PositionFix fix;
  fix.time = s.time_ns;
  fix.position = get3(s.position);
  if (s.has_covariance) {
    const double* u = s.covariance_upper;
    Mat3 c;
    c << u[0], u[1], u[2],  //
        u[1], u[3], u[4],   //
        u[2], u[4], u[5];
    fix.covariance = c;
  }
  fix.hdop = s.hdop;
  fix.num_satellites = s.num_satellites;
  return Decoded<PositionFix>::accept(std::move(fix), std::move(header));
}

// ---- odometry ---------------------------------------------------------------------------------

OwnedSample<canyon_v1_OdometrySample> toWire(const OdometrySample& odometry, std::string_view vehicle_id,
                                             std::uint64_t seq) {
  OwnedSample<canyon_v1_OdometrySample> out;
  stampHeader(*out, "OdometrySample", vehicle_id, odometry.time, seq);
  out->speed_mps = odometry.speed;
  out->yaw_rate_rps = odometry.yaw_rate;
  out->speed_variance = odometry.speed_variance;
  out->yaw_rate_variance = odometry.yaw_rate_variance;
  out->has_body_velocity = odometry.body_velocity.has_value();
  put3(out->body_velocity, odometry.body_velocity.value_or(Vec3::Zero()));
  return out;
}

Decoded<OdometrySample> fromWire(const canyon_v1_OdometrySample& s) {
  WireHeader header = headerOf(s);
  if (auto f = checkHeader(header)) return rejected<OdometrySample>(*f, std::move(header));
  Check check = finite("speed_mps", s.speed_mps);
  if (!check) check = finite("yaw_rate_rps", s.yaw_rate_rps);
  if (!check) check = positive("speed_variance", s.speed_variance);
  if (!check) check = positive("yaw_rate_variance", s.yaw_rate_variance);
  if (!check && s.has_body_velocity) check = finiteArray("body_velocity", s.body_velocity);
  if (check) return rejected<OdometrySample>(*check, std::move(header));

  OdometrySample odometry;
  odometry.time = s.time_ns;
  odometry.speed = s.speed_mps;
  odometry.yaw_rate = s.yaw_rate_rps;
  odometry.speed_variance = s.speed_variance;
  odometry.yaw_rate_variance = s.yaw_rate_variance;
  if (s.has_body_velocity) odometry.body_velocity = get3(s.body_velocity);
  return Decoded<OdometrySample>::accept(std::move(odometry), std::move(header));
}

}  // namespace canyon

#include "clients/adapters/ubx_nav_pvt.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "clients/adapters/ubx_payload.h"
#include "solver/geodesy.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

OrRefusal<NavPvt> parseNavPvt(const std::vector<std::uint8_t>& payload) {
  if (payload.size() != 92)
    return Refusal{RefusalCode::InvalidValue, fmt::format("NAV-PVT payload has {} bytes, expected 92", payload.size())};
  const UbxPayloadReader r(payload);
  NavPvt p;
  p.itow_ms = r.u4(0);
  p.utc.year = r.u2(4);
  p.utc.month = r.u1(6);
  p.utc.day = r.u1(7);
  p.utc.hour = r.u1(8);
  p.utc.minute = r.u1(9);
  p.utc.second = r.u1(10) + r.i4(16) * 1e-9;  // nano may be negative: the second is then rounded up
  const std::uint8_t valid = r.u1(11);
  p.valid_date = valid & 0x01;
  p.valid_time = valid & 0x02;
  p.fully_resolved = valid & 0x04;
  p.fix_type = r.u1(20);
  const std::uint8_t flags = r.u1(21);
  p.gnss_fix_ok = flags & 0x01;
  p.differential = flags & 0x02;
  p.carrier = static_cast<CarrierSolution>(std::min((flags >> 6) & 0x03, 2));
  p.num_satellites = r.u1(23);
  p.longitude = r.i4(24) * 1e-7 * kDeg;
  p.latitude = r.i4(28) * 1e-7 * kDeg;
  p.height = r.i4(32) * 1e-3;
  p.horizontal_accuracy = r.u4(40) * 1e-3;
  p.vertical_accuracy = r.u4(44) * 1e-3;
  p.velocity_ned = Vec3(r.i4(48), r.i4(52), r.i4(56)) * 1e-3;
  p.pdop = r.u2(76) * 0.01;
  if (p.itow_ms >= 604800000u)
    return Refusal{RefusalCode::InvalidValue, fmt::format("NAV-PVT iTOW {} ms is not below one week", p.itow_ms)};
  return p;
}

OrRefusal<NavDop> parseNavDop(const std::vector<std::uint8_t>& payload) {
  if (payload.size() != 18)
    return Refusal{RefusalCode::InvalidValue, fmt::format("NAV-DOP payload has {} bytes, expected 18", payload.size())};
  const UbxPayloadReader r(payload);
  NavDop d;
  d.itow_ms = r.u4(0);
  d.gdop = r.u2(4) * 0.01;
  d.pdop = r.u2(6) * 0.01;
  d.tdop = r.u2(8) * 0.01;
  d.vdop = r.u2(10) * 0.01;
  d.hdop = r.u2(12) * 0.01;
  d.ndop = r.u2(14) * 0.01;
  d.edop = r.u2(16) * 0.01;
  return d;
}

OrRefusal<PositionFix> navPvtToFix(const NavPvt& pvt, GpsNanos reference, std::optional<double> hdop,
                                   const NavPvtFixOptions& options) {
  auto fail = [](std::string reason) -> OrRefusal<PositionFix> {
    return Refusal{RefusalCode::RejectedByModel, std::move(reason)};
  };
  if (!pvt.gnss_fix_ok) return fail("NAV-PVT gnssFixOK is not set (no valid fix)");
  const bool accepted = pvt.fix_type == 3 || pvt.fix_type == 4 || (options.accept_2d && pvt.fix_type == 2);
  if (!accepted) return fail(fmt::format("NAV-PVT fix type {} is not a 3D fix", pvt.fix_type));
  if (std::abs(pvt.latitude) > M_PI / 2 || std::abs(pvt.longitude) > M_PI || std::abs(pvt.height) > 1e5) {
    return fail(fmt::format("NAV-PVT position (lat {} deg, lon {} deg, height {} m) is out of range",
                            pvt.latitude / kDeg, pvt.longitude / kDeg, pvt.height));
  }
  if (!(pvt.horizontal_accuracy > 0) || !(pvt.vertical_accuracy > 0)) {
    return fail("NAV-PVT hAcc or vAcc is zero (no accuracy estimate)");
  }
  PositionFix f;
  f.time = nearestGpsTimeWithTow(reference, pvt.itow_ms * 1e-3);
  f.position = geodeticToEcef(Geodetic{pvt.latitude, pvt.longitude, pvt.height});
  const Mat3 r = enuToEcefRotation(pvt.latitude, pvt.longitude);
  const Vec3 variances(pvt.horizontal_accuracy * pvt.horizontal_accuracy,
                       pvt.horizontal_accuracy * pvt.horizontal_accuracy,
                       pvt.vertical_accuracy * pvt.vertical_accuracy);
  Mat3 c = r * variances.asDiagonal() * r.transpose();
  f.covariance = 0.5 * (c + c.transpose());
  f.hdop = hdop && *hdop > 0 ? *hdop : pvt.pdop;
  f.num_satellites = pvt.num_satellites;
  return f;
}

}  // namespace canyon

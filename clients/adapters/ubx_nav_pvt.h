#pragma once
// UBX-NAV-PVT (class 0x01, id 0x07, 92 bytes): the receiver's own navigation solution, used as
// the position fix for loosely coupled integration, and UBX-NAV-DOP (0x01 0x04, 18 bytes) for
// its horizontal DOP.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/measurements.h"
#include "solver/or_refusal.h"

namespace canyon {

constexpr std::uint8_t kUbxClassNav = 0x01;
constexpr std::uint8_t kUbxIdNavPvt = 0x07;
constexpr std::uint8_t kUbxIdNavDop = 0x04;

enum class CarrierSolution { None = 0, Float = 1, Fixed = 2 };

struct NavPvt {
  std::uint32_t itow_ms = 0;        // GPS time of week of the navigation epoch
  CalendarTime utc;                 // UTC date and time, second includes nano
  bool valid_date = false, valid_time = false, fully_resolved = false;
  int fix_type = 0;                 // 0 none, 1 dead reckoning, 2 2D, 3 3D, 4 GNSS + DR, 5 time only
  bool gnss_fix_ok = false;
  bool differential = false;
  CarrierSolution carrier = CarrierSolution::None;
  int num_satellites = 0;
  double longitude = 0, latitude = 0;  // rad
  double height = 0;                   // m above the ellipsoid
  double horizontal_accuracy = 0;      // m (hAcc)
  double vertical_accuracy = 0;        // m (vAcc)
  Vec3 velocity_ned = Vec3::Zero();    // m/s
  double pdop = 0;
};

OrRefusal<NavPvt> parseNavPvt(const std::vector<std::uint8_t>& payload);

struct NavDop {
  std::uint32_t itow_ms = 0;
  double gdop = 0, pdop = 0, tdop = 0, vdop = 0, hdop = 0, ndop = 0, edop = 0;
};
OrRefusal<NavDop> parseNavDop(const std::vector<std::uint8_t>& payload);

struct NavPvtFixOptions {
  // Fix types accepted: 3D and GNSS + dead reckoning always; 2D fixes (height held) on request.
  bool accept_2d = false;
};

// The solution as canyon's position fix, or refused when the receiver flags it as not
// usable (gnssFixOK clear, fix type not accepted), it has no accuracy estimate or its position is
// out of range. Time: the week of `reference` (the receiver's epoch time) and iTOW. Covariance:
// east and north standard deviations hAcc, up vAcc (the convention of the common u-blox drivers;
// u-blox does not define hAcc's statistic), rotated into ECEF. HDOP: `hdop` when a NAV-DOP of the
// same epoch gave one, else NAV-PVT's pDOP (an upper bound of HDOP, NAV-PVT carries no HDOP).
OrRefusal<PositionFix> navPvtToFix(const NavPvt& pvt, GpsNanos reference, std::optional<double> hdop,
                                   const NavPvtFixOptions& options = {});

}  // namespace canyon

#pragma once
// Broadcast navigation data as decoded from the satellites' messages: the Keplerian ephemeris
// and clock polynomial shared by GPS LNAV, Galileo I/NAV and BeiDou D1 (IS-GPS-200 table 20-III
// and its Galileo and BeiDou counterparts), and the Klobuchar ionosphere coefficients. Angles are
// stored in radians (the messages carry semicircles), times as GPS time.
#include <array>
#include <optional>
#include <string>

#include "solver/measurements.h"

namespace canyon {

struct BroadcastEphemeris {
  GnssSystem system = GnssSystem::GPS;
  int prn = 0;
  GpsNanos toe = 0;      // reference time of the ephemeris, GPS time
  GpsNanos toc = 0;      // reference time of the clock polynomial, GPS time
  double toe_sow = 0;    // toe as broadcast: seconds of week in the system's own time (GPS, GST, BDT)
  double sqrt_a = 0;     // m^0.5
  double e = 0;
  double i0 = 0, omega0 = 0, omega = 0, m0 = 0;  // rad
  double delta_n = 0, omega_dot = 0, idot = 0;   // rad/s
  double cuc = 0, cus = 0, cic = 0, cis = 0;     // rad
  double crc = 0, crs = 0;                       // m
  double af0 = 0, af1 = 0, af2 = 0;              // s, s/s, s/s^2
  // Group delays, s: GPS TGD (L1 C/A and L1 P), Galileo BGD(E1,E5b), BeiDou TGD1 (B1I) ...
  double group_delay_1 = 0;
  // ... and Galileo BGD(E1,E5a), BeiDou TGD2 (B2I); GPS: unused.
  double group_delay_2 = 0;
  int iode = 0;          // issue of data: GPS IODE, Galileo IODnav, BeiDou AODE
  int iodc = -1;         // GPS IODC, BeiDou AODC; -1 when the system has none
  int health = 0;        // 0: healthy (GPS 6-bit health, Galileo E1-B HS/DVS, BeiDou SatH1)
  int accuracy_index = -1;  // GPS URA index, Galileo SISA, BeiDou URAI; -1 unknown
};

// alpha in s, s/semicircle, s/semicircle^2, s/semicircle^3; beta in s, s/semicircle, ...
struct KlobucharCoefficients {
  std::array<double, 4> alpha{};
  std::array<double, 4> beta{};
};

// What one navigation message (subframe, page) contributed.
struct NavMessageResult {
  std::optional<std::string> rejected;                // why the message was not accepted
  std::optional<BroadcastEphemeris> ephemeris;        // a complete ephemeris not seen before
  std::optional<KlobucharCoefficients> klobuchar;     // ionosphere coefficients it carried
};

// "G10 toe 2025-08-28 18:00:00 IODE 23" for messages.
std::string describeEphemeris(const BroadcastEphemeris& e);

}  // namespace canyon

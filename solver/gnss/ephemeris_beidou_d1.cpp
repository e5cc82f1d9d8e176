#include "solver/gnss/ephemeris_beidou_d1.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/gnss/ephemeris_orbit.h"
#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr std::uint32_t kPreamble = 0x712;  // 11100010010
constexpr double kSemicircle = M_PI;

double scaled(std::int64_t v, int p) { return std::ldexp(static_cast<double>(v), p); }
double scaledU(std::uint64_t v, int p) { return std::ldexp(static_cast<double>(v), p); }

bool sameEphemeris(const BroadcastEphemeris& a, const BroadcastEphemeris& b) {
  return a.iode == b.iode && a.iodc == b.iodc && a.toe == b.toe && a.toc == b.toc;
}

}  // namespace

std::uint32_t beidouBchParity(std::uint32_t data11) {
  // Remainder of data(x) x^4 modulo x^4 + x + 1 (0b10011).
  std::uint32_t r = (data11 & 0x7FFu) << 4;
  for (int bit = 14; bit >= 4; --bit) {
    if ((r >> bit) & 1u) r ^= 0b10011u << (bit - 4);
  }
  return r & 0xFu;
}

std::optional<std::string> beidouD1Problem(const std::array<std::uint32_t, 10>& words) {
  if (((words[0] >> 19) & 0x7FF) != kPreamble) {
    return fmt::format("preamble 0x{:03x} is not the D1 0x712", (words[0] >> 19) & 0x7FF);
  }
  for (int i = 0; i < 10; ++i) {
    const std::uint32_t w = words[i] & 0x3FFFFFFFu;  // bits 31..30 are not part of the word
    if (i == 0) {
      if (beidouBchParity((w >> 4) & 0x7FF) != (w & 0xF)) return "word 1 fails its BCH parity check";
    } else if (beidouBchParity((w >> 19) & 0x7FF) != ((w >> 4) & 0xF) ||
               beidouBchParity((w >> 8) & 0x7FF) != (w & 0xF)) {
      return fmt::format("word {} fails its BCH parity check", i + 1);
    }
  }
  return std::nullopt;
}

NavMessageResult BeidouD1Decoder::add(int prn, const std::array<std::uint32_t, 10>& words, GpsNanos reference) {
  NavMessageResult result;
  if (isBeidouGeostationary(GnssSystem::BeiDou, prn)) {
    result.rejected = "geostationary satellites broadcast D2 messages, which are not decoded";
    return result;
  }
  if (const auto problem = beidouD1Problem(words)) {
    result.rejected = *problem;
    return result;
  }
  Subframe sf;
  sf.bits.append(words[0] >> 4, 26);
  for (int i = 1; i < 10; ++i) sf.bits.append(words[i] >> 8, 22);
  const int id = static_cast<int>(sf.bits.u(15, 3));
  sf.sow = static_cast<std::uint32_t>(sf.bits.u2(18, 8, 26, 12));
  if (id < 1 || id > 5) {
    result.rejected = fmt::format("subframe ID {} is not 1..5", id);
    return result;
  }
  if (sf.sow >= 604800) {
    result.rejected = fmt::format("seconds of week {} is not below 604800", sf.sow);
    return result;
  }
  if (id == 1) {
    KlobucharCoefficients k;
    const NavBits& b = sf.bits;
    k.alpha = {scaled(b.s(98, 8), -30), scaled(b.s(106, 8), -27), scaled(b.s(114, 8), -24), scaled(b.s(122, 8), -24)};
    k.beta = {scaled(b.s(130, 8), 11), scaled(b.s(138, 8), 14), scaled(b.s(146, 8), 16), scaled(b.s(154, 8), 16)};
    result.klobuchar = k;
  }
  if (id > 3) return result;

  Satellite& sat = satellites_[prn];
  sat.subframe[id - 1] = sf;
  if (!sat.subframe[0] || !sat.subframe[1] || !sat.subframe[2]) return result;
  const Subframe& f1 = *sat.subframe[0];
  const Subframe& f2 = *sat.subframe[1];
  const Subframe& f3 = *sat.subframe[2];
  // One frame: the three subframes follow each other 6 s apart (toe is split between 2 and 3).
  if (f2.sow != f1.sow + 6 || f3.sow != f1.sow + 12) return result;
  const NavBits& s1 = f1.bits;
  const NavBits& s2 = f2.bits;
  const NavBits& s3 = f3.bits;

  BroadcastEphemeris e;
  e.system = GnssSystem::BeiDou;
  e.prn = prn;
  e.health = static_cast<int>(s1.u(38, 1));
  e.iodc = static_cast<int>(s1.u(39, 5));
  e.accuracy_index = static_cast<int>(s1.u(44, 4));
  const double toc_sow = static_cast<double>(s1.u(61, 17)) * 8.0;
  e.group_delay_1 = static_cast<double>(s1.s(78, 10)) * 0.1e-9;
  e.group_delay_2 = static_cast<double>(s1.s(88, 10)) * 0.1e-9;
  e.af2 = scaled(s1.s(162, 11), -66);
  e.af0 = scaled(s1.s(173, 24), -33);
  e.af1 = scaled(s1.s(197, 22), -50);
  e.iode = static_cast<int>(s1.u(219, 5));

  e.delta_n = scaled(s2.s(38, 16), -43) * kSemicircle;
  e.cuc = scaled(s2.s(54, 18), -31);
  e.m0 = scaled(s2.s(72, 32), -31) * kSemicircle;
  e.e = scaledU(s2.u(104, 32), -33);
  e.cus = scaled(s2.s(136, 18), -31);
  e.crc = scaled(s2.s(154, 18), -6);
  e.crs = scaled(s2.s(172, 18), -6);
  e.sqrt_a = scaledU(s2.u(190, 32), -19);
  e.toe_sow = static_cast<double>((s2.u(222, 2) << 15) | s3.u(38, 15)) * 8.0;  // 2 MSBs in subframe 2

  e.i0 = scaled(s3.s(53, 32), -31) * kSemicircle;
  e.cic = scaled(s3.s(85, 18), -31);
  e.omega_dot = scaled(s3.s(103, 24), -43) * kSemicircle;
  e.cis = scaled(s3.s(127, 18), -31);
  e.idot = scaled(s3.s(145, 14), -43) * kSemicircle;
  e.omega0 = scaled(s3.s(159, 32), -31) * kSemicircle;
  e.omega = scaled(s3.s(191, 32), -31) * kSemicircle;

  e.toe = nearestGpsTimeWithBeidouSow(reference, e.toe_sow);
  e.toc = nearestGpsTimeWithBeidouSow(reference, toc_sow);
  if (sat.last && sameEphemeris(*sat.last, e)) return result;
  sat.last = e;
  result.ephemeris = e;
  return result;
}

}  // namespace canyon

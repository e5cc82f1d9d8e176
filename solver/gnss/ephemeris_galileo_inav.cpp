#include "solver/gnss/ephemeris_galileo_inav.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr double kSemicircle = M_PI;
constexpr int kOddPage = 128;  // bit position of the odd page in the 8 words

double scaled(std::int64_t v, int p) { return std::ldexp(static_cast<double>(v), p); }
double scaledU(std::uint64_t v, int p) { return std::ldexp(static_cast<double>(v), p); }

bool sameEphemeris(const BroadcastEphemeris& a, const BroadcastEphemeris& b) {
  return a.iode == b.iode && a.toe == b.toe && a.toc == b.toc && a.health == b.health &&
         a.group_delay_1 == b.group_delay_1;
}

}  // namespace

std::uint32_t crc24q(const NavBits& bits, int start, int count) {
  constexpr std::uint32_t kGenerator = 0x1864CFB;
  std::uint32_t crc = 0;
  // Remainder of M(x) x^24 modulo the generator, one message bit at a time, then 24 zero bits.
  for (int i = 0; i < count + 24; ++i) {
    const std::uint32_t bit = i < count ? bits.u(start + i, 1) : 0u;
    crc = (crc << 1) | bit;
    if (crc & 0x1000000u) crc ^= kGenerator;
  }
  return crc & 0xFFFFFFu;
}

NavMessageResult GalileoInavDecoder::add(int prn, const std::array<std::uint32_t, 8>& words, GpsNanos reference) {
  NavMessageResult result;
  NavBits page;
  for (std::uint32_t w : words) page.append(w, 32);
  if (page.u(0, 1) != 0 || page.u(kOddPage, 1) != 1) {
    result.rejected = "page halves are not an even page followed by an odd page";
    return result;
  }
  // CRC over the even page's first 114 bits and the odd page's first 82 bits.
  NavBits protected_bits;
  for (int i = 0; i < 114; ++i) protected_bits.append(page.u(i, 1), 1);
  for (int i = 0; i < 82; ++i) protected_bits.append(page.u(kOddPage + i, 1), 1);
  const std::uint32_t crc = page.u(kOddPage + 82, 24);
  if (crc24q(protected_bits, 0, protected_bits.size()) != crc) {
    result.rejected = "page fails its CRC-24Q";
    return result;
  }
  if (page.u(1, 1) == 1 || page.u(kOddPage + 1, 1) == 1) return result;  // alert page

  NavBits word;
  for (int i = 2; i < 114; ++i) word.append(page.u(i, 1), 1);
  for (int i = 2; i < 18; ++i) word.append(page.u(kOddPage + i, 1), 1);
  const int type = static_cast<int>(word.u(0, 6));
  if (type < 1 || type > 5) return result;

  Satellite& sat = satellites_[prn];
  sat.word[type - 1] = word;
  for (const auto& w : sat.word) {
    if (!w) return result;
  }
  const NavBits& w1 = *sat.word[0];
  const NavBits& w2 = *sat.word[1];
  const NavBits& w3 = *sat.word[2];
  const NavBits& w4 = *sat.word[3];
  const NavBits& w5 = *sat.word[4];
  const std::uint32_t iodnav = w1.u(6, 10);
  if (w2.u(6, 10) != iodnav || w3.u(6, 10) != iodnav || w4.u(6, 10) != iodnav) return result;
  if (static_cast<int>(w4.u(16, 6)) != prn) {
    result.rejected = fmt::format("word 4 names SVID {}, the frame came from E{:02d}", w4.u(16, 6), prn);
    sat.word[3].reset();
    return result;
  }

  BroadcastEphemeris e;
  e.system = GnssSystem::Galileo;
  e.prn = prn;
  e.iode = static_cast<int>(iodnav);
  e.toe_sow = scaledU(w1.u(16, 14), 0) * 60.0;
  e.m0 = scaled(w1.s(30, 32), -31) * kSemicircle;
  e.e = scaledU(w1.u(62, 32), -33);
  e.sqrt_a = scaledU(w1.u(94, 32), -19);
  e.omega0 = scaled(w2.s(16, 32), -31) * kSemicircle;
  e.i0 = scaled(w2.s(48, 32), -31) * kSemicircle;
  e.omega = scaled(w2.s(80, 32), -31) * kSemicircle;
  e.idot = scaled(w2.s(112, 14), -43) * kSemicircle;
  e.omega_dot = scaled(w3.s(16, 24), -43) * kSemicircle;
  e.delta_n = scaled(w3.s(40, 16), -43) * kSemicircle;
  e.cuc = scaled(w3.s(56, 16), -29);
  e.cus = scaled(w3.s(72, 16), -29);
  e.crc = scaled(w3.s(88, 16), -5);
  e.crs = scaled(w3.s(104, 16), -5);
  e.accuracy_index = static_cast<int>(w3.u(120, 8));
  e.cic = scaled(w4.s(22, 16), -29);
  e.cis = scaled(w4.s(38, 16), -29);
  const double toc_sow = static_cast<double>(w4.u(54, 14)) * 60.0;
  e.af0 = scaled(w4.s(68, 31), -34);
  e.af1 = scaled(w4.s(99, 21), -46);
  e.af2 = scaled(w4.s(120, 6), -59);
  e.group_delay_2 = scaled(w5.s(47, 10), -32);  // BGD(E1,E5a)
  e.group_delay_1 = scaled(w5.s(57, 10), -32);  // BGD(E1,E5b)
  // E1-B signal health (2 bits) and data validity (1 bit): nonzero means do not use.
  e.health = static_cast<int>((w5.u(69, 2) << 1) | w5.u(72, 1));

  // GST time of week equals GPS time of week (the GGTO of a few ns is neglected).
  e.toe = nearestGpsTimeWithTow(reference, e.toe_sow);
  e.toc = nearestGpsTimeWithTow(reference, toc_sow);
  if (sat.last && sameEphemeris(*sat.last, e)) return result;
  sat.last = e;
  result.ephemeris = e;
  return result;
}

}  // namespace canyon

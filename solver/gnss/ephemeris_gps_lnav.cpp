#include "solver/gnss/ephemeris_gps_lnav.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr std::uint32_t kPreamble = 0x8B;
constexpr double kSemicircle = M_PI;

// Data bit n (1..24) of a word sits at bit 30 - n of the right-aligned 30-bit word.
std::uint32_t dataBit(std::uint32_t word, int n) { return (word >> (30 - n)) & 1u; }

// The six parity bits D25..D30 (IS-GPS-200 table 20-XIV) from the data bits d1..d24 and the
// previous word's D29*, D30*.
std::uint32_t lnavParity(std::uint32_t word, std::uint32_t d29_star, std::uint32_t d30_star) {
  static constexpr std::array<std::array<int, 16>, 6> kTerms = {{
      {1, 2, 3, 5, 6, 10, 11, 12, 13, 14, 17, 18, 20, 23},
      {2, 3, 4, 6, 7, 11, 12, 13, 14, 15, 18, 19, 21, 24},
      {1, 3, 4, 5, 7, 8, 12, 13, 14, 15, 16, 19, 20, 22},
      {2, 4, 5, 6, 8, 9, 13, 14, 15, 16, 17, 20, 21, 23},
      {1, 3, 5, 6, 7, 9, 10, 14, 15, 16, 17, 18, 21, 22, 24},
      {3, 5, 6, 8, 9, 10, 11, 13, 15, 19, 22, 23, 24},
  }};
  // D25, D27 and D30 start from D29*; D26, D28 and D29 from D30*.
  static constexpr std::array<bool, 6> kFromD29 = {true, false, true, false, false, true};
  std::uint32_t parity = 0;
  for (int k = 0; k < 6; ++k) {
    std::uint32_t bit = kFromD29[k] ? d29_star : d30_star;
    for (int n : kTerms[k]) {
      if (n == 0) break;
      bit ^= dataBit(word, n);
    }
    parity = (parity << 1) | bit;
  }
  return parity;
}

double scaled(std::int64_t v, int power_of_two) { return std::ldexp(static_cast<double>(v), power_of_two); }
double scaledU(std::uint64_t v, int power_of_two) { return std::ldexp(static_cast<double>(v), power_of_two); }

// Bit position (0-based) in the 240-bit data string of data bit `bit` (1..24) of word `word` (1..10).
constexpr int at(int word, int bit) { return (word - 1) * 24 + (bit - 1); }

bool sameEphemeris(const BroadcastEphemeris& a, const BroadcastEphemeris& b) {
  return a.iode == b.iode && a.iodc == b.iodc && a.toe == b.toe && a.toc == b.toc;
}

}  // namespace

std::optional<std::string> gpsLnavProblem(const std::array<std::uint32_t, 10>& words) {
  if (((words[0] >> 22) & 0xFF) != kPreamble) {
    return fmt::format("preamble 0x{:02x} is not the LNAV 0x8b", (words[0] >> 22) & 0xFF);
  }
  std::uint32_t d29 = 0, d30 = 0;  // the bits before word 1 are 0 (end of the previous subframe's word 10)
  for (int i = 0; i < 10; ++i) {
    const std::uint32_t w = words[i] & 0x3FFFFFFFu;  // bits 31..30 are not part of the word
    std::uint32_t expected = lnavParity(w, d29, d30);
    if (d30) expected ^= 0x3F;
    if ((w & 0x3F) != expected) return fmt::format("word {} fails its parity check", i + 1);
    d29 = (w >> 1) & 1u;
    d30 = w & 1u;
  }
  return std::nullopt;
}

NavMessageResult GpsLnavDecoder::add(int prn, const std::array<std::uint32_t, 10>& words, GpsNanos reference) {
  NavMessageResult result;
  if (const auto problem = gpsLnavProblem(words)) {
    result.rejected = *problem;
    return result;
  }
  NavBits bits;
  for (std::uint32_t w : words) bits.append(w >> 6, 24);
  const int subframe_id = static_cast<int>(bits.u(at(2, 20), 3));
  if (subframe_id < 1 || subframe_id > 5) {
    result.rejected = fmt::format("subframe ID {} is not 1..5", subframe_id);
    return result;
  }

  if (subframe_id == 4) {
    // Page 18 (SV ID 56): ionosphere and UTC parameters (IS-GPS-200 20.3.3.5.1.7).
    if (bits.u(at(3, 3), 6) == 56) {
      KlobucharCoefficients k;
      k.alpha = {scaled(bits.s(at(3, 9), 8), -30), scaled(bits.s(at(3, 17), 8), -27),
                 scaled(bits.s(at(4, 1), 8), -24), scaled(bits.s(at(4, 9), 8), -24)};
      k.beta = {scaled(bits.s(at(4, 17), 8), 11), scaled(bits.s(at(5, 1), 8), 14),
                scaled(bits.s(at(5, 9), 8), 16), scaled(bits.s(at(5, 17), 8), 16)};
      result.klobuchar = k;
    }
    return result;
  }
  if (subframe_id == 5) return result;

  Satellite& sat = satellites_[prn];
  sat.subframe[subframe_id - 1] = bits;
  if (!sat.subframe[0] || !sat.subframe[1] || !sat.subframe[2]) return result;
  const NavBits& s1 = *sat.subframe[0];
  const NavBits& s2 = *sat.subframe[1];
  const NavBits& s3 = *sat.subframe[2];

  const int iodc = static_cast<int>(s1.u2(at(3, 23), 2, at(8, 1), 8));
  const int iode2 = static_cast<int>(s2.u(at(3, 1), 8));
  const int iode3 = static_cast<int>(s3.u(at(10, 1), 8));
  if (iode2 != iode3 || iode2 != (iodc & 0xFF)) return result;  // a cutover in progress: wait for a consistent set

  BroadcastEphemeris e;
  e.system = GnssSystem::GPS;
  e.prn = prn;
  e.iode = iode2;
  e.iodc = iodc;
  e.accuracy_index = static_cast<int>(s1.u(at(3, 13), 4));
  e.health = static_cast<int>(s1.u(at(3, 17), 6));
  e.group_delay_1 = scaled(s1.s(at(7, 17), 8), -31);
  const double toc_tow = scaledU(s1.u(at(8, 9), 16), 4);
  e.af2 = scaled(s1.s(at(9, 1), 8), -55);
  e.af1 = scaled(s1.s(at(9, 9), 16), -43);
  e.af0 = scaled(s1.s(at(10, 1), 22), -31);

  e.crs = scaled(s2.s(at(3, 9), 16), -5);
  e.delta_n = scaled(s2.s(at(4, 1), 16), -43) * kSemicircle;
  e.m0 = scaled(s2.s2(at(4, 17), 8, at(5, 1), 24), -31) * kSemicircle;
  e.cuc = scaled(s2.s(at(6, 1), 16), -29);
  e.e = scaledU(s2.u2(at(6, 17), 8, at(7, 1), 24), -33);
  e.cus = scaled(s2.s(at(8, 1), 16), -29);
  e.sqrt_a = scaledU(s2.u2(at(8, 17), 8, at(9, 1), 24), -19);
  e.toe_sow = scaledU(s2.u(at(10, 1), 16), 4);

  e.cic = scaled(s3.s(at(3, 1), 16), -29);
  e.omega0 = scaled(s3.s2(at(3, 17), 8, at(4, 1), 24), -31) * kSemicircle;
  e.cis = scaled(s3.s(at(5, 1), 16), -29);
  e.i0 = scaled(s3.s2(at(5, 17), 8, at(6, 1), 24), -31) * kSemicircle;
  e.crc = scaled(s3.s(at(7, 1), 16), -5);
  e.omega = scaled(s3.s2(at(7, 17), 8, at(8, 1), 24), -31) * kSemicircle;
  e.omega_dot = scaled(s3.s(at(9, 1), 24), -43) * kSemicircle;
  e.idot = scaled(s3.s(at(10, 9), 14), -43) * kSemicircle;

  e.toe = nearestGpsTimeWithTow(reference, e.toe_sow);
  e.toc = nearestGpsTimeWithTow(reference, toc_tow);
  if (sat.last && sameEphemeris(*sat.last, e)) return result;
  sat.last = e;
  result.ephemeris = e;
  return result;
}

}  // namespace canyon

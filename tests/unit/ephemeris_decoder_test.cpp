// Broadcast navigation message decoding: GPS LNAV fields round-trip through subframes built to
// IS-GPS-200 (scale factors, split fields, parity), every single-bit error is caught by the
// parity, CRC-24Q or BCH code, and the ephemerides decoded from the walk_0827 recording are
// those of real GPS, Galileo and BeiDou orbits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "clients/adapters/ubx_frame.h"
#include "clients/adapters/ubx_sfrbx.h"
#include "solver/gnss/ephemeris_beidou_d1.h"
#include "solver/gnss/ephemeris_galileo_inav.h"
#include "solver/gnss/ephemeris_gps_lnav.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "shared_data.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

// ---- an LNAV subframe builder (the encoder side of IS-GPS-200 20.3.5) ---------------------------

class LnavSubframe {
 public:
  explicit LnavSubframe(int id) {
    set(1, 1, 8, 0x8B);  // preamble
    set(2, 20, 3, id);   // subframe ID in the HOW
    set(2, 1, 17, 68107);  // TOW count (any)
  }
  // Writes the low `count` bits of value at data bit `bit` (1..24) of word `word` (1..10),
  // continuing into the next words for fields that are split.
  void set(int word, int bit, int count, std::int64_t value) {
    const int start = (word - 1) * 24 + (bit - 1);
    for (int i = 0; i < count; ++i) data_[start + i] = (value >> (count - 1 - i)) & 1;
  }
  // The 10 words as u-blox delivers them: data bits as they are, parity bits inverted after a
  // word whose D30 is 1.
  std::array<std::uint32_t, 10> words() const {
    std::array<std::uint32_t, 10> out{};
    std::uint32_t d29 = 0, d30 = 0;
    for (int w = 0; w < 10; ++w) {
      std::uint32_t data = 0;
      for (int i = 0; i < 24; ++i) data = (data << 1) | data_[w * 24 + i];
      std::uint32_t parity = 0;
      for (int k = 0; k < 6; ++k) parity = (parity << 1) | parityBit(data, k, d29, d30);
      if (d30) parity ^= 0x3F;
      out[w] = (data << 6) | parity;
      d29 = (out[w] >> 1) & 1;
      d30 = out[w] & 1;
    }
    return out;
  }

 private:
  // IS-GPS-200 table 20-XIV.
  static std::uint32_t parityBit(std::uint32_t data, int k, std::uint32_t d29, std::uint32_t d30) {
    static const std::vector<std::vector<int>> kTerms = {
        {1, 2, 3, 5, 6, 10, 11, 12, 13, 14, 17, 18, 20, 23}, {2, 3, 4, 6, 7, 11, 12, 13, 14, 15, 18, 19, 21, 24},
        {1, 3, 4, 5, 7, 8, 12, 13, 14, 15, 16, 19, 20, 22},  {2, 4, 5, 6, 8, 9, 13, 14, 15, 16, 17, 20, 21, 23},
        {1, 3, 5, 6, 7, 9, 10, 14, 15, 16, 17, 18, 21, 22, 24}, {3, 5, 6, 8, 9, 10, 11, 13, 15, 19, 22, 23, 24}};
    std::uint32_t bit = (k == 0 || k == 2 || k == 5) ? d29 : d30;
    for (int n : kTerms[k]) bit ^= (data >> (24 - n)) & 1;
    return bit;
  }
  std::array<int, 240> data_{};
};

// Integer field values (what the satellite transmits) of one ephemeris.
struct LnavFields {
  int week10 = 333, ura = 2, health = 0, iodc = 0x15A, iode = 0x5A;
  int tgd = -11, toc = 25650, af2 = 0, af1 = -1234, af0 = -987654;
  int crs = 1300, delta_n = 12345, cuc = 1617, cus = 11520, toe = 25650;
  std::int64_t m0 = -1234567890, e = 42949673, sqrt_a = 2702083584LL;  // e = 0.005, sqrt_a = 5153.8 m^0.5
  int cic = -40, cis = 52, crc = 7000, omega_dot = -2500, idot = -300;
  std::int64_t omega0 = 987654321, i0 = 660000000, omega = -555555555;
};

std::array<std::array<std::uint32_t, 10>, 3> buildLnav(const LnavFields& f) {
  LnavSubframe s1(1), s2(2), s3(3);
  s1.set(3, 1, 10, f.week10);
  s1.set(3, 13, 4, f.ura);
  s1.set(3, 17, 6, f.health);
  s1.set(3, 23, 2, f.iodc >> 8);
  s1.set(7, 17, 8, f.tgd);
  s1.set(8, 1, 8, f.iodc & 0xFF);
  s1.set(8, 9, 16, f.toc);
  s1.set(9, 1, 8, f.af2);
  s1.set(9, 9, 16, f.af1);
  s1.set(10, 1, 22, f.af0);
  s2.set(3, 1, 8, f.iode);
  s2.set(3, 9, 16, f.crs);
  s2.set(4, 1, 16, f.delta_n);
  s2.set(4, 17, 32, f.m0);
  s2.set(6, 1, 16, f.cuc);
  s2.set(6, 17, 32, f.e);
  s2.set(8, 1, 16, f.cus);
  s2.set(8, 17, 32, f.sqrt_a);
  s2.set(10, 1, 16, f.toe);
  s3.set(3, 1, 16, f.cic);
  s3.set(3, 17, 32, f.omega0);
  s3.set(5, 1, 16, f.cis);
  s3.set(5, 17, 32, f.i0);
  s3.set(7, 1, 16, f.crc);
  s3.set(7, 17, 32, f.omega);
  s3.set(9, 1, 24, f.omega_dot);
  s3.set(10, 1, 8, f.iode);
  s3.set(10, 9, 14, f.idot);
  return {s1.words(), s2.words(), s3.words()};
}

const GpsNanos kReference = gpsTimeFromWeekTow(2381, 408640.0);

TEST(EphemerisDecoderTest, GpsLnavFieldsRoundTripWithTheirScaleFactors) {
  const LnavFields f;
  const auto sf = buildLnav(f);
  GpsLnavDecoder decoder;
  EXPECT_FALSE(decoder.add(10, sf[0], kReference).ephemeris);
  EXPECT_FALSE(decoder.add(10, sf[1], kReference).ephemeris);
  const NavMessageResult r = decoder.add(10, sf[2], kReference);
  ASSERT_FALSE(r.rejected) << *r.rejected;
  ASSERT_TRUE(r.ephemeris);
  const BroadcastEphemeris& e = *r.ephemeris;
  const double pi = M_PI;
  EXPECT_EQ(e.system, GnssSystem::GPS);
  EXPECT_EQ(e.prn, 10);
  EXPECT_EQ(e.iode, f.iode);
  EXPECT_EQ(e.iodc, f.iodc);
  EXPECT_EQ(e.accuracy_index, f.ura);
  EXPECT_EQ(e.health, f.health);
  EXPECT_DOUBLE_EQ(e.group_delay_1, std::ldexp(f.tgd, -31));
  EXPECT_DOUBLE_EQ(e.af0, std::ldexp(f.af0, -31));
  EXPECT_DOUBLE_EQ(e.af1, std::ldexp(f.af1, -43));
  EXPECT_DOUBLE_EQ(e.af2, 0.0);
  EXPECT_DOUBLE_EQ(e.crs, std::ldexp(f.crs, -5));
  EXPECT_DOUBLE_EQ(e.delta_n, std::ldexp(f.delta_n, -43) * pi);
  EXPECT_DOUBLE_EQ(e.m0, std::ldexp(static_cast<double>(f.m0), -31) * pi);
  EXPECT_DOUBLE_EQ(e.cuc, std::ldexp(f.cuc, -29));
  EXPECT_DOUBLE_EQ(e.e, std::ldexp(static_cast<double>(f.e), -33));
  EXPECT_DOUBLE_EQ(e.cus, std::ldexp(f.cus, -29));
  EXPECT_DOUBLE_EQ(e.sqrt_a, std::ldexp(static_cast<double>(f.sqrt_a), -19));
  EXPECT_DOUBLE_EQ(e.toe_sow, f.toe * 16.0);
  EXPECT_DOUBLE_EQ(e.cic, std::ldexp(f.cic, -29));
  EXPECT_DOUBLE_EQ(e.omega0, std::ldexp(static_cast<double>(f.omega0), -31) * pi);
  EXPECT_DOUBLE_EQ(e.cis, std::ldexp(f.cis, -29));
  EXPECT_DOUBLE_EQ(e.i0, std::ldexp(static_cast<double>(f.i0), -31) * pi);
  EXPECT_DOUBLE_EQ(e.crc, std::ldexp(f.crc, -5));
  EXPECT_DOUBLE_EQ(e.omega, std::ldexp(static_cast<double>(f.omega), -31) * pi);
  EXPECT_DOUBLE_EQ(e.omega_dot, std::ldexp(f.omega_dot, -43) * pi);
  EXPECT_DOUBLE_EQ(e.idot, std::ldexp(f.idot, -43) * pi);
  // toe = 410400 s of week 2381, resolved against the reference in the same week.
  EXPECT_EQ(e.toe, gpsTimeFromWeekTow(2381, 410400.0));
  EXPECT_EQ(e.toc, e.toe);
  // Decoding the same three subframes again gives nothing new.
  EXPECT_FALSE(decoder.add(10, sf[0], kReference).ephemeris);
}

TEST(EphemerisDecoderTest, GpsTimesOfWeekResolveToTheWeekNearestTheReceiverTime) {
  LnavFields f;
  f.toe = f.toc = 0;  // toe at the very start of a week
  const auto sf = buildLnav(f);
  GpsLnavDecoder decoder;
  const GpsNanos late_in_week = gpsTimeFromWeekTow(2381, 603000.0);
  decoder.add(10, sf[0], late_in_week);
  decoder.add(10, sf[1], late_in_week);
  const auto r = decoder.add(10, sf[2], late_in_week);
  ASSERT_TRUE(r.ephemeris);
  EXPECT_EQ(r.ephemeris->toe, gpsTimeFromWeekTow(2382, 0.0));  // 1800 s ahead, in the next week
}

TEST(EphemerisDecoderTest, GpsSubframesWithDifferentIssuesOfDataAreNotCombined) {
  LnavFields old_set, new_set;
  new_set.iode = 0x5B;
  new_set.iodc = 0x15B;
  new_set.toe = new_set.toc = 25875;
  const auto a = buildLnav(old_set);
  const auto b = buildLnav(new_set);
  GpsLnavDecoder decoder;
  decoder.add(10, a[0], kReference);
  decoder.add(10, a[1], kReference);
  EXPECT_FALSE(decoder.add(10, b[2], kReference).ephemeris);  // a cutover: 1 and 2 old, 3 new
  EXPECT_FALSE(decoder.add(10, b[0], kReference).ephemeris);  // 1 and 3 new, 2 old
  const auto r = decoder.add(10, b[1], kReference);
  ASSERT_TRUE(r.ephemeris);
  EXPECT_EQ(r.ephemeris->iode, 0x5B);
}

TEST(EphemerisDecoderTest, EverySingleBitErrorInAnLnavSubframeFailsItsParity) {
  const auto sf = buildLnav(LnavFields{});
  ASSERT_FALSE(gpsLnavProblem(sf[1]));
  for (int word = 0; word < 10; ++word) {
    for (int bit = 0; bit < 30; ++bit) {
      auto corrupted = sf[1];
      corrupted[word] ^= 1u << bit;
      EXPECT_TRUE(gpsLnavProblem(corrupted)) << "word " << word + 1 << " bit " << bit;
    }
  }
  auto high = sf[1];
  high[4] |= 3u << 30;  // outside the 30-bit word: the receiver's own flags
  EXPECT_FALSE(gpsLnavProblem(high));
  GpsLnavDecoder decoder;
  auto bad = sf[0];
  bad[5] ^= 1u << 12;
  const auto r = decoder.add(10, bad, kReference);
  ASSERT_TRUE(r.rejected);
  EXPECT_NE(r.rejected->find("word 6 fails its parity check"), std::string::npos) << *r.rejected;
}

TEST(EphemerisDecoderTest, GpsPage18GivesTheKlobucharCoefficients) {
  LnavSubframe s4(4);
  s4.set(3, 1, 2, 1);   // data ID
  s4.set(3, 3, 6, 56);  // SV ID 56: page 18
  const int alpha[4] = {12, 1, -7, -1}, beta[4] = {106, 8, -4, -8};
  s4.set(3, 9, 8, alpha[0]);
  s4.set(3, 17, 8, alpha[1]);
  s4.set(4, 1, 8, alpha[2]);
  s4.set(4, 9, 8, alpha[3]);
  s4.set(4, 17, 8, beta[0]);
  s4.set(5, 1, 8, beta[1]);
  s4.set(5, 9, 8, beta[2]);
  s4.set(5, 17, 8, beta[3]);
  GpsLnavDecoder decoder;
  const auto r = decoder.add(3, s4.words(), kReference);
  ASSERT_TRUE(r.klobuchar);
  EXPECT_DOUBLE_EQ(r.klobuchar->alpha[0], std::ldexp(alpha[0], -30));
  EXPECT_DOUBLE_EQ(r.klobuchar->alpha[1], std::ldexp(alpha[1], -27));
  EXPECT_DOUBLE_EQ(r.klobuchar->alpha[2], std::ldexp(alpha[2], -24));
  EXPECT_DOUBLE_EQ(r.klobuchar->alpha[3], std::ldexp(alpha[3], -24));
  EXPECT_DOUBLE_EQ(r.klobuchar->beta[0], std::ldexp(beta[0], 11));
  EXPECT_DOUBLE_EQ(r.klobuchar->beta[1], std::ldexp(beta[1], 14));
  EXPECT_DOUBLE_EQ(r.klobuchar->beta[2], std::ldexp(beta[2], 16));
  EXPECT_DOUBLE_EQ(r.klobuchar->beta[3], std::ldexp(beta[3], 16));
  // Other subframe 4 pages carry none.
  LnavSubframe other(4);
  other.set(3, 3, 6, 57);
  EXPECT_FALSE(decoder.add(3, other.words(), kReference).klobuchar);
}

TEST(EphemerisDecoderTest, BchParityOfBeidouCodewordsMatchesTheGenerator) {
  // x^4 + x + 1: the codeword of a single 1 in the lowest data bit is x^4 mod g = x + 1.
  EXPECT_EQ(beidouBchParity(0b1), 0b0011u);
  EXPECT_EQ(beidouBchParity(0), 0u);
  // Linearity: parity(a ^ b) = parity(a) ^ parity(b).
  for (std::uint32_t a : {0x123u, 0x7FFu, 0x400u}) {
    for (std::uint32_t b : {0x0F0u, 0x001u, 0x555u}) EXPECT_EQ(beidouBchParity(a ^ b), beidouBchParity(a) ^ beidouBchParity(b));
  }
}

TEST(EphemerisDecoderTest, Crc24qOfAKnownMessage) {
  // CRC-24Q of the ASCII bytes "123456789" is 0xCDE703 (the check value of the RTCM/Galileo CRC).
  NavBits bits;
  for (char c : std::string("123456789")) bits.append(static_cast<std::uint8_t>(c), 8);
  EXPECT_EQ(crc24q(bits, 0, bits.size()), 0xCDE703u);
}

// ---- the walk_0827 recording ---------------------------------------------------------------------

fs::path walkUbx() { return test::sharedData() / "rtklibexplorer_gnss_imu" / "walk_0827" / "gnss_1730.ubx"; }

#define SKIP_WITHOUT_WALK() CANYON_NEEDS_DATA(fs::is_regular_file(walkUbx()), "walk_0827 recording", walkUbx())

std::vector<SfrbxMessage> walkSubframes() {
  std::ifstream in(walkUbx(), std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  UbxFrameReader reader;
  reader.feed(bytes.data(), bytes.size());
  reader.finish();
  std::vector<SfrbxMessage> out;
  while (const auto f = reader.next()) {
    if (f->msg_class == 0x02 && f->msg_id == 0x13) {
      if (auto m = parseSfrbx(f->payload)) out.push_back(*m);
    }
  }
  return out;
}

template <std::size_t N>
std::array<std::uint32_t, N> wordsOf(const SfrbxMessage& m) {
  std::array<std::uint32_t, N> a{};
  std::copy(m.words.begin(), m.words.begin() + N, a.begin());
  return a;
}

TEST(EphemerisDecoderTest, RecordedNavigationDataPassesItsChecksAndAnyFlippedBitFailsThem) {
  SKIP_WITHOUT_WALK();
  std::mt19937 rng(20250828);
  int gps = 0, galileo = 0, beidou = 0;
  for (const SfrbxMessage& m : walkSubframes()) {
    if (m.gnss_id == 0 && m.sig_id == 0) {
      const auto w = wordsOf<10>(m);
      ASSERT_FALSE(gpsLnavProblem(w)) << "G" << int(m.sv_id) << ": " << *gpsLnavProblem(w);
      auto bad = w;
      bad[rng() % 10] ^= 1u << (rng() % 30);
      EXPECT_TRUE(gpsLnavProblem(bad));
      ++gps;
    } else if (m.gnss_id == 3 && m.sig_id == 4) {
      const auto w = wordsOf<10>(m);
      ASSERT_FALSE(beidouD1Problem(w)) << "C" << int(m.sv_id) << ": " << *beidouD1Problem(w);
      auto bad = w;
      const int word = static_cast<int>(rng() % 10);
      // Word 1's first 15 bits are sent without a code (only the preamble check covers them).
      const int bit = word == 0 ? static_cast<int>(rng() % 15) : static_cast<int>(rng() % 30);
      bad[word] ^= 1u << bit;
      EXPECT_TRUE(beidouD1Problem(bad)) << "word " << word + 1 << " bit " << bit;
      ++beidou;
    } else if (m.gnss_id == 2 && m.sig_id == 1) {
      const auto w = wordsOf<8>(m);
      GalileoInavDecoder decoder;
      const auto ok = decoder.add(m.sv_id, w, kReference);
      ASSERT_FALSE(ok.rejected) << "E" << int(m.sv_id) << ": " << *ok.rejected;
      // Flip a bit covered by the CRC: even page bits 0..113, odd page bits 0..105 (CRC included).
      auto bad = w;
      const bool even = rng() % 2 == 0;
      const int bit = even ? static_cast<int>(rng() % 114) : 128 + static_cast<int>(rng() % 106);
      bad[bit / 32] ^= 1u << (31 - bit % 32);
      GalileoInavDecoder fresh;
      EXPECT_TRUE(fresh.add(m.sv_id, bad, kReference).rejected) << "bit " << bit;
      ++galileo;
    }
  }
  EXPECT_EQ(gps, 80);      // the counts SOURCES.md and the receiver's output give
  EXPECT_EQ(galileo, 396);
  EXPECT_EQ(beidou, 153);
}

TEST(EphemerisDecoderTest, RecordedEphemeridesDescribeRealOrbits) {
  SKIP_WITHOUT_WALK();
  GpsLnavDecoder gps;
  GalileoInavDecoder galileo;
  BeidouD1Decoder beidou;
  std::vector<BroadcastEphemeris> found;
  std::vector<std::string> rejected;
  int klobuchar_beidou = 0;
  for (const SfrbxMessage& m : walkSubframes()) {
    NavMessageResult r;
    if (m.gnss_id == 0 && m.sig_id == 0) r = gps.add(m.sv_id, wordsOf<10>(m), kReference);
    else if (m.gnss_id == 2 && m.sig_id == 1) r = galileo.add(m.sv_id, wordsOf<8>(m), kReference);
    else if (m.gnss_id == 3 && m.sig_id == 4) r = beidou.add(m.sv_id, wordsOf<10>(m), kReference);
    else continue;
    if (r.rejected) rejected.push_back(*r.rejected);
    if (r.ephemeris) found.push_back(*r.ephemeris);
    if (r.klobuchar && m.gnss_id == 3) ++klobuchar_beidou;
  }
  // One BeiDou subframe passes its codes but carries a time of week beyond the week: the only
  // message of the recording that is refused.
  ASSERT_LE(rejected.size(), 1u);
  for (const std::string& why : rejected) EXPECT_NE(why.find("seconds of week"), std::string::npos) << why;

  std::array<int, kNumSystems> count{};
  for (const BroadcastEphemeris& e : found) {
    ++count[index(e.system)];
    SCOPED_TRACE(describeEphemeris(e));
    EXPECT_LT(std::abs(secondsBetween(kReference, e.toe)), 4 * 3600.0);
    EXPECT_GT(e.e, 0.0);
    const bool eccentric_galileo = e.system == GnssSystem::Galileo && (e.prn == 14 || e.prn == 18);
    if (eccentric_galileo) {
      // E14 and E18 were left in an elliptical orbit by their launcher: e = 0.16, a = 27980 km, i = 49 deg.
      EXPECT_NEAR(e.e, 0.16, 0.01);
      EXPECT_NEAR(e.sqrt_a, 5289.0, 3.0);
      EXPECT_NEAR(std::abs(e.i0), 49.2 * M_PI / 180, 1.5 * M_PI / 180);
      continue;
    }
    EXPECT_LT(e.e, 0.03);
    switch (e.system) {
      case GnssSystem::GPS:  // a = 26560 km
        EXPECT_NEAR(e.sqrt_a, 5153.7, 3.0);
        EXPECT_NEAR(std::abs(e.i0), 55.0 * M_PI / 180, 3.0 * M_PI / 180);
        EXPECT_LT(std::abs(e.group_delay_1), 30e-9);
        break;
      case GnssSystem::Galileo:  // a = 29600 km
        EXPECT_NEAR(e.sqrt_a, 5440.6, 3.0);
        EXPECT_NEAR(std::abs(e.i0), 56.0 * M_PI / 180, 3.0 * M_PI / 180);
        EXPECT_LT(std::abs(e.group_delay_1), 30e-9);
        break;
      case GnssSystem::BeiDou: {  // MEO a = 27900 km, IGSO a = 42160 km
        const bool meo = std::abs(e.sqrt_a - 5282.6) < 3.0;
        const bool igso = std::abs(e.sqrt_a - 6493.4) < 3.0;
        EXPECT_TRUE(meo || igso) << "sqrt_a " << e.sqrt_a;
        EXPECT_NEAR(std::abs(e.i0), 55.0 * M_PI / 180, 3.0 * M_PI / 180);
        EXPECT_LT(std::abs(e.group_delay_1), 60e-9);
        break;
      }
      case GnssSystem::GLONASS: ADD_FAILURE(); break;
    }
  }
  // In 134 s only some satellites send a whole ephemeris (GPS subframes 1-3 take 18 s of a 30 s frame).
  EXPECT_GE(count[index(GnssSystem::GPS)], 4);
  EXPECT_GE(count[index(GnssSystem::Galileo)], 6);
  EXPECT_GE(count[index(GnssSystem::BeiDou)], 6);
  EXPECT_GT(klobuchar_beidou, 0);
}

}  // namespace
}  // namespace canyon

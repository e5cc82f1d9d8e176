// UBX message parsers: RXM-RAWX, RXM-SFRBX, NAV-PVT and NAV-DOP fields at their offsets and
// scales, lengths that disagree with the counts they announce, and NAV-PVT as a position fix.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "clients/adapters/ubx_nav_pvt.h"
#include "clients/adapters/ubx_rawx.h"
#include "clients/adapters/ubx_sfrbx.h"
#include "solver/geodesy.h"

namespace canyon {
namespace {

template <typename T>
void put(std::vector<std::uint8_t>& p, std::size_t offset, T value) {
  std::memcpy(p.data() + offset, &value, sizeof(T));
}

std::vector<std::uint8_t> rawxPayload(int measurements) {
  std::vector<std::uint8_t> p(16 + 32 * measurements, 0);
  put(p, 0, 408639.748);
  put<std::uint16_t>(p, 8, 2381);
  put<std::int8_t>(p, 10, 18);
  put<std::uint8_t>(p, 11, static_cast<std::uint8_t>(measurements));
  put<std::uint8_t>(p, 12, 0x01);
  put<std::uint8_t>(p, 13, 1);
  for (int i = 0; i < measurements; ++i) {
    const std::size_t o = 16 + 32 * i;
    put(p, o, 21000000.25 + i);
    put(p, o + 8, 110000000.5);
    put(p, o + 16, -1234.5f);
    put<std::uint8_t>(p, o + 20, 2);   // Galileo
    put<std::uint8_t>(p, o + 21, static_cast<std::uint8_t>(7 + i));
    put<std::uint8_t>(p, o + 22, 0);   // E1 C
    put<std::uint16_t>(p, o + 24, 64500);
    put<std::uint8_t>(p, o + 26, 44);
    put<std::uint8_t>(p, o + 27, 5);   // 0.01 * 2^5 = 0.32 m
    put<std::uint8_t>(p, o + 30, 0x0F);
  }
  return p;
}

TEST(UbxMessagesTest, RawxFieldsAreReadAtTheirOffsets) {
  std::string why;
  const auto e = parseRawx(rawxPayload(2));
  why = e.reason();
  ASSERT_TRUE(e) << why;
  EXPECT_DOUBLE_EQ(e->receiver_tow_s, 408639.748);
  EXPECT_EQ(e->week, 2381);
  EXPECT_EQ(e->leap_seconds, 18);
  EXPECT_TRUE(e->leap_seconds_valid);
  EXPECT_FALSE(e->clock_reset);
  ASSERT_EQ(e->measurements.size(), 2u);
  const RawxMeasurement& m = e->measurements[1];
  EXPECT_DOUBLE_EQ(m.pseudorange_m, 21000001.25);
  EXPECT_DOUBLE_EQ(m.doppler_hz, -1234.5);
  EXPECT_EQ(m.gnss_id, 2);
  EXPECT_EQ(m.sv_id, 8);
  EXPECT_EQ(m.sig_id, 0);
  EXPECT_EQ(m.lock_time_ms, 64500);
  EXPECT_DOUBLE_EQ(m.cn0_dbhz, 44);
  EXPECT_DOUBLE_EQ(m.pseudorange_sigma_m, 0.32);
  EXPECT_TRUE(m.pseudorangeValid());
  // GPS time: week 2381, 408639.748 s, exactly to the nanosecond.
  EXPECT_EQ(e->time(), 2381LL * 604800 * kNanosPerSecond + 408639748000000LL);
}

TEST(UbxMessagesTest, RawxWhoseLengthDisagreesWithNumMeasIsRejected) {
  for (int cut : {1, 31, 32}) {
    auto p = rawxPayload(3);
    p.resize(p.size() - cut);
    std::string why;
    why = parseRawx(p).reason();
    EXPECT_FALSE(why.empty());
    EXPECT_NE(why.find("numMeas 3"), std::string::npos) << why;
  }
  for (std::size_t n = 0; n < 16; ++n) {  // shorter than the header: never read
    std::vector<std::uint8_t> p(n, 0xFF);
    EXPECT_FALSE(parseRawx(p));
  }
  auto extra = rawxPayload(1);
  extra.push_back(0);
  EXPECT_FALSE(parseRawx(extra));
}

TEST(UbxMessagesTest, RawxWithImpossibleTimeOrNonFiniteValuesIsRejected) {
  auto p = rawxPayload(1);
  put(p, 0, 604800.0);
  std::string why;
  why = parseRawx(p).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("rcvTow"), std::string::npos);
  p = rawxPayload(1);
  put(p, 16, std::nan(""));
  why = parseRawx(p).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("non-finite"), std::string::npos);
  p = rawxPayload(1);
  put<std::uint16_t>(p, 8, 60000);
  why = parseRawx(p).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("week"), std::string::npos);
}

TEST(UbxMessagesTest, SfrbxWordsAndLengthCheck) {
  std::vector<std::uint8_t> p(8 + 40, 0);
  p[0] = 0;   // GPS
  p[1] = 10;  // svId
  p[4] = 10;  // numWords
  p[6] = 2;   // version
  for (int i = 0; i < 10; ++i) put<std::uint32_t>(p, 8 + 4 * i, 0x22C14D1Cu + i);
  std::string why;
  const auto m = parseSfrbx(p);
  why = m.reason();
  ASSERT_TRUE(m) << why;
  EXPECT_EQ(m->sv_id, 10);
  ASSERT_EQ(m->words.size(), 10u);
  EXPECT_EQ(m->words[0], 0x22C14D1Cu);
  EXPECT_EQ(m->words[9], 0x22C14D1Cu + 9);
  p.pop_back();
  why = parseSfrbx(p).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("numWords 10"), std::string::npos) << why;
  std::vector<std::uint8_t> many(8 + 4 * 19, 0);  // BeiDou B-CNAV1 frames come as 19 words
  many[4] = 19;
  why = parseSfrbx(many).reason();
  ASSERT_TRUE(why.empty()) << why;
  EXPECT_EQ(parseSfrbx(many)->words.size(), 19u);
}

std::vector<std::uint8_t> navPvtPayload() {
  std::vector<std::uint8_t> p(92, 0);
  put<std::uint32_t>(p, 0, 408639750);
  put<std::uint16_t>(p, 4, 2025);
  p[6] = 8;
  p[7] = 28;
  p[8] = 17;
  p[9] = 30;
  p[10] = 21;
  p[11] = 0x37;
  put<std::int32_t>(p, 16, 749542955);
  p[20] = 3;     // 3D
  p[21] = 0x83;  // gnssFixOK, diffSoln, carrSoln fixed
  p[23] = 25;
  put<std::int32_t>(p, 24, -1051471665);  // lon 1e-7 deg
  put<std::int32_t>(p, 28, 400966916);
  put<std::int32_t>(p, 32, 1580048);       // mm
  put<std::uint32_t>(p, 40, 2000);         // hAcc 2 m
  put<std::uint32_t>(p, 44, 3000);         // vAcc 3 m
  put<std::int32_t>(p, 48, 500);           // velN mm/s
  put<std::uint16_t>(p, 76, 114);          // pDOP 1.14
  return p;
}

TEST(UbxMessagesTest, NavPvtFieldsAndFlags) {
  std::string why;
  const auto p = parseNavPvt(navPvtPayload());
  why = p.reason();
  ASSERT_TRUE(p) << why;
  EXPECT_EQ(p->itow_ms, 408639750u);
  EXPECT_EQ(p->utc.year, 2025);
  EXPECT_NEAR(p->utc.second, 21.749542955, 1e-12);
  EXPECT_TRUE(p->valid_date && p->valid_time && p->fully_resolved);
  EXPECT_EQ(p->fix_type, 3);
  EXPECT_TRUE(p->gnss_fix_ok);
  EXPECT_EQ(p->carrier, CarrierSolution::Fixed);
  EXPECT_EQ(p->num_satellites, 25);
  EXPECT_NEAR(p->latitude * 180 / M_PI, 40.0966916, 1e-12);
  EXPECT_NEAR(p->longitude * 180 / M_PI, -105.1471665, 1e-12);
  EXPECT_DOUBLE_EQ(p->height, 1580.048);
  EXPECT_DOUBLE_EQ(p->horizontal_accuracy, 2.0);
  EXPECT_DOUBLE_EQ(p->pdop, 1.14);
  EXPECT_DOUBLE_EQ(p->velocity_ned.x(), 0.5);
  for (std::size_t n : {0, 84, 91, 93}) {
    std::vector<std::uint8_t> q(n, 0);
    why = parseNavPvt(q).reason();
    EXPECT_FALSE(why.empty()) << n;
  }
}

TEST(UbxMessagesTest, NavPvtFixHasItsAccuracyAsCovarianceAndPdopAsHdopWithoutNavDop) {
  const auto pvt = *parseNavPvt(navPvtPayload());
  const GpsNanos reference = 2381LL * 604800 * kNanosPerSecond + 408639748000000LL;
  std::string why;
  const auto fix = navPvtToFix(pvt, reference, std::nullopt, {});
  why = fix.reason();
  ASSERT_TRUE(fix) << why;
  EXPECT_EQ(fix->time, 2381LL * 604800 * kNanosPerSecond + 408639750000000LL);
  const Geodetic g = ecefToGeodetic(fix->position);
  EXPECT_NEAR(g.height, 1580.048, 1e-6);
  ASSERT_TRUE(fix->covariance);
  const Mat3 r = enuToEcefRotation(fix->position);
  const Mat3 enu = r.transpose() * *fix->covariance * r;
  EXPECT_NEAR(enu(0, 0), 4.0, 1e-9);
  EXPECT_NEAR(enu(1, 1), 4.0, 1e-9);
  EXPECT_NEAR(enu(2, 2), 9.0, 1e-9);
  EXPECT_NEAR(enu(0, 2), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(fix->hdop, 1.14);
  EXPECT_EQ(fix->num_satellites, 25);
  EXPECT_DOUBLE_EQ(navPvtToFix(pvt, reference, 0.62)->hdop, 0.62);
}

TEST(UbxMessagesTest, NavPvtWithoutAValidFixGivesNoFix) {
  auto payload = navPvtPayload();
  payload[21] = 0x00;  // gnssFixOK clear
  std::string why;
  why = navPvtToFix(*parseNavPvt(payload), 0, std::nullopt, {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("gnssFixOK"), std::string::npos);
  payload = navPvtPayload();
  payload[20] = 2;  // 2D
  why = navPvtToFix(*parseNavPvt(payload), 0, std::nullopt, {}).reason();
  EXPECT_FALSE(why.empty());
  NavPvtFixOptions accept_2d;
  accept_2d.accept_2d = true;
  EXPECT_TRUE(navPvtToFix(*parseNavPvt(payload), 0, std::nullopt, accept_2d));
  payload = navPvtPayload();
  put<std::int32_t>(payload, 28, 950000000);  // latitude 95 deg
  why = navPvtToFix(*parseNavPvt(payload), 0, std::nullopt, {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("out of range"), std::string::npos) << why;
}

TEST(UbxMessagesTest, NavDopScalesByOneHundredth) {
  std::vector<std::uint8_t> p(18, 0);
  put<std::uint32_t>(p, 0, 1000);
  put<std::uint16_t>(p, 12, 62);
  const auto d = parseNavDop(p);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->hdop, 0.62);
  p.pop_back();
  EXPECT_FALSE(parseNavDop(p));
}

}  // namespace
}  // namespace canyon

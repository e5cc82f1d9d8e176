// RTKLIB time-tag files: the header's start time in GPST, the (tick, file position) records, and
// the rejection of files that are not tag files and of records that are cut or go backwards.
#include "clients/adapters/rtklib_tag.h"

#include <gtest/gtest.h>

#include <cstring>

#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

template <typename T>
void append(std::vector<std::uint8_t>& b, T v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  b.insert(b.end(), p, p + sizeof(T));
}

std::vector<std::uint8_t> tagBytes(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& records) {
  std::vector<std::uint8_t> b(60, 0);
  const char* text = "TIMETAG RTKLIB EX";
  std::memcpy(b.data(), text, std::strlen(text));
  append<std::uint32_t>(b, 705026197u);   // tick_f
  append<std::uint32_t>(b, 1756402240u);  // 2025-08-28 17:30:40 GPST as seconds since 1970
  append<double>(b, 0.961);
  for (const auto& [tick, pos] : records) {
    append(b, tick);
    append(b, pos);
  }
  return b;
}

TEST(RtklibTagTest, StartTimeIsGpstSince1970AndRecordsAreKeptInOrder) {
  std::string why;
  const auto tag = parseRtklibTimeTag(tagBytes({{113, 835}, {113, 841}, {128, 943}}), "imu.csv.tag", nullptr);
  why = tag.reason();
  ASSERT_TRUE(tag) << why;
  EXPECT_EQ(tag->header, "TIMETAG RTKLIB EX");
  EXPECT_EQ(tag->tick_f, 705026197u);
  // 1756402240.961 s after 1970-01-01 in GPST is week 2381, 408640.961 s.
  EXPECT_EQ(tag->start, gpsTimeFromWeekTow(2381, 408640.961));
  ASSERT_EQ(tag->records.size(), 3u);
  EXPECT_EQ(tag->records[2].tick_ms, 128u);
  EXPECT_EQ(tag->records[2].file_position, 943u);
}

TEST(RtklibTagTest, RecordsGoingBackwardsAndATrailingPartialRecordAreReportedAndDropped) {
  auto bytes = tagBytes({{100, 500}, {90, 600}, {120, 400}, {130, 700}});
  bytes.push_back(0x01);  // 1 byte of a 9th word
  bytes.push_back(0x02);
  TimeTagReadSummary summary;
  const auto tag = parseRtklibTimeTag(bytes, "x.tag", &summary);
  ASSERT_TRUE(tag);
  ASSERT_EQ(tag->records.size(), 2u);
  EXPECT_EQ(tag->records[1].tick_ms, 130u);
  EXPECT_EQ(summary.rejected, 3u);
  ASSERT_EQ(summary.problems.size(), 3u);
  EXPECT_EQ(summary.problems[0].rfind("x.tag:record 2 (offset 84): tick 90 ms", 0), 0u) << summary.problems[0];
  EXPECT_NE(summary.problems[1].find("record 3 (offset 92)"), std::string::npos) << summary.problems[1];
  EXPECT_NE(summary.problems[2].find("truncated record of 2 bytes"), std::string::npos) << summary.problems[2];
}

TEST(RtklibTagTest, FilesThatAreNotTagFilesAreRefused) {
  std::string why;
  why = parseRtklibTimeTag(std::vector<std::uint8_t>(75, 0), "short.tag", nullptr).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("fewer than the 76"), std::string::npos) << why;
  auto bytes = tagBytes({});
  bytes[0] = 'X';
  why = parseRtklibTimeTag(bytes, "magic.tag", nullptr).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("TIMETAG"), std::string::npos) << why;
  bytes = tagBytes({});
  const double bad_fraction = 1.5;
  std::memcpy(bytes.data() + 68, &bad_fraction, sizeof bad_fraction);
  why = parseRtklibTimeTag(bytes, "frac.tag", nullptr).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("[0, 1)"), std::string::npos) << why;
  bytes = tagBytes({});
  const std::uint32_t before_gps = 1000;
  std::memcpy(bytes.data() + 64, &before_gps, sizeof before_gps);
  why = parseRtklibTimeTag(bytes, "old.tag", nullptr).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("before the GPS epoch"), std::string::npos) << why;
  why = readRtklibTimeTag("/nonexistent/file.tag", nullptr).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace canyon

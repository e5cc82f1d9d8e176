// UBX framing: checksums, reassembly across chunks, resynchronisation after corrupted or
// oversized frames, truncation at the end of the input, and a bounded fuzz loop showing that no
// mutation of a valid stream makes the reader (or the decoder behind it) return a frame that was
// not in the input or read outside what it was given.
#include "clients/adapters/ubx_frame.h"

#include <gtest/gtest.h>

#include <random>

#include "clients/adapters/ubx_record_decoder.h"

namespace canyon {
namespace {

std::vector<std::uint8_t> payloadOf(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return p;
}

std::vector<UbxFrame> readAll(UbxFrameReader& reader) {
  std::vector<UbxFrame> out;
  while (auto f = reader.next()) out.push_back(*f);
  return out;
}

TEST(UbxFrameTest, ChecksumIsTheFletcherSumOverClassIdLengthAndPayload) {
  // UBX-CFG-MSG turning NMEA GGA off, a frame printed in many u-blox guides: B5 62 06 01 03 00 F0 00 00 FA 0F.
  const std::vector<std::uint8_t> frame = encodeUbxFrame(0x06, 0x01, {0xF0, 0x00, 0x00});
  const std::vector<std::uint8_t> expected = {0xB5, 0x62, 0x06, 0x01, 0x03, 0x00, 0xF0, 0x00, 0x00, 0xFA, 0x0F};
  EXPECT_EQ(frame, expected);
}

TEST(UbxFrameTest, FramesSplitAcrossFeedsOfAnySizeAreReassembled) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 5; ++i) {
    const auto f = encodeUbxFrame(0x02, 0x15, payloadOf(40 + 13 * i, static_cast<std::uint8_t>(i)));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{64}, stream.size()}) {
    UbxFrameReader reader;
    std::vector<UbxFrame> frames;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
      reader.feed(stream.data() + at, std::min(chunk, stream.size() - at));
      for (auto& f : readAll(reader)) frames.push_back(f);
    }
    ASSERT_EQ(frames.size(), 5u) << "chunk " << chunk;
    for (int i = 0; i < 5; ++i) EXPECT_EQ(frames[i].payload, payloadOf(40 + 13 * i, static_cast<std::uint8_t>(i)));
    EXPECT_EQ(frames[1].offset, 8u + 40u);
    EXPECT_EQ(reader.stats().bytes_outside_frames, 0u);
  }
}

TEST(UbxFrameTest, NmeaSentencesBetweenFramesAreSkippedAndCounted) {
  const std::string nmea = "$GNGGA,173040.00,4005.80150,N,10508.83000,W,4,12,0.60,1580.0,M,-21.4,M,1.0,0000*5E\r\n";
  std::vector<std::uint8_t> stream(nmea.begin(), nmea.end());
  const auto f = encodeUbxFrame(0x01, 0x07, payloadOf(92, 1));
  stream.insert(stream.end(), f.begin(), f.end());
  stream.insert(stream.end(), nmea.begin(), nmea.end());
  UbxFrameReader reader;
  reader.feed(stream.data(), stream.size());
  reader.finish();
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].offset, nmea.size());
  EXPECT_EQ(reader.stats().bytes_outside_frames, 2 * nmea.size());
  EXPECT_TRUE(reader.takeProblems().empty());
}

TEST(UbxFrameTest, CorruptedFrameFailsItsChecksumAndTheNextFrameIsStillFound) {
  auto first = encodeUbxFrame(0x02, 0x13, payloadOf(48, 2));
  const auto second = encodeUbxFrame(0x02, 0x13, payloadOf(48, 3));
  first[20] ^= 0x10;  // one bit of the payload
  std::vector<std::uint8_t> stream = first;
  stream.insert(stream.end(), second.begin(), second.end());
  UbxFrameReader reader;
  reader.feed(stream.data(), stream.size());
  const auto frames = readAll(reader);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].payload, payloadOf(48, 3));
  EXPECT_EQ(frames[0].offset, first.size());
  EXPECT_EQ(reader.stats().bad_checksums, 1u);
  const auto problems = reader.takeProblems();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].kind, UbxFrameProblem::Kind::BadChecksum);
  EXPECT_EQ(problems[0].offset, 0u);
  EXPECT_NE(problems[0].reason.find("fails its checksum"), std::string::npos);
}

TEST(UbxFrameTest, ImplausibleLengthIsRejectedAtOnceWithoutWaitingForThePayload) {
  std::vector<std::uint8_t> stream = {0xB5, 0x62, 0x02, 0x15, 0xFF, 0xFF};  // 65535 bytes announced
  const auto good = encodeUbxFrame(0x02, 0x15, payloadOf(16, 4));
  stream.insert(stream.end(), good.begin(), good.end());
  UbxFrameReader reader;
  reader.feed(stream.data(), stream.size());
  const auto frames = readAll(reader);  // no finish(): the reader must not wait for 65535 bytes
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].offset, 6u);
  EXPECT_EQ(reader.stats().oversized_lengths, 1u);
}

TEST(UbxFrameTest, FrameCutByTheEndOfTheInputIsReportedAsTruncatedNotReturned) {
  const auto whole = encodeUbxFrame(0x02, 0x15, payloadOf(100, 5));
  std::vector<std::uint8_t> stream = whole;
  stream.insert(stream.end(), whole.begin(), whole.begin() + 50);
  UbxFrameReader reader;
  reader.feed(stream.data(), stream.size());
  EXPECT_EQ(readAll(reader).size(), 1u);
  EXPECT_TRUE(reader.takeProblems().empty());  // before finish() it just waits
  reader.finish();
  EXPECT_TRUE(readAll(reader).empty());
  EXPECT_EQ(reader.stats().truncated, 1u);
  const auto problems = reader.takeProblems();
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0].kind, UbxFrameProblem::Kind::Truncated);
  EXPECT_EQ(problems[0].offset, whole.size());
}

TEST(UbxFrameTest, ProblemsBeyondTheBoundAreCountedNotStored) {
  UbxFrameReaderOptions options;
  options.max_pending_problems = 3;
  UbxFrameReader reader(options);
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 10; ++i) {
    auto f = encodeUbxFrame(0x02, 0x13, payloadOf(8, 6));
    f.back() ^= 1;
    stream.insert(stream.end(), f.begin(), f.end());
  }
  reader.feed(stream.data(), stream.size());
  EXPECT_TRUE(readAll(reader).empty());
  EXPECT_EQ(reader.takeProblems().size(), 3u);
  EXPECT_EQ(reader.stats().bad_checksums, 10u);
  EXPECT_EQ(reader.stats().unrecorded_problems, 7u);
}

// A stream like a receiver's: RAWX, SFRBX and NAV-PVT frames with plausible lengths.
std::vector<std::uint8_t> sampleStream(std::mt19937& rng) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 6; ++i) {
    std::vector<std::uint8_t> rawx(16 + 32 * 3);
    for (auto& b : rawx) b = static_cast<std::uint8_t>(rng());
    rawx[11] = 3;  // numMeas
    const auto a = encodeUbxFrame(0x02, 0x15, rawx);
    std::vector<std::uint8_t> sfrbx(8 + 4 * 10);
    for (auto& b : sfrbx) b = static_cast<std::uint8_t>(rng());
    sfrbx[4] = 10;  // numWords
    const auto b = encodeUbxFrame(0x02, 0x13, sfrbx);
    std::vector<std::uint8_t> pvt(92);
    for (auto& x : pvt) x = static_cast<std::uint8_t>(rng());
    const auto c = encodeUbxFrame(0x01, 0x07, pvt);
    for (const auto* f : {&a, &b, &c}) stream.insert(stream.end(), f->begin(), f->end());
  }
  return stream;
}

// True when `frame` appears, byte for byte with valid sync and checksum, at its offset in `input`.
bool isGenuine(const UbxFrame& frame, const std::vector<std::uint8_t>& input) {
  const auto encoded = encodeUbxFrame(frame.msg_class, frame.msg_id, frame.payload);
  if (frame.offset + encoded.size() > input.size()) return false;
  return std::equal(encoded.begin(), encoded.end(), input.begin() + static_cast<std::ptrdiff_t>(frame.offset));
}

TEST(UbxFrameTest, FuzzedStreamsYieldOnlyFramesThatAreReallyInTheInput) {
  std::mt19937 rng(5);
  constexpr int kRounds = 1500;
  std::uint64_t frames_seen = 0, rejected = 0;
  for (int round = 0; round < kRounds; ++round) {
    std::vector<std::uint8_t> input = sampleStream(rng);
    // Mutate: flip bytes, insert and delete runs, cut the end.
    const int mutations = 1 + static_cast<int>(rng() % 8);
    for (int m = 0; m < mutations && !input.empty(); ++m) {
      const std::size_t at = rng() % input.size();
      switch (rng() % 4) {
        case 0: input[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
        case 1: input[at] = static_cast<std::uint8_t>(rng()); break;
        case 2: input.insert(input.begin() + static_cast<std::ptrdiff_t>(at), rng() % 2 ? 0xB5 : 0x62); break;
        case 3: input.erase(input.begin() + static_cast<std::ptrdiff_t>(at),
                            input.begin() + static_cast<std::ptrdiff_t>(std::min(input.size(), at + rng() % 40)));
                break;
      }
    }
    if (rng() % 3 == 0 && !input.empty()) input.resize(rng() % input.size());

    UbxFrameReader reader;
    std::size_t fed = 0;
    while (fed < input.size()) {  // random chunking
      const std::size_t n = std::min<std::size_t>(input.size() - fed, 1 + rng() % 300);
      reader.feed(input.data() + fed, n);
      fed += n;
      while (auto f = reader.next()) {
        ASSERT_TRUE(isGenuine(*f, input)) << "round " << round << ": frame at " << f->offset << " is not in the input";
        ++frames_seen;
      }
    }
    reader.finish();
    while (auto f = reader.next()) {
      ASSERT_TRUE(isGenuine(*f, input)) << "round " << round;
      ++frames_seen;
    }
    rejected += reader.stats().bad_checksums + reader.stats().oversized_lengths + reader.stats().truncated;

    // The whole decoder (message parsers, navigation decoders, builder) on the same bytes.
    UbxRecordDecoder decoder("fuzz");
    decoder.feed(input.data(), input.size());
    decoder.finish();
  }
  EXPECT_GT(frames_seen, 0u);
  EXPECT_GT(rejected, 0u);
}

TEST(UbxFrameTest, RandomBytesNeverCrashTheDecoder) {
  std::mt19937 rng(11);
  for (int round = 0; round < 300; ++round) {
    std::vector<std::uint8_t> input(1 + rng() % 4000);
    for (auto& b : input) b = static_cast<std::uint8_t>(rng() % 5 == 0 ? 0xB5 : rng());
    UbxRecordDecoder decoder("random");
    auto records = decoder.feed(input.data(), input.size());
    auto rest = decoder.finish();
    EXPECT_TRUE(records.empty() && rest.empty());  // random payloads never make a valid epoch
  }
}

}  // namespace
}  // namespace canyon

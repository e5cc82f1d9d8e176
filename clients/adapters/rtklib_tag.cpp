#include "clients/adapters/rtklib_tag.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

namespace canyon {
namespace {

constexpr std::size_t kHeaderBytes = 60;
constexpr std::size_t kPreambleBytes = 76;  // header + tick_f + time + sec
constexpr std::size_t kRecordBytes = 8;
constexpr std::int64_t kGpsEpochUnixSeconds = 315964800;  // 1980-01-06 00:00:00

template <typename T>
T readLittle(const std::vector<std::uint8_t>& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof(T));
  return v;
}

}  // namespace

OrRefusal<RtklibTimeTag> parseRtklibTimeTag(const std::vector<std::uint8_t>& bytes, const std::string& source_name,
                                            TimeTagReadSummary* summary, std::size_t max_problem_messages) {
  TimeTagReadSummary local;
  TimeTagReadSummary& s = summary ? *summary : local;
  auto fail = [&](std::string reason) -> OrRefusal<RtklibTimeTag> {
    return Refusal{RefusalCode::InvalidValue, fmt::format("{}: {}", source_name, reason)};
  };
  auto report = [&](std::string text) {
    if (s.problems.size() < max_problem_messages) s.problems.push_back(std::move(text));
  };
  if (bytes.size() < kPreambleBytes) {
    return fail(fmt::format("{} bytes, fewer than the 76 of a time-tag header (60-byte text, tick_f, time, sec)",
                            bytes.size()));
  }
  if (std::memcmp(bytes.data(), "TIMETAG", 7) != 0) {
    return fail("does not start with \"TIMETAG\" (not an RTKLIB time-tag file)");
  }
  RtklibTimeTag tag;
  const auto text_end = std::find(bytes.begin(), bytes.begin() + kHeaderBytes, std::uint8_t{0});
  tag.header.assign(bytes.begin(), text_end);
  tag.tick_f = readLittle<std::uint32_t>(bytes, 60);
  const std::uint32_t time = readLittle<std::uint32_t>(bytes, 64);
  const double sec = readLittle<double>(bytes, 68);
  if (!std::isfinite(sec) || sec < 0 || sec >= 1) {
    return fail(fmt::format("start fraction sec {} is not in [0, 1)", sec));
  }
  if (static_cast<std::int64_t>(time) < kGpsEpochUnixSeconds) {
    return fail(fmt::format("start time {} (s since 1970, GPST) is before the GPS epoch", time));
  }
  tag.start = (static_cast<std::int64_t>(time) - kGpsEpochUnixSeconds) * kNanosPerSecond +
              static_cast<GpsNanos>(std::llround(sec * 1e9));

  const std::size_t count = (bytes.size() - kPreambleBytes) / kRecordBytes;
  const std::size_t trailing = (bytes.size() - kPreambleBytes) % kRecordBytes;
  tag.records.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t offset = kPreambleBytes + i * kRecordBytes;
    TimeTagRecord r{readLittle<std::uint32_t>(bytes, offset), readLittle<std::uint32_t>(bytes, offset + 4)};
    if (!tag.records.empty() &&
        (r.tick_ms < tag.records.back().tick_ms || r.file_position < tag.records.back().file_position)) {
      ++s.rejected;
      report(fmt::format("{}:record {} (offset {}): tick {} ms / position {} goes back from {} ms / {}; dropped",
                         source_name, i + 1, offset, r.tick_ms, r.file_position, tag.records.back().tick_ms,
                         tag.records.back().file_position));
      continue;
    }
    tag.records.push_back(r);
  }
  if (trailing != 0) {
    report(fmt::format("{}:record {} (offset {}): truncated record of {} bytes (8 expected); dropped", source_name,
                       count + 1, kPreambleBytes + count * kRecordBytes, trailing));
    ++s.rejected;
  }
  s.records = tag.records.size();
  return tag;
}

OrRefusal<RtklibTimeTag> readRtklibTimeTag(const std::string& path, TimeTagReadSummary* summary,
                                           std::size_t max_problem_messages) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Refusal{RefusalCode::InvalidValue, fmt::format("{}: cannot open the file", path)};
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseRtklibTimeTag(bytes, path, summary, max_problem_messages);
}

}  // namespace canyon

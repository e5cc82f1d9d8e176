#pragma once
// RTKLIB time-tag files ("<file>.tag", written by str2str / strsvr next to a logged stream):
// a 60-byte header that starts with "TIMETAG RTKLIB", then uint32 tick_f (the logger's tick
// counter at start, ms), uint32 time and double sec (the start time in GPST as seconds since
// 1970-01-01, integer part and fraction), then one (uint32 tick_ms, uint32 file_position) record
// per write: by tick_ms milliseconds after the start, the data file had file_position bytes.
// All little-endian.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "solver/or_refusal.h"
#include "solver/time.h"

namespace canyon {

struct TimeTagRecord {
  std::uint32_t tick_ms = 0;        // ms after the start
  std::uint32_t file_position = 0;  // bytes written to the data file by then
};

struct RtklibTimeTag {
  std::string header;          // the header text (up to its first NUL)
  std::uint32_t tick_f = 0;
  GpsNanos start = 0;          // start of logging, GPS time
  std::vector<TimeTagRecord> records;  // ticks and positions non-decreasing
};

struct TimeTagReadSummary {
  std::size_t records = 0;              // records kept
  std::size_t rejected = 0;             // records dropped (going backwards)
  std::vector<std::string> problems;    // "file:record N (offset M): reason", the first max_problem_messages
};

// Reads a tag file. Refused (reason "file: reason") when it cannot be read, is shorter than the
// 76-byte preamble, lacks the "TIMETAG" magic, or its start time lies before the GPS epoch.
// A trailing partial record and records whose tick or position goes backwards are reported in
// the summary and dropped.
OrRefusal<RtklibTimeTag> readRtklibTimeTag(const std::string& path, TimeTagReadSummary* summary = nullptr,
                                           std::size_t max_problem_messages = 100);

// Parses tag-file bytes (the same rules; `source_name` prefixes the messages).
OrRefusal<RtklibTimeTag> parseRtklibTimeTag(const std::vector<std::uint8_t>& bytes, const std::string& source_name,
                                            TimeTagReadSummary* summary = nullptr, std::size_t max_problem_messages = 100);

}  // namespace canyon

#include "clients/adapters/rinex_observation.h"

#include <fmt/format.h>

#include "clients/adapters/rinex_fields.h"
#include "clients/adapters/rinex_header.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/gnss/system.h"

namespace canyon {
namespace {

constexpr std::size_t kMaxLineBytes = 4096;
constexpr int kTypesPerLine = 13;
constexpr std::size_t kFieldWidth = 16;  // F14.3, LLI, signal strength

}  // namespace

RinexObservationReader::RinexObservationReader(std::istream& in, std::string source_name)
    : lines_(in, kMaxLineBytes), source_(std::move(source_name)) {
  header_ok_ = readHeader();
  ended_ = !header_ok_;
}

void RinexObservationReader::error(int line, std::string reason) {
  issues_.push_back(LogIssue{source_, line, IssueSeverity::Error, std::move(reason)});
}

bool RinexObservationReader::readHeader() {
  const auto version =
      readRinexHeader(lines_, 'O', source_, &issues_, [this](std::string_view line, std::string_view label) {
        if (label == "SYS / # / OBS TYPES") {
          readTypes(line);
        } else if (label == "TIME OF FIRST OBS") {
          const std::string_view system = rinexField(line, 48, 3);
          if (!system.empty()) header_.time_system = std::string(system);
        }
      });
  if (!version) return false;
  header_.version = version->version;
  if (header_.types.empty()) {
    error(lines_.lineNumber(),
          "the header has no SYS / # / OBS TYPES line: the columns of the observations are "
          "unknown; the file is not read");
    return false;
  }
  if (header_.time_system != "GPS" && header_.time_system != "GAL" && header_.time_system != "BDT") {
    error(lines_.lineNumber(), fmt::format("TIME OF FIRST OBS time system {} is not supported (GPS, GAL or BDT); "
                                           "the file is not read",
                                           header_.time_system));
    return false;
  }
  return true;
}

void RinexObservationReader::readTypes(std::string_view line) {
  const int number = lines_.lineNumber();
  if (line[0] != ' ') {
    const OrRefusal<int> n = parseRinexInt(rinexField(line, 3, 3));
    if (!systemFromLetter(line[0]) && std::string_view("SJI").find(line[0]) == std::string_view::npos) {
      error(number, fmt::format("SYS / # / OBS TYPES: '{}' is not a system letter; the line is not used", line[0]));
      types_system_ = 0;
      return;
    }
    if (!n || *n < 1 || *n > 999) {
      error(number, fmt::format("SYS / # / OBS TYPES {}: number of types: {}; the system's observations are not read",
                                line[0], n ? "not in 1..999" : n.reason()));
      types_system_ = 0;
      return;
    }
    types_system_ = line[0];
    types_expected_ = static_cast<std::size_t>(*n);
    header_.types[types_system_].clear();
  } else if (types_system_ == 0) {
    error(number, "SYS / # / OBS TYPES continuation line without a system line before it: not used");
    return;
  }
  auto& types = header_.types[types_system_];
  for (int i = 0; i < kTypesPerLine && types.size() < types_expected_; ++i) {
    const std::string_view code = rinexField(line, 7 + 4 * i, 3);
    if (code.size() != 3) {
      error(number, fmt::format("SYS / # / OBS TYPES {}: {} types announced, {} given", types_system_, types_expected_,
                                types.size()));
      header_.types.erase(types_system_);
      types_system_ = 0;
      return;
    }
    types.emplace_back(code);
  }
  if (types.size() == types_expected_) types_system_ = 0;
}

void RinexObservationReader::skipLines(int count, const std::string& what) {
  for (int i = 0; i < count; ++i) {
    if (lines_.next() == LineSource::Status::End) return;
  }
  ++skipped_[what];
}

std::optional<RinexEpoch> RinexObservationReader::next() {
  while (!ended_) {
    std::string line;
    int number = 0;
    if (pending_) {
      line = std::move(*pending_);
      number = pending_line_;
      pending_.reset();
    } else {
      const auto status = lines_.next();
      if (status == LineSource::Status::End) {
        if (lines_.readFailed()) error(lines_.lineNumber(), "reading the file failed");
        ended_ = true;
        break;
      }
      number = lines_.lineNumber();
      if (status == LineSource::Status::TooLong) {
        error(number, fmt::format("line longer than {} bytes: skipped", kMaxLineBytes));
        continue;
      }
      line = std::string(lines_.line());
    }
    if (rinexField(line, 0, line.size()).empty()) continue;
    if (line[0] != '>') {
      error(number,
            "line outside an epoch (more satellites than the epoch announced, or its epoch record was bad): "
            "skipped");
      continue;
    }
    if (auto epoch = readEpoch(line)) return epoch;
  }
  return std::nullopt;
}

std::optional<RinexEpoch> RinexObservationReader::readEpoch(std::string_view line) {
  const int number = lines_.lineNumber();
  const OrRefusal<int> flag = parseRinexInt(rinexField(line, 31, 1));
  const OrRefusal<int> count = flag ? parseRinexInt(rinexField(line, 32, 3)) : flag;
  if (!count || *count < 0) {
    error(number, fmt::format("epoch record: flag or number of satellites: {}: the epoch is dropped",
                              count ? "negative" : count.reason()));
    return std::nullopt;
  }
  if (*flag >= 2 && *flag <= 5) {  // events: header records follow
    skipLines(*count, fmt::format("event records (epoch flag {})", *flag));
    return std::nullopt;
  }
  if (*flag == 6) {
    skipLines(*count, "cycle slip records (epoch flag 6)");
    return std::nullopt;
  }
  const OrRefusal<CalendarTime> calendar = parseRinexCalendar(line, 2, 10);
  std::optional<GpsNanos> time = calendar ? gpsTimeFromGpstCalendar(*calendar) : std::nullopt;
  std::string why = calendar.reason();
  if (*flag > 6) why = fmt::format("epoch flag {} is not 0..6", *flag);
  RinexEpoch epoch;
  epoch.line = number;
  epoch.flag = *flag;
  bool bad = !time || *flag > 6;
  if (!bad) {
    epoch.time = *time - (header_.time_system == "BDT" ? kBeidouMinusGpsNanos : 0);
    if (last_time_ && epoch.time <= *last_time_) {
      why = fmt::format("epoch time {} s is not after the previous epoch's {} s", toSeconds(epoch.time),
                        toSeconds(*last_time_));
      bad = true;
    }
  }
  if (bad) error(number, fmt::format("epoch record: {}: the epoch is dropped", why));
  for (int i = 0; i < *count; ++i) {
    const auto status = lines_.next();
    if (status == LineSource::Status::End) {
      if (!bad) {
        error(number, fmt::format("epoch announces {} satellites, the file ends after {} (cut short?): the epoch is "
                                  "dropped",
                                  *count, i));
      }
      ended_ = true;
      return std::nullopt;
    }
    if (status == LineSource::Status::TooLong) {
      error(lines_.lineNumber(), fmt::format("line longer than {} bytes: satellite skipped", kMaxLineBytes));
      continue;
    }
    const std::string_view sat = lines_.line();
    if (!sat.empty() && sat[0] == '>') {
      if (!bad) {
        error(number, fmt::format("epoch announces {} satellites, the next epoch starts after {}: the epoch is dropped",
                                  *count, i));
      }
      pending_ = std::string(sat);
      pending_line_ = lines_.lineNumber();
      return std::nullopt;
    }
    if (!bad) readSatellite(sat, epoch);
  }
  if (bad) return std::nullopt;
  last_time_ = epoch.time;
  return epoch;
}

void RinexObservationReader::readSatellite(std::string_view line, RinexEpoch& epoch) {
  const int number = lines_.lineNumber();
  const std::string_view id = line.substr(0, std::min<std::size_t>(3, line.size()));
  const OrRefusal<int> prn = parseRinexInt(rinexField(line, 1, 2));
  const auto types = line.empty() ? header_.types.end() : header_.types.find(line[0]);
  if (!prn || *prn < 1 || *prn > 99) {
    error(number, fmt::format("satellite '{}' is not a system letter and a number: satellite dropped", id));
    return;
  }
  if (types == header_.types.end()) {
    error(number, fmt::format("satellite {}: the header lists no observation types for system {}: satellite dropped",
                              id, line[0]));
    return;
  }
  if (!rinexField(line, 3 + kFieldWidth * types->second.size(), std::string_view::npos).empty()) {
    error(number, fmt::format("satellite {}: more values than the {} types of the header: satellite dropped", id,
                              types->second.size()));
    return;
  }
  RinexSatelliteValues sat;
  sat.system = line[0];
  sat.prn = *prn;
  for (std::size_t i = 0; i < types->second.size(); ++i) {
    const std::string_view field = rinexField(line, 3 + kFieldWidth * i, 14);
    if (field.empty()) continue;
    const OrRefusal<double> v = parseRinexNumber(field);
    if (!v) {
      error(number, fmt::format("satellite {} {}: {}: value dropped", id, types->second[i], v.reason()));
      continue;
    }
    sat.values[types->second[i]] = *v;
  }
  for (const auto& held : epoch.satellites) {
    if (held.system == sat.system && held.prn == sat.prn) {
      error(number, fmt::format("satellite {} appears twice in the epoch: the second is dropped", id));
      return;
    }
  }
  epoch.satellites.push_back(std::move(sat));
}

}  // namespace canyon

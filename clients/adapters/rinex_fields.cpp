#include "clients/adapters/rinex_fields.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace canyon {

std::string_view rinexField(std::string_view line, std::size_t start, std::size_t width) {
  if (start >= line.size()) return {};
  std::string_view f = line.substr(start, width);
  while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
  while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
  return f;
}

std::optional<double> parseRinexNumber(std::string_view field, std::string* why) {
  if (field.empty()) {
    if (why) *why = "the field is blank";
    return std::nullopt;
  }
  std::string text(field);
  for (char& c : text) {
    if (c == 'D' || c == 'd') c = 'E';
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    if (why) *why = fmt::format("'{}' is not a finite number", field);
    return std::nullopt;
  }
  return v;
}

std::optional<int> parseRinexInt(std::string_view field, std::string* why) {
  if (field.empty()) {
    if (why) *why = "the field is blank";
    return std::nullopt;
  }
  std::string text(field);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE || v < -1000000000L || v > 1000000000L) {
    if (why) *why = fmt::format("'{}' is not a whole number", field);
    return std::nullopt;
  }
  return static_cast<int>(v);
}

std::optional<CalendarTime> parseRinexCalendar(std::string_view line, std::size_t at, std::size_t second_width,
                                               std::string* why) {
  std::string reason;
  const auto year = parseRinexInt(rinexField(line, at, 4), &reason);
  const auto month = parseRinexInt(rinexField(line, at + 5, 2), &reason);
  const auto day = parseRinexInt(rinexField(line, at + 8, 2), &reason);
  const auto hour = parseRinexInt(rinexField(line, at + 11, 2), &reason);
  const auto minute = parseRinexInt(rinexField(line, at + 14, 2), &reason);
  const auto second = parseRinexNumber(rinexField(line, at + 17, second_width), &reason);
  if (!year || !month || !day || !hour || !minute || !second) {
    if (why) *why = "bad date or time: " + reason;
    return std::nullopt;
  }
  CalendarTime c{*year, *month, *day, *hour, *minute, *second};
  if (!gpsTimeFromGpstCalendar(c)) {
    if (why)
      *why = fmt::format("{:04d}-{:02d}-{:02d} {:02d}:{:02d}:{} is not a date and time after 1980-01-06", *year, *month,
                         *day, *hour, *minute, *second);
    return std::nullopt;
  }
  return c;
}

}  // namespace canyon

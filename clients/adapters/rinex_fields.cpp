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

OrRefusal<double> parseRinexNumber(std::string_view field) {
  if (field.empty()) return Refusal{RefusalCode::InvalidValue, "the field is blank"};
  std::string text(field);
  for (char& c : text) {
    if (c == 'D' || c == 'd') c = 'E';
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    return Refusal{RefusalCode::InvalidValue, fmt::format("'{}' is not a finite number", field)};
  return v;
}

OrRefusal<int> parseRinexInt(std::string_view field) {
  if (field.empty()) return Refusal{RefusalCode::InvalidValue, "the field is blank"};
  std::string text(field);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE || v < -1000000000L || v > 1000000000L)
    return Refusal{RefusalCode::InvalidValue, fmt::format("'{}' is not a whole number", field)};
  return static_cast<int>(v);
}

OrRefusal<CalendarTime> parseRinexCalendar(std::string_view line, std::size_t at, std::size_t second_width) {
  const OrRefusal<int> year = parseRinexInt(rinexField(line, at, 4));
  const OrRefusal<int> month = parseRinexInt(rinexField(line, at + 5, 2));
  const OrRefusal<int> day = parseRinexInt(rinexField(line, at + 8, 2));
  const OrRefusal<int> hour = parseRinexInt(rinexField(line, at + 11, 2));
  const OrRefusal<int> minute = parseRinexInt(rinexField(line, at + 14, 2));
  const OrRefusal<double> second = parseRinexNumber(rinexField(line, at + 17, second_width));
  // The reason is the last bad field's.
  std::string reason;
  for (const std::string& r : {year.reason(), month.reason(), day.reason(), hour.reason(), minute.reason(), second.reason()})
    if (!r.empty()) reason = r;
  if (!reason.empty()) return Refusal{RefusalCode::InvalidValue, "bad date or time: " + reason};
  CalendarTime c{*year, *month, *day, *hour, *minute, *second};
  if (!gpsTimeFromGpstCalendar(c))
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("{:04d}-{:02d}-{:02d} {:02d}:{:02d}:{} is not a date and time after 1980-01-06", *year,
                               *month, *day, *hour, *minute, *second)};
  return c;
}

}  // namespace canyon

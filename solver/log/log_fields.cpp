#include "solver/log/log_fields.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>

namespace canyon {
namespace {

bool isFieldSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// from_chars takes no leading '+'; people writing logs by hand do, so allow one.
std::string_view withoutPlus(std::string_view field) {
  if (field.size() > 1 && field[0] == '+' && field[1] != '-' && field[1] != '+') {
    field.remove_prefix(1);
  }
  return field;
}

enum class NumberText { Ok, NotANumber, OutOfRange };

template <typename T>
NumberText parseWhole(std::string_view field, T& value) {
  field = withoutPlus(field);
  const char* begin = field.data();
  const char* end = begin + field.size();
  const auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) return NumberText::OutOfRange;
  if (ec != std::errc() || stop != end) return NumberText::NotANumber;
  return NumberText::Ok;
}

}  // namespace

void splitLogFields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isFieldSpace(line[i])) ++i;
    if (i == line.size() || line[i] == '#') return;
    const std::size_t start = i;
    while (i < line.size() && !isFieldSpace(line[i])) ++i;
    fields.push_back(line.substr(start, i - start));
  }
}

std::string quoteField(std::string_view field) {
  constexpr std::size_t kShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < field.size() && i < kShown; ++i) {
    const auto c = static_cast<unsigned char>(field[i]);
    if (c >= 0x20 && c < 0x7f && c != '\'') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  if (field.size() > kShown) out += "...";
  out += "'";
  return out;
}

FieldCursor::FieldCursor(std::string_view record, const std::vector<std::string_view>& fields,
                         std::size_t first)
    : record_(record), fields_(fields), next_(first) {}

const std::string& FieldCursor::error() const {
  static const std::string kNone;
  return error_ ? *error_ : kNone;
}

std::optional<std::string_view> FieldCursor::take(std::string_view name) {
  if (error_) return std::nullopt;
  if (next_ >= fields_.size()) {
    error_ = fmt::format("{} field {}: missing", record_, name);
    return std::nullopt;
  }
  return fields_[next_++];
}

void FieldCursor::fail(std::string_view name, std::string_view field, std::string_view why) {
  error_ = fmt::format("{} field {}: {} {}", record_, name, quoteField(field), why);
}

double FieldCursor::real(std::string_view name) {
  const auto field = take(name);
  if (!field) return 0;
  double value = 0;
  switch (parseWhole(*field, value)) {
    case NumberText::NotANumber: fail(name, *field, "is not a number"); return 0;
    case NumberText::OutOfRange: fail(name, *field, "is out of the range of a double"); return 0;
    case NumberText::Ok: break;
  }
  if (!std::isfinite(value)) {
    fail(name, *field, "is NaN or infinite (every number must be finite)");
    return 0;
  }
  return value;
}

long double FieldCursor::degrees(std::string_view name) {
  const auto field = take(name);
  if (!field) return 0;
  long double value = 0;
  switch (parseWhole(*field, value)) {
    case NumberText::NotANumber: fail(name, *field, "is not a number"); return 0;
    case NumberText::OutOfRange: fail(name, *field, "is out of the range of a double"); return 0;
    case NumberText::Ok: break;
  }
  if (!std::isfinite(value)) {
    fail(name, *field, "is NaN or infinite (every number must be finite)");
    return 0;
  }
  // Parsed in extended precision, but it must still fit the double it becomes.
  if (std::fabs(value) > std::numeric_limits<double>::max()) {
    fail(name, *field, "is out of the range of a double");
    return 0;
  }
  return value;
}

GpsNanos FieldCursor::time(std::string_view name) {
  const auto field = take(name);
  if (!field) return 0;
  GpsNanos value = 0;
  switch (parseWhole(*field, value)) {
    case NumberText::NotANumber:
      fail(name, *field, "is not an integer number of nanoseconds");
      return 0;
    case NumberText::OutOfRange:
      fail(name, *field, "does not fit in 64-bit nanoseconds");
      return 0;
    case NumberText::Ok: break;
  }
  if (value < 0) {
    fail(name, *field, "is negative (GPS time starts at the GPS epoch)");
    return 0;
  }
  return value;
}

long long FieldCursor::integer(std::string_view name, long long lowest, long long highest) {
  const auto field = take(name);
  if (!field) return 0;
  long long value = 0;
  if (parseWhole(*field, value) != NumberText::Ok || value < lowest || value > highest) {
    const std::string range = lowest == 0 && highest == std::numeric_limits<int>::max()
                                  ? std::string("a non-negative integer")
                                  : fmt::format("an integer in {}..{}", lowest, highest);
    fail(name, *field, "must be " + range);
    return 0;
  }
  return value;
}

}  // namespace canyon

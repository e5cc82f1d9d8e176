#include "solver/log/log_angles.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace canyon {
namespace {

constexpr long double kPi = 3.141592653589793238462643383279502884L;
constexpr long double kRadiansPerDegree = kPi / 180.0L;

bool readsBackAs(long double degrees, double radians) {
  return radiansFromLogDegrees(degrees) == radians;
}

// The text is what the reader parses, so check the parsed text, not the value it came from.
bool textReadsBackAs(const std::string& text, double radians) {
  long double parsed = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
  return ec == std::errc() && end == text.data() + text.size() && readsBackAs(parsed, radians);
}

}  // namespace

double radiansFromLogDegrees(long double degrees) {
  return static_cast<double>(degrees * kRadiansPerDegree);
}

std::string logDegreesText(double radians) {
  const long double degrees = static_cast<long double>(radians) / kRadiansPerDegree;
  // Prefer the shortest double text: most angles written by people or receivers look like "45.5".
  std::string text = fmt::format("{}", static_cast<double>(degrees));
  if (textReadsBackAs(text, radians)) return text;
  text = fmt::format("{}", degrees);
  if (textReadsBackAs(text, radians)) return text;
  // Where long double is no wider than double the exact value may not exist; search a few
  // neighbours and otherwise settle for the nearest (an error of one unit in the last place).
  long double lower = degrees, upper = degrees;
  for (int step = 0; step < 64; ++step) {
    lower = std::nextafter(lower, -HUGE_VALL);
    upper = std::nextafter(upper, HUGE_VALL);
    for (long double candidate : {lower, upper}) {
      std::string t = fmt::format("{}", candidate);
      if (textReadsBackAs(t, radians)) return t;
    }
  }
  return text;
}

}  // namespace canyon

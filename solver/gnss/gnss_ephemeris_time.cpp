#include "solver/gnss/gnss_ephemeris_time.h"

#include <algorithm>
#include <array>
#include <cmath>


namespace canyon {
namespace {

constexpr std::int64_t kSecondsPerDay = 86400;
// Days from 1970-01-01 to 1980-01-06, the GPS epoch.
constexpr std::int64_t kGpsEpochUnixDays = 3657;

// Days since 1970-01-01 of a proleptic Gregorian date (the civil-from-days inverse of the usual
// era/day-of-era decomposition: 400-year eras of 146097 days, years starting in March).
std::int64_t daysFromCivil(int year, int month, int day) {
  const int y = year - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int year_of_era = static_cast<int>(y - era * 400);
  const int day_of_year = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
  const int day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;
}

bool isLeapYear(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int daysInMonth(int year, int month) {
  static constexpr std::array<int, 12> kDays = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return month == 2 && isLeapYear(year) ? 29 : kDays[month - 1];
}

bool validCalendar(const CalendarTime& c) {
  if (c.year < 1900 || c.year > 2200 || c.month < 1 || c.month > 12) return false;
  if (c.day < 1 || c.day > daysInMonth(c.year, c.month)) return false;
  if (c.hour < 0 || c.hour > 23 || c.minute < 0 || c.minute > 59) return false;
  return std::isfinite(c.second) && c.second >= 0 && c.second < 61;
}

// Nanoseconds since 1970-01-01 of the calendar fields read as a uniform time scale.
std::int64_t nanosSince1970(const CalendarTime& c) {
  const std::int64_t seconds = daysFromCivil(c.year, c.month, c.day) * kSecondsPerDay + c.hour * 3600 + c.minute * 60;
  return seconds * kNanosPerSecond + static_cast<std::int64_t>(std::llround(c.second * 1e9));
}

GpsNanos floorDiv(GpsNanos a, GpsNanos b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

GpsNanos gpsTimeFromWeekTow(int week, double tow_s) {
  return static_cast<GpsNanos>(week) * kNanosPerWeek + static_cast<GpsNanos>(std::llround(tow_s * 1e9));
}

int gpsWeekOf(GpsNanos t) { return static_cast<int>(floorDiv(t, kNanosPerWeek)); }

double gpsTowOf(GpsNanos t) {
  return static_cast<double>(t - static_cast<GpsNanos>(gpsWeekOf(t)) * kNanosPerWeek) * 1e-9;
}

GpsNanos nearestGpsTimeWithTow(GpsNanos reference, double tow_s) {
  const int week = gpsWeekOf(reference);
  GpsNanos best = gpsTimeFromWeekTow(week, tow_s);
  for (int w : {week - 1, week + 1}) {
    const GpsNanos candidate = gpsTimeFromWeekTow(w, tow_s);
    if (std::llabs(candidate - reference) < std::llabs(best - reference)) best = candidate;
  }
  return best;
}

double beidouSowOf(GpsNanos t) { return gpsTowOf(t + kBeidouMinusGpsNanos); }

GpsNanos nearestGpsTimeWithBeidouSow(GpsNanos reference, double bdt_sow_s) {
  return nearestGpsTimeWithTow(reference + kBeidouMinusGpsNanos, bdt_sow_s) - kBeidouMinusGpsNanos;
}

std::optional<GpsNanos> gpsTimeFromGpstCalendar(const CalendarTime& c) {
  if (!validCalendar(c)) return std::nullopt;
  const GpsNanos t = nanosSince1970(c) - kGpsEpochUnixDays * kSecondsPerDay * kNanosPerSecond;
  if (t < 0) return std::nullopt;
  return t;
}

std::optional<GpsNanos> gpsTimeFromUtcCalendar(const CalendarTime& c) {
  if (!validCalendar(c)) return std::nullopt;
  const std::int64_t unix_nanos = nanosSince1970(c);
  const std::int64_t unix_millis = floorDiv(unix_nanos, 1'000'000);
  const auto gps_of_millis = gpsTimeFromUnixMillis(unix_millis);  // leap seconds applied
  if (!gps_of_millis) return std::nullopt;
  return *gps_of_millis + (unix_nanos - unix_millis * 1'000'000);
}

CalendarTime gpstCalendarOf(GpsNanos t) {
  const GpsNanos unix_nanos = t + kGpsEpochUnixDays * kSecondsPerDay * kNanosPerSecond;
  std::int64_t days = floorDiv(unix_nanos, kSecondsPerDay * kNanosPerSecond);
  const GpsNanos in_day = unix_nanos - days * kSecondsPerDay * kNanosPerSecond;
  // civil-from-days, the inverse of daysFromCivil
  days += 719468;
  const std::int64_t era = (days >= 0 ? days : days - 146096) / 146097;
  const int day_of_era = static_cast<int>(days - era * 146097);
  const int year_of_era = (day_of_era - day_of_era / 1460 + day_of_era / 36524 - day_of_era / 146096) / 365;
  const int day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
  const int mp = (5 * day_of_year + 2) / 153;
  CalendarTime c;
  c.day = day_of_year - (153 * mp + 2) / 5 + 1;
  c.month = mp < 10 ? mp + 3 : mp - 9;
  c.year = static_cast<int>(year_of_era + era * 400 + (c.month <= 2 ? 1 : 0));
  const GpsNanos seconds = in_day / kNanosPerSecond;
  c.hour = static_cast<int>(seconds / 3600);
  c.minute = static_cast<int>((seconds % 3600) / 60);
  c.second = static_cast<double>(seconds % 60) + static_cast<double>(in_day % kNanosPerSecond) * 1e-9;
  return c;
}

std::optional<GpsNanos> gpsTimeFromUnixMillis(std::int64_t unix_millis) {
  constexpr std::int64_t kGpsEpochUnixSeconds = 315964800;  // 1980-01-06 00:00:00 UTC
  // UTC instants (Unix seconds) from which GPS - UTC grew by one more second: 1981-07-01 ... 2017-01-01.
  static constexpr std::array<std::int64_t, 18> kLeapSecondStarts = {
      362793600, 394329600, 425865600, 489024000, 567993600, 631152000, 662688000, 709948800, 741484800,
      773020800, 820454400, 867715200, 915148800, 1136073600, 1230768000, 1341100800, 1435708800, 1483228800};
  if (unix_millis < kGpsEpochUnixSeconds * 1000) return std::nullopt;
  const std::int64_t unix_seconds = unix_millis / 1000;
  const auto leap = std::upper_bound(kLeapSecondStarts.begin(), kLeapSecondStarts.end(), unix_seconds) -
                    kLeapSecondStarts.begin();
  return (unix_millis - kGpsEpochUnixSeconds * 1000 + leap * 1000) * 1'000'000;
}

}  // namespace canyon

#pragma once
// Time scales of broadcast navigation data, all expressed as canyon's GpsNanos (GPS time):
// GPS week and time of week; Galileo System Time (GST = GPS time; GST week 0 is GPS week 1024);
// BeiDou Time (BDT = GPS time - 14 s; BDT week 0 starts at GPS week 1356); and calendar dates
// written in GPST or in UTC (RTKLIB solution files, u-blox NAV-PVT).
#include <cstdint>
#include <optional>

#include "solver/time.h"

namespace canyon {

constexpr GpsNanos kNanosPerWeek = 604800LL * kNanosPerSecond;
constexpr GpsNanos kBeidouMinusGpsNanos = -14LL * kNanosPerSecond;  // BDT = GPST - 14 s
constexpr int kGalileoWeekOffset = 1024;  // GPS week of GST week 0
constexpr int kBeidouWeekOffset = 1356;   // GPS week of BDT week 0

// week * 604800 s + tow (seconds of week, [0, 604800)); the tow is rounded to the nanosecond.
GpsNanos gpsTimeFromWeekTow(int week, double tow_s);
int gpsWeekOf(GpsNanos t);          // floor(t / week)
double gpsTowOf(GpsNanos t);        // seconds into the GPS week

// The GPS time with time of week `tow_s` (in GPS time) that lies nearest to `reference`: resolves
// broadcast times of week (toe, toc) against the receiver's clock without relying on truncated
// week numbers.
GpsNanos nearestGpsTimeWithTow(GpsNanos reference, double tow_s);

// BeiDou seconds of week (BDT) of a GPS time, and the GPS time of a BDT time of week nearest to
// `reference`.
double beidouSowOf(GpsNanos t);
GpsNanos nearestGpsTimeWithBeidouSow(GpsNanos reference, double bdt_sow_s);

struct CalendarTime {
  int year = 1980, month = 1, day = 6;
  int hour = 0, minute = 0;
  double second = 0;  // may include a fraction
};

// Validates the fields (month 1..12, day within the month, hour 0..23, minute 0..59,
// second in [0, 61)) and converts a calendar date in GPST; nullopt before the GPS epoch.
std::optional<GpsNanos> gpsTimeFromGpstCalendar(const CalendarTime& c);
// Same for a date in UTC, with the leap seconds from 1981 to 2017 (GPS - UTC = 18 s since 2017).
std::optional<GpsNanos> gpsTimeFromUtcCalendar(const CalendarTime& c);

// The calendar date (GPST) of a GPS time, for messages and documentation.
CalendarTime gpstCalendarOf(GpsNanos t);

// GPS time of a UTC instant given as milliseconds since 1970 (leap seconds from 1981 to 2017 are
// tabulated; nullopt before the GPS epoch).
std::optional<GpsNanos> gpsTimeFromUnixMillis(std::int64_t unix_millis);

}  // namespace canyon

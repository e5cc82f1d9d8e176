#pragma once
// GPS time as integer nanoseconds since the GPS epoch (1980-01-06 00:00:00 UTC, no leap seconds).
// Every sample in canyon carries one; integer nanoseconds keep epoch matching exact.
#include <cstdint>

namespace canyon {

using GpsNanos = std::int64_t;

constexpr GpsNanos kNanosPerSecond = 1'000'000'000;
constexpr double kSecondsPerWeek = 604800.0;

inline double toSeconds(GpsNanos t) { return static_cast<double>(t) * 1e-9; }
inline GpsNanos fromSeconds(double s) { return static_cast<GpsNanos>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }
// Seconds from a to b (b - a).
inline double secondsBetween(GpsNanos a, GpsNanos b) { return static_cast<double>(b - a) * 1e-9; }

}  // namespace canyon

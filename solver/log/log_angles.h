#pragma once
// Angles are degrees in a log and radians in memory. A plain double conversion does not round-trip
// (degrees -> radians maps onto only about one radian value in 40), so both directions go through
// long double, and the writer checks that the text it emits reads back to the same radians.
#include <string>

namespace canyon {

// The conversion the reader applies to a degree field.
double radiansFromLogDegrees(long double degrees);

// Shortest text for `radians` in degrees that radiansFromLogDegrees() turns back into exactly
// `radians` (a short form such as "45" when one exists). `radians` must be finite.
std::string logDegreesText(double radians);

}  // namespace canyon

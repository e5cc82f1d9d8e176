#include "solver/gnss/gnss_ephemeris.h"

#include <fmt/format.h>

#include <cmath>

#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {

std::string describeEphemeris(const BroadcastEphemeris& e) {
  const CalendarTime c = gpstCalendarOf(e.toe);
  return fmt::format("{}{:02d} toe {:04d}-{:02d}-{:02d} {:02d}:{:02d}:{:02.0f} GPST issue {}", systemLetter(e.system),
                     e.prn, c.year, c.month, c.day, c.hour, c.minute, std::floor(c.second), e.iode);
}

}  // namespace canyon

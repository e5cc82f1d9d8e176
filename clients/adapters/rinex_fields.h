#pragma once
// Fixed-column fields of RINEX 3 lines (RINEX 3.05, section 5 and appendix A): a field is the
// characters at [start, start + width), blanks around it ignored; a line shorter than the field
// leaves it blank. Numbers may use Fortran's D exponent. Each parser gives the value or the
// Refusal saying why the field is bad.
#include <string>
#include <string_view>

#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/or_refusal.h"

namespace canyon {

// The field, without surrounding blanks ("" when the line ends before it).
std::string_view rinexField(std::string_view line, std::size_t start, std::size_t width);

// A finite number (1.5, -.2D+01, 3E-9); refused for a blank or malformed field.
OrRefusal<double> parseRinexNumber(std::string_view field);
// A whole number.
OrRefusal<int> parseRinexInt(std::string_view field);

// "yyyy mm dd hh mm ss..." as written in RINEX 3 epoch and navigation lines, read from fixed
// columns: year at `at` (4 digits), then month, day, hour, minute (2 digits each, one blank
// apart), then the seconds field of `second_width` characters. The calendar is checked.
OrRefusal<CalendarTime> parseRinexCalendar(std::string_view line, std::size_t at, std::size_t second_width);

}  // namespace canyon

#pragma once
// What RINEX 3 observation and navigation headers share: every header line carries its label in
// columns 61-80, the first line is "RINEX VERSION / TYPE" and the last "END OF HEADER". canyon
// reads versions 3.00 to 3.05: their column layouts are the ones the readers implement (RINEX 2
// puts several satellites on one line; RINEX 4 navigation files hold other message types).
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/log/line_source.h"
#include "solver/log/log_issue.h"
#include "solver/or_refusal.h"

namespace canyon {

constexpr double kRinexMinVersion = 3.0;
constexpr double kRinexMaxVersion = 3.05;

// Label of a header line (columns 61-80, blanks trimmed).
std::string_view rinexHeaderLabel(std::string_view line);

struct RinexVersionLine {
  double version = 0;
  char file_type = ' ';  // 'O' observation, 'N' navigation
  char system = ' ';     // 'G', 'R', 'E', 'C', 'M' (mixed), ...
};

// Parses and checks the first header line: the label, a version within [3.00, 3.05] and the
// expected file type; refused otherwise.
OrRefusal<RinexVersionLine> parseRinexVersionLine(std::string_view line, char expected_type);

// Reads a header from `lines`: checks its first line, hands each later line and its label to
// `on_line`, and stops after END OF HEADER. nullopt when the header is bad (empty file, bad first
// line, no END OF HEADER), with the reason added to *issues as an error of `source`.
std::optional<RinexVersionLine> readRinexHeader(
    LineSource& lines, char expected_type, const std::string& source, std::vector<LogIssue>* issues,
    const std::function<void(std::string_view line, std::string_view label)>& on_line);

}  // namespace canyon

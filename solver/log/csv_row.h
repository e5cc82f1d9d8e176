#pragma once
// One row of a comma-separated file as spreadsheets write it (RFC 4180 on a single line): cells
// separated by commas; a cell holding a comma or a double quote is enclosed in double quotes, with
// each inner quote doubled. Line breaks inside cells are not supported (a recording never needs one).
// The one CSV row splitter: recordings (CsvTableReader), the GSDC Android files and IMU CSV logs.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace canyon {

// Splits `line` into `cells` (unquoted). Returns why the line is not a valid row (an unclosed
// quote, text after a closing quote), or nullopt.
std::optional<std::string> splitCsvRow(std::string_view line, std::vector<std::string>& cells);

// The cell as it must be written: quoted when it holds a comma or a quote. Throws
// std::invalid_argument for text with a line break (it would end the row).
std::string csvCell(std::string_view text);

}  // namespace canyon

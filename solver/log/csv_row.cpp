#include "solver/log/csv_row.h"

#include <fmt/format.h>

#include <stdexcept>

namespace canyon {

std::optional<std::string> splitCsvRow(std::string_view line, std::vector<std::string>& cells) {
  cells.clear();
  std::size_t i = 0;
  for (;;) {
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      const std::size_t opened = i + 1;  // 1-based column of the opening quote
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cell += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        cell += line[i++];
      }
      if (!closed) return fmt::format("the quote opened at column {} is not closed", opened);
      if (i < line.size() && line[i] != ',')
        return fmt::format("text after the closing quote at column {} (expected a comma)", i);
    } else {
      const std::size_t comma = line.find(',', i);
      const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
      cell.assign(line.substr(i, end - i));
      if (cell.find('"') != std::string::npos)
        return fmt::format("a quote inside the unquoted cell at column {}", i + 1);
      i = end;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) return std::nullopt;
    ++i;  // the comma; a trailing comma leaves one more (empty) cell
    if (i == line.size()) {
      cells.emplace_back();
      return std::nullopt;
    }
  }
}

std::string csvCell(std::string_view text) {
  if (text.find_first_of("\r\n") != std::string_view::npos)
    throw std::invalid_argument("a CSV cell cannot hold a line break");
  if (text.find_first_of(",\"") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace canyon

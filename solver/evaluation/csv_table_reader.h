#pragma once
// Reads a CSV table with a header line, row by row, converting cells by column name. The header
// must hold every required column, may hold the optional ones, and nothing else (a misspelt
// column is an error, not silently missing data). Every failure throws RecordingError with the
// source name, the 1-based line and, for a cell, the column. Blank lines are skipped; "\r\n"
// endings and a leading UTF-8 byte order mark (spreadsheet exports) are accepted.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <istream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "solver/log/line_source.h"

namespace canyon {

class RecordingError : public std::runtime_error {
 public:
  // line 0: the file as a whole (missing, unreadable, empty).
  RecordingError(std::string file, int line, std::string reason);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string reason_;
};

class CsvTableReader {
 public:
  // Reads and checks the header line. `in` must outlive the reader.
  CsvTableReader(std::istream& in, std::string source_name, const std::vector<std::string_view>& required,
                 const std::vector<std::string_view>& optional, std::size_t max_line_bytes);

  bool next();  // moves to the next row; false at the end of the input

  // The raw cell of `column` ("" when empty, or an optional column the header does not have).
  std::string_view cell(std::string_view column) const;

  std::string text(std::string_view column) const;  // not empty
  double real(std::string_view column) const;       // a finite number
  std::optional<double> optionalReal(std::string_view column) const;  // empty or a finite number
  std::int64_t integer(std::string_view column, std::int64_t lowest) const;
  std::optional<std::int64_t> optionalInteger(std::string_view column, std::int64_t lowest) const;
  std::optional<std::uint64_t> optionalCount(std::string_view column) const;  // empty or 0..2^64-1
  // True when every column of the group has a value, false when none has; a partly filled group
  // (half a vector) is an error.
  bool group(std::initializer_list<std::string_view> columns) const;

  [[noreturn]] void fail(const std::string& why) const;
  [[noreturn]] void failAt(std::string_view column, const std::string& why) const;

 private:
  bool nextLine();
  void readHeader(const std::vector<std::string_view>& required, const std::vector<std::string_view>& optional);

  LineSource lines_;
  std::string source_;
  std::map<std::string, std::size_t, std::less<>> index_;
  std::size_t header_size_ = 0;
  std::vector<std::string> cells_;
};

}  // namespace canyon

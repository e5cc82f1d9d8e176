#include "solver/evaluation/csv_table_reader.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "solver/log/csv_row.h"
#include "solver/log/log_fields.h"

namespace canyon {
namespace {

template <typename T>
bool parseWhole(std::string_view c, T& v) {
  const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
  return ec == std::errc() && end == c.data() + c.size();
}

}  // namespace

RecordingError::RecordingError(std::string file, int line, std::string reason)
    : std::runtime_error(line > 0 ? fmt::format("{}:{}: {}", file, line, reason) : fmt::format("{}: {}", file, reason)),
      file_(std::move(file)),
      line_(line),
      reason_(std::move(reason)) {}

CsvTableReader::CsvTableReader(std::istream& in, std::string source_name, const std::vector<std::string_view>& required,
                               const std::vector<std::string_view>& optional, std::size_t max_line_bytes)
    : lines_(in, max_line_bytes), source_(std::move(source_name)) {
  if (!nextLine()) throw RecordingError(source_, 0, "empty file: the header line is missing");
  readHeader(required, optional);
}

bool CsvTableReader::nextLine() {
  const LineSource::Status s = lines_.next();
  if (s == LineSource::Status::TooLong) fail("line too long");
  if (s == LineSource::Status::End) {
    if (lines_.readFailed()) throw RecordingError(source_, lines_.lineNumber(), "read error");
    return false;
  }
  return true;
}

void CsvTableReader::readHeader(const std::vector<std::string_view>& required,
                                const std::vector<std::string_view>& optional) {
  if (auto why = splitCsvRow(lines_.line(), cells_)) fail("header: " + *why);
  if (!cells_.empty() && cells_[0].rfind("\xEF\xBB\xBF", 0) == 0) cells_[0].erase(0, 3);
  auto known = [&](std::string_view name) {
    for (const auto* list : {&required, &optional})
      for (std::string_view c : *list)
        if (c == name) return true;
    return false;
  };
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    const std::string& name = cells_[i];
    if (!known(name)) fail(fmt::format("header: unknown column {}", quoteField(name)));
    if (!index_.emplace(name, i).second) fail(fmt::format("header: column {} appears twice", name));
  }
  for (std::string_view c : required)
    if (!index_.count(c)) fail(fmt::format("header: column {} is missing", c));
  header_size_ = cells_.size();
}

bool CsvTableReader::next() {
  for (;;) {
    if (!nextLine()) return false;
    if (lines_.line().find_first_not_of(" \t") == std::string_view::npos) continue;
    if (auto why = splitCsvRow(lines_.line(), cells_)) fail(*why);
    if (cells_.size() != header_size_) fail(fmt::format("{} cells, the header has {}", cells_.size(), header_size_));
    return true;
  }
}

std::string_view CsvTableReader::cell(std::string_view column) const {
  const auto it = index_.find(column);
  return it == index_.end() ? std::string_view() : std::string_view(cells_[it->second]);
}

void CsvTableReader::fail(const std::string& why) const { throw RecordingError(source_, lines_.lineNumber(), why); }

void CsvTableReader::failAt(std::string_view column, const std::string& why) const {
  fail(fmt::format("column {}: {}", column, why));
}

std::string CsvTableReader::text(std::string_view column) const {
  const std::string_view c = cell(column);
  if (c.empty()) failAt(column, "empty");
  return std::string(c);
}

std::optional<double> CsvTableReader::optionalReal(std::string_view column) const {
  const std::string_view c = cell(column);
  if (c.empty()) return std::nullopt;
  double v = 0;
  if (!parseWhole(c, v) || !std::isfinite(v)) failAt(column, fmt::format("{} is not a finite number", quoteField(c)));
  return v;
}

double CsvTableReader::real(std::string_view column) const {
  if (cell(column).empty()) failAt(column, "empty (a number is required)");
  return *optionalReal(column);
}

std::optional<std::int64_t> CsvTableReader::optionalInteger(std::string_view column, std::int64_t lowest) const {
  const std::string_view c = cell(column);
  if (c.empty()) return std::nullopt;
  std::int64_t v = 0;
  if (!parseWhole(c, v)) failAt(column, fmt::format("{} is not a whole number in range", quoteField(c)));
  if (v < lowest) failAt(column, fmt::format("{} is below {}", v, lowest));
  return v;
}

std::int64_t CsvTableReader::integer(std::string_view column, std::int64_t lowest) const {
  if (cell(column).empty()) failAt(column, "empty (a whole number is required)");
  return *optionalInteger(column, lowest);
}

std::optional<std::uint64_t> CsvTableReader::optionalCount(std::string_view column) const {
  const std::string_view c = cell(column);
  if (c.empty()) return std::nullopt;
  std::uint64_t v = 0;
  if (!parseWhole(c, v)) failAt(column, fmt::format("{} is not a count (a whole number >= 0)", quoteField(c)));
  return v;
}

bool CsvTableReader::group(std::initializer_list<std::string_view> columns) const {
  std::size_t present = 0;
  for (std::string_view c : columns) present += cell(c).empty() ? 0 : 1;
  if (present != 0 && present != columns.size()) {
    std::string names;
    for (std::string_view c : columns) names += (names.empty() ? "" : ", ") + std::string(c);
    fail(fmt::format("columns {}: all or none must be given", names));
  }
  return present != 0;
}

}  // namespace canyon

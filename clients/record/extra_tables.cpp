#include "clients/record/extra_tables.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "idl/bounded_string.h"
#include "idl/codes.h"
#include "solver/log/csv_row.h"

namespace canyon {
namespace {

std::string joinRow(const std::vector<std::string>& cells) {
  std::string row;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) row += ',';
    row += csvCell(cells[i]);
  }
  return row + "\n";
}

std::string number(double v) { return fmt::format("{}", v); }

std::string estimatorCell(std::uint8_t code) {
  const auto e = wire::estimatorFromCode(code);
  if (!e) throw std::invalid_argument(fmt::format("unknown estimator code {}", code));
  return std::string(wire::estimatorName(*e));
}

}  // namespace

const std::vector<std::string>& smoothedWindowColumns() {
  static const std::vector<std::string> columns = {
      "vehicle_id", "estimator", "snapshot_time_ns", "snapshot_seq", "window_s", "total_states", "index",
      "time_ns", "x", "y", "z", "vx", "vy", "vz", "var_x", "var_y", "var_z", "clock_gps_m", "clock_glonass_m",
      "clock_galileo_m", "clock_beidou_m", "clock_drift_mps"};
  return columns;
}

const std::vector<std::string>& diagnosticColumns() {
  static const std::vector<std::string> columns = {"vehicle_id", "time_ns", "seq", "topic", "sample_seq", "code",
                                                   "reason"};
  return columns;
}

CsvTableFile::CsvTableFile(const std::string& path, const std::vector<std::string>& columns, RecordingMode mode)
    : path_(path), columns_(columns.size()) {
  namespace fs = std::filesystem;
  const std::string header = joinRow(columns);
  const bool exists = fs::exists(path_);
  if (exists && mode == RecordingMode::New)
    throw std::runtime_error(fmt::format("{}: already exists; use --append or --replace", path_));
  bool write_header = true;
  if (exists && mode == RecordingMode::Append) {
    cutPartialLastLine(path_);
    std::ifstream in(path_, std::ios::binary);
    std::string first;
    std::getline(in, first);
    if (!first.empty() && first.back() == '\r') first.pop_back();
    if (!first.empty()) {
      if (first + "\n" != header)
        throw std::runtime_error(fmt::format("{}: its header is not the one this version writes; cannot append",
                                             path_));
      write_header = false;
    }
  }
  out_.open(path_, std::ios::binary | (write_header ? std::ios::trunc : std::ios::app));
  if (!out_) throw std::runtime_error(fmt::format("{}: cannot open for writing", path_));
  if (write_header) out_ << header << std::flush;
  if (!out_) throw std::runtime_error(fmt::format("{}: write failed", path_));
}

void CsvTableFile::writeRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_)
    throw std::logic_error(fmt::format("{}: row of {} cells for {} columns", path_, cells.size(), columns_));
  out_ << joinRow(cells) << std::flush;
  if (!out_) throw std::runtime_error(fmt::format("{}: write failed (disk full or removed?)", path_));
}

std::size_t writeSmoothedWindow(CsvTableFile& table, const canyon_v1_SmoothedWindow& s) {
  const std::string vehicle(boundedView(s.vehicle_id));
  const std::string estimator = estimatorCell(s.estimator);
  const std::string window = s.batch ? "-1" : number(s.window_s);
  for (std::uint32_t i = 0; i < s.states._length; ++i) {
    const canyon_v1_WindowState& w = s.states._buffer[i];
    std::vector<std::string> cells = {vehicle, estimator, std::to_string(s.time_ns), std::to_string(s.seq), window,
                                      std::to_string(s.total_states), std::to_string(i), std::to_string(w.time_ns)};
    for (double v : w.position) cells.push_back(number(v));
    for (double v : w.velocity) cells.push_back(number(v));
    for (double v : w.position_variance) cells.push_back(number(v));
    for (int k = 0; k < canyon_v1_NUM_SYSTEMS; ++k)
      cells.push_back((w.clock_mask & (1u << k)) ? number(w.clock_bias_m[k]) : std::string());
    cells.push_back(w.clock_mask ? number(w.clock_drift_mps) : std::string());
    table.writeRow(cells);
  }
  return s.states._length;
}

void writeDiagnostic(CsvTableFile& table, const canyon_v1_Diagnostic& s) {
  std::string reason(boundedView(s.reason));
  for (char& c : reason)
    if (c == '\n' || c == '\r') c = ' ';  // a cell cannot hold a line break
  table.writeRow({std::string(boundedView(s.vehicle_id)), std::to_string(s.time_ns), std::to_string(s.seq),
                  std::string(boundedView(s.topic)), std::to_string(s.sample_seq), std::to_string(s.code), reason});
}

}  // namespace canyon

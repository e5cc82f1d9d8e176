#include "solver/evaluation/recording_writer.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "solver/geodesy.h"
#include "solver/log/csv_row.h"

namespace canyon {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

// Cells of one row, joined by commas. fmt's "{}" gives the shortest text that reads back to the
// same double, which is what makes the round trip exact.
class RowText {
 public:
  RowText& text(std::string_view s) { return raw(csvCell(s)); }
  RowText& number(double v) { return raw(fmt::format("{}", v)); }
  RowText& integer(long long v) { return raw(fmt::format("{}", v)); }
  template <typename T>
  RowText& optional(const std::optional<T>& v) {
    return raw(v ? fmt::format("{}", *v) : std::string());
  }
  std::string finish() { return row_ + "\n"; }

 private:
  RowText& raw(const std::string& cell) {
    if (!first_) row_ += ',';
    first_ = false;
    row_ += cell;
    return *this;
  }
  std::string row_;
  bool first_ = true;
};

std::string header(const std::vector<std::string_view>& columns) {
  RowText row;
  for (std::string_view c : columns) row.text(c);
  return row.finish();
}

std::string residualSystem(const RecordedResidual& r) {
  return r.system ? std::string(1, systemLetter(*r.system)) : std::string("L");
}

}  // namespace

RecordingWriter::RecordingWriter(std::string directory, RecordingWriterOptions options)
    : directory_(std::move(directory)), options_(options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (ec || !fs::is_directory(directory_))
    throw std::runtime_error(fmt::format("{}: cannot create the recording directory ({})", directory_,
                                         ec ? ec.message() : "a file of that name is in the way"));
  if (!options_.replace_existing) {
    for (std::string_view file : {kEstimatesFile, kResidualsFile, kStatusFile}) {
      const fs::path path = fs::path(directory_) / file;
      if (fs::exists(path))
        throw std::runtime_error(fmt::format("{}: a recording is already there; remove it or choose another "
                                             "directory", path.string()));
    }
  }
  open(estimates_, kEstimatesFile, estimateColumns());
  open(residuals_, kResidualsFile, residualColumns());
  open(status_, kStatusFile, statusColumns());
}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() called explicitly does.
  }
}

void RecordingWriter::open(Table& table, std::string_view file, const std::vector<std::string_view>& columns) {
  table.path = (std::filesystem::path(directory_) / file).string();
  table.out.open(table.path, std::ios::binary | std::ios::trunc);
  if (!table.out)
    throw std::runtime_error(fmt::format("{}: cannot open for writing ({})", table.path, std::strerror(errno)));
  table.out << header(columns);
  check(table);
}

void RecordingWriter::check(Table& table) {
  if (!table.out) throw std::runtime_error(fmt::format("{}: write failed (disk full or removed?)", table.path));
}

void RecordingWriter::emit(Table& table, const std::string& row) {
  if (closed_) throw std::logic_error(fmt::format("{}: the recording was closed", table.path));
  table.out << row;
  if (options_.flush_every_row) table.out.flush();
  check(table);
}

void RecordingWriter::write(const RecordedEstimate& e) {
  if (auto why = problemWith(e)) throw std::invalid_argument(fmt::format("{}: refused row: {}", estimates_.path, *why));
  const Geodetic g = e.geodetic ? *e.geodetic : ecefToGeodetic(e.position);
  RowText row;
  row.text(e.vehicle_id).text(estimatorName(e.estimator)).text(estimateRowKindName(e.kind)).integer(e.time);
  for (int i = 0; i < 3; ++i) row.number(e.position[i]);
  for (int i = 0; i < 3; ++i) row.optional(e.velocity ? std::optional<double>((*e.velocity)[i]) : std::nullopt);
  row.number(g.latitude * kDegreesPerRadian).number(g.longitude * kDegreesPerRadian).number(g.height);
  for (const auto& c : e.clock) row.optional(c);
  row.optional(e.clock_drift);
  static constexpr int kUpper[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (const auto& [i, j] : kUpper)
    row.optional(e.position_covariance ? std::optional<double>((*e.position_covariance)(i, j)) : std::nullopt);
  row.number(windowToFile(e.window));
  for (const auto& c : attitudeCells(e)) row.optional(c);
  row.integer(e.adaptive_window ? 1 : 0);
  row.optional(e.degraded_reasons);
  emit(estimates_, row.finish());
}

void RecordingWriter::write(const RecordedResidual& r) {
  if (auto why = problemWith(r)) throw std::invalid_argument(fmt::format("{}: refused row: {}", residuals_.path, *why));
  RowText row;
  row.text(r.vehicle_id).text(estimatorName(r.estimator)).integer(r.time).text(residualSystem(r)).integer(r.prn);
  row.number(r.residual).optional(r.sigma).optional(r.weight);
  emit(residuals_, row.finish());
}

void RecordingWriter::write(const RecordedStatus& s) {
  if (auto why = problemWith(s)) throw std::invalid_argument(fmt::format("{}: refused row: {}", status_.path, *why));
  RowText row;
  row.text(s.vehicle_id).integer(s.time).text(estimatorName(s.estimator)).number(windowToFile(s.window));
  row.optional(s.states).optional(s.factors).optional(s.received_imu).optional(s.received_gnss);
  row.optional(s.received_fix).optional(s.rejected).optional(s.latency_p50_us).optional(s.latency_p99_us);
  row.optional(s.memory_bytes).optional(s.processing_s);
  emit(status_, row.finish());
}

void RecordingWriter::write(const Recording& recording) {
  for (const RecordedEstimate& e : recording.estimates) write(e);
  for (const RecordedResidual& r : recording.residuals) write(r);
  for (const RecordedStatus& s : recording.status) write(s);
}

void RecordingWriter::flush() {
  if (closed_) return;
  for (Table* t : {&estimates_, &residuals_, &status_}) {
    t->out.flush();
    check(*t);
  }
}

void RecordingWriter::close() {
  if (closed_) return;
  flush();
  closed_ = true;
  for (Table* t : {&estimates_, &residuals_, &status_}) {
    t->out.close();
    check(*t);
  }
}

}  // namespace canyon

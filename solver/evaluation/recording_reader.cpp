#include "solver/evaluation/recording_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "solver/log/log_fields.h"

namespace canyon {
namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;

std::vector<std::string_view> optionalColumns(std::string_view table_file, const std::vector<std::string_view>& all) {
  std::vector<std::string_view> out;
  for (std::string_view c : all)
    if (isOptionalColumn(table_file, c)) out.push_back(c);
  return out;
}

std::vector<std::string_view> requiredColumns(std::string_view table_file, const std::vector<std::string_view>& all) {
  std::vector<std::string_view> out;
  for (std::string_view c : all)
    if (!isOptionalColumn(table_file, c)) out.push_back(c);
  return out;
}

EstimatorKind estimatorCell(const CsvTableReader& t) {
  const std::string_view c = t.cell("estimator");
  const auto k = parseEstimatorKind(c);
  if (!k) t.failAt("estimator", fmt::format("{} is not ekf-lc, ekf-tc, fgo-lc or fgo-tc", quoteField(c)));
  return *k;
}

// -1 is batch; a filter has no window, whatever seconds the cell holds.
std::optional<Window> windowCell(const CsvTableReader& t, EstimatorKind estimator) {
  const double w = t.real("window_s");
  if (!(w >= 0 || w == -1)) t.failAt("window_s", fmt::format("{} is neither seconds >= 0 nor -1 (batch)", w));
  if (!isFactorGraph(estimator)) return std::nullopt;
  return w == -1 ? Window::batch() : Window::ofSeconds(w);
}

std::optional<Vec3> vectorCells(const CsvTableReader& t, std::string_view x, std::string_view y, std::string_view z) {
  if (!t.group({x, y, z})) return std::nullopt;
  return Vec3(t.real(x), t.real(y), t.real(z));
}

// The strapdown columns: the quaternion and the gyro bias come together; angles and variances
// may be empty.
std::optional<RecordedAttitude> attitudeCells(const CsvTableReader& t) {
  const bool has_q = t.group({"qw", "qx", "qy", "qz"});
  const auto bias = vectorCells(t, "bgx", "bgy", "bgz");
  const auto angles = vectorCells(t, "roll_deg", "pitch_deg", "yaw_deg");
  const auto attitude_variance = vectorCells(t, "att_var_x", "att_var_y", "att_var_z");
  const auto bias_variance = vectorCells(t, "bg_var_x", "bg_var_y", "bg_var_z");
  if (!has_q) {
    if (bias || angles || attitude_variance || bias_variance)
      t.fail("attitude columns without an attitude: qw, qx, qy, qz are empty");
    return std::nullopt;
  }
  if (!bias) t.fail("an attitude (qw, qx, qy, qz) without its gyro bias: bgx, bgy, bgz are empty");
  RecordedAttitude a;
  a.body_to_ecef = Eigen::Quaterniond(t.real("qw"), t.real("qx"), t.real("qy"), t.real("qz"));
  if (angles) a.roll_pitch_yaw = *angles * kRadiansPerDegree;
  a.attitude_variance = attitude_variance;
  a.gyro_bias = *bias;
  a.gyro_bias_variance = bias_variance;
  return a;
}

template <typename Row>
void checkRow(const CsvTableReader& t, const Row& row) {
  if (auto why = problemWith(row)) t.fail(*why);
}

RecordedEstimate estimateRow(const CsvTableReader& t) {
  RecordedEstimate e;
  e.vehicle_id = t.text("vehicle_id");
  e.estimator = estimatorCell(t);
  const std::string_view kind = t.cell("kind");
  const auto k = parseEstimateRowKind(kind);
  if (!k) t.failAt("kind", fmt::format("{} is not realtime or final", quoteField(kind)));
  e.kind = *k;
  e.time = t.integer("time_ns", 0);
  e.position = Vec3(t.real("x"), t.real("y"), t.real("z"));
  e.velocity = vectorCells(t, "vx", "vy", "vz");
  if (const auto g = vectorCells(t, "latitude_deg", "longitude_deg", "height_m"))
    e.geodetic = Geodetic{(*g)[0] * kRadiansPerDegree, (*g)[1] * kRadiansPerDegree, (*g)[2]};
  static constexpr std::string_view kClocks[kNumSystems] = {"clock_gps_m", "clock_glonass_m", "clock_galileo_m",
                                                            "clock_beidou_m"};
  for (int s = 0; s < kNumSystems; ++s) e.clock[s] = t.optionalReal(kClocks[s]);
  e.clock_drift = t.optionalReal("clock_drift_mps");
  if (t.group({"cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz", "cov_zz"})) {
    Mat3 c;
    c << t.real("cov_xx"), t.real("cov_xy"), t.real("cov_xz"),  //
        t.real("cov_xy"), t.real("cov_yy"), t.real("cov_yz"),   //
        t.real("cov_xz"), t.real("cov_yz"), t.real("cov_zz");
    e.position_covariance = c;
  }
  e.window = windowCell(t, e.estimator);
  e.attitude = attitudeCells(t);
  // 1: the adaptive policy chose the window; empty or absent (older recordings): 0.
  const std::optional<std::uint64_t> adaptive = t.optionalCount("adaptive_window");
  if (adaptive && *adaptive > 1) t.failAt("adaptive_window", fmt::format("{} is neither 0 nor 1", *adaptive));
  e.adaptive_window = adaptive.value_or(0) == 1;
  if (const auto d = t.optionalInteger("degraded_reasons", 0)) {
    if (*d > std::numeric_limits<std::uint32_t>::max()) t.failAt("degraded_reasons", "is larger than 32 bits");
    e.degraded_reasons = static_cast<std::uint32_t>(*d);
  }
  checkRow(t, e);
  return e;
}

RecordedResidual residualRow(const CsvTableReader& t) {
  RecordedResidual r;
  r.vehicle_id = t.text("vehicle_id");
  r.estimator = estimatorCell(t);
  r.time = t.integer("time_ns", 0);
  const std::string_view system = t.cell("system");
  if (system != "L") {
    const auto s = system.size() == 1 ? systemFromLetter(system[0]) : std::nullopt;
    if (!s) t.failAt("system", fmt::format("{} is not G, R, E, C or L", quoteField(system)));
    r.system = s;
  }
  const std::int64_t prn = t.integer("prn", 0);
  if (prn > 255) t.failAt("prn", fmt::format("{} is above 255", prn));
  r.prn = static_cast<int>(prn);
  r.residual = t.real("residual_m");
  r.sigma = t.optionalReal("sigma_m");
  r.weight = t.optionalReal("weight");
  checkRow(t, r);
  return r;
}

RecordedStatus statusRow(const CsvTableReader& t) {
  RecordedStatus s;
  s.vehicle_id = t.text("vehicle_id");
  s.time = t.integer("time_ns", 0);
  s.estimator = estimatorCell(t);
  s.window = windowCell(t, s.estimator);
  s.states = t.optionalCount("states");
  s.factors = t.optionalCount("factors");
  s.received_imu = t.optionalCount("received_imu");
  s.received_gnss = t.optionalCount("received_gnss");
  s.received_fix = t.optionalCount("received_fix");
  s.rejected = t.optionalCount("rejected");
  s.latency_p50_us = t.optionalReal("latency_p50_us");
  s.latency_p99_us = t.optionalReal("latency_p99_us");
  s.memory_bytes = t.optionalCount("memory_bytes");
  s.processing_s = t.optionalReal("processing_s");
  checkRow(t, s);
  return s;
}

template <typename Row, typename Parse>
std::vector<Row> readTable(std::istream& in, const std::string& source_name, std::string_view table_file,
                           const std::vector<std::string_view>& columns, const RecordingReaderOptions& options,
                           Parse parse) {
  CsvTableReader table(in, source_name, requiredColumns(table_file, columns), optionalColumns(table_file, columns),
                       options.max_line_bytes);
  std::vector<Row> rows;
  while (table.next()) rows.push_back(parse(table));
  return rows;
}

template <typename Row, typename Parse>
std::vector<Row> readTableFile(const std::string& directory, std::string_view table_file,
                               const std::vector<std::string_view>& columns, const RecordingReaderOptions& options,
                               Parse parse) {
  const std::string path = (std::filesystem::path(directory) / table_file).string();
  if (!std::filesystem::is_regular_file(path))
    throw RecordingError(path, 0, "missing (a recording directory holds estimates.csv, residuals.csv, status.csv)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordingError(path, 0, "cannot be opened for reading");
  return readTable<Row>(in, path, table_file, columns, options, parse);
}

}  // namespace

std::vector<RecordedEstimate> readEstimates(std::istream& in, const std::string& source_name,
                                            const RecordingReaderOptions& options) {
  return readTable<RecordedEstimate>(in, source_name, kEstimatesFile, estimateColumns(), options, estimateRow);
}

std::vector<RecordedResidual> readResiduals(std::istream& in, const std::string& source_name,
                                            const RecordingReaderOptions& options) {
  return readTable<RecordedResidual>(in, source_name, kResidualsFile, residualColumns(), options, residualRow);
}

std::vector<RecordedStatus> readStatus(std::istream& in, const std::string& source_name,
                                       const RecordingReaderOptions& options) {
  return readTable<RecordedStatus>(in, source_name, kStatusFile, statusColumns(), options, statusRow);
}

Recording readRecording(const std::string& directory, const RecordingReaderOptions& options) {
  if (!std::filesystem::exists(directory)) throw RecordingError(directory, 0, "no such recording directory");
  if (!std::filesystem::is_directory(directory))
    throw RecordingError(directory, 0, "not a directory (a recording is a directory of CSV tables)");
  Recording r;
  r.estimates = readTableFile<RecordedEstimate>(directory, kEstimatesFile, estimateColumns(), options, estimateRow);
  r.residuals = readTableFile<RecordedResidual>(directory, kResidualsFile, residualColumns(), options, residualRow);
  r.status = readTableFile<RecordedStatus>(directory, kStatusFile, statusColumns(), options, statusRow);
  return r;
}

}  // namespace canyon

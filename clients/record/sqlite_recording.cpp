#include "clients/record/sqlite_recording.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <stdexcept>

namespace canyon {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

constexpr char kSchema[] = R"sql(
CREATE TABLE IF NOT EXISTS estimates (
  vehicle_id TEXT NOT NULL, estimator TEXT NOT NULL, kind TEXT NOT NULL, time_ns INTEGER NOT NULL,
  x REAL NOT NULL, y REAL NOT NULL, z REAL NOT NULL, vx REAL, vy REAL, vz REAL,
  latitude_deg REAL, longitude_deg REAL, height_m REAL,
  clock_gps_m REAL, clock_glonass_m REAL, clock_galileo_m REAL, clock_beidou_m REAL, clock_drift_mps REAL,
  cov_xx REAL, cov_xy REAL, cov_xz REAL, cov_yy REAL, cov_yz REAL, cov_zz REAL, window_s REAL NOT NULL,
  qw REAL, qx REAL, qy REAL, qz REAL, roll_deg REAL, pitch_deg REAL, yaw_deg REAL,
  att_var_x REAL, att_var_y REAL, att_var_z REAL, bgx REAL, bgy REAL, bgz REAL,
  bg_var_x REAL, bg_var_y REAL, bg_var_z REAL, adaptive_window INTEGER, degraded_reasons INTEGER);
CREATE UNIQUE INDEX IF NOT EXISTS estimates_identity ON estimates (vehicle_id, estimator, kind, time_ns);
CREATE TABLE IF NOT EXISTS residuals (
  vehicle_id TEXT NOT NULL, estimator TEXT NOT NULL, time_ns INTEGER NOT NULL, system TEXT NOT NULL,
  prn INTEGER NOT NULL, residual_m REAL NOT NULL, sigma_m REAL, weight REAL);
CREATE UNIQUE INDEX IF NOT EXISTS residuals_identity ON residuals (vehicle_id, estimator, time_ns, system, prn);
CREATE TABLE IF NOT EXISTS status (
  vehicle_id TEXT NOT NULL, time_ns INTEGER NOT NULL, estimator TEXT NOT NULL, window_s REAL NOT NULL,
  states INTEGER, factors INTEGER, received_imu INTEGER, received_gnss INTEGER, received_fix INTEGER,
  rejected INTEGER, latency_p50_us REAL, latency_p99_us REAL, memory_bytes INTEGER, processing_s REAL);
CREATE UNIQUE INDEX IF NOT EXISTS status_identity ON status
  (vehicle_id, estimator, time_ns, received_imu, received_gnss, received_fix, rejected);
)sql";

std::string joined(const std::vector<std::string_view>& columns, bool as_placeholders) {
  std::string out;
  for (std::string_view c : columns) out += (out.empty() ? "" : ",") + (as_placeholders ? std::string("?") : std::string(c));
  return out;
}

// A database an older canyon-record wrote lacks the columns added since (the attitude,
// adaptive_window, degraded_reasons): add them,
// empty (NULL) in the old rows, so that --append continues it.
void addMissingEstimateColumns(SqliteDatabase& db) {
  std::set<std::string> present;
  SqliteStatement info(db, "PRAGMA table_info(estimates)");
  while (info.step()) present.insert(info.columnText(1));
  for (std::string_view c : estimateColumns())
    if (!present.count(std::string(c))) {
      const char* type = c == "adaptive_window" ? "INTEGER" : "REAL";
      db.exec(fmt::format("ALTER TABLE estimates ADD COLUMN {} {}", c, type).c_str());
    }
}

}  // namespace

SqliteRecording::SqliteRecording(const std::string& path, RecordingMode mode) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path_)) {
    if (mode == RecordingMode::New)
      throw std::runtime_error(fmt::format("{}: already exists; use --append to continue it or --replace to start "
                                           "over", path_));
    if (mode == RecordingMode::Replace && !fs::remove(path_, ec))
      throw std::runtime_error(fmt::format("{}: cannot remove it ({})", path_, ec.message()));
  }
  db_ = std::make_unique<SqliteDatabase>(path_, true);
  db_->exec(kSchema);
  addMissingEstimateColumns(*db_);
  insert_estimate_ = SqliteStatement(
      *db_, fmt::format("INSERT OR IGNORE INTO estimates ({}) VALUES ({})", joined(estimateColumns(), false),
                        joined(estimateColumns(), true))
                .c_str());
  insert_residual_ = SqliteStatement(*db_, "INSERT OR IGNORE INTO residuals VALUES (?,?,?,?,?,?,?,?)");
  insert_status_ = SqliteStatement(*db_, "INSERT OR IGNORE INTO status VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
}

SqliteRecording::~SqliteRecording() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() called explicitly does.
  }
}

void SqliteRecording::begin() {
  if (!db_) throw std::logic_error(fmt::format("{}: the database was closed", path_));
  db_->begin();
}

bool SqliteRecording::insert(SqliteStatement& statement) {
  statement.step();
  return db_->changes() > 0;
}

bool SqliteRecording::write(const RecordedEstimate& e) {
  if (auto why = problemWith(e)) throw std::invalid_argument(fmt::format("{}: refused row: {}", path_, *why));
  begin();
  const Geodetic g = e.geodetic ? *e.geodetic : ecefToGeodetic(e.position);
  SqliteStatement& b = insert_estimate_.reset();
  b.text(e.vehicle_id).text(estimatorName(e.estimator)).text(estimateRowKindName(e.kind)).integer(e.time);
  for (int i = 0; i < 3; ++i) b.real(e.position[i]);
  for (int i = 0; i < 3; ++i) b.real(e.velocity ? std::optional<double>((*e.velocity)[i]) : std::nullopt);
  b.real(g.latitude * kDegreesPerRadian).real(g.longitude * kDegreesPerRadian).real(g.height);
  for (const auto& c : e.clock) b.real(c);
  b.real(e.clock_drift);
  static constexpr int kUpper[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (const auto& [i, j] : kUpper)
    b.real(e.position_covariance ? std::optional<double>((*e.position_covariance)(i, j)) : std::nullopt);
  b.real(windowToFile(e.window));
  for (const auto& c : attitudeCells(e)) b.real(c);
  b.integer(e.adaptive_window ? 1 : 0);
  b.integer(e.degraded_reasons ? std::optional<std::uint64_t>(*e.degraded_reasons) : std::nullopt);
  return insert(b);
}

bool SqliteRecording::write(const RecordedResidual& r) {
  if (auto why = problemWith(r)) throw std::invalid_argument(fmt::format("{}: refused row: {}", path_, *why));
  begin();
  SqliteStatement& b = insert_residual_.reset();
  b.text(r.vehicle_id).text(estimatorName(r.estimator)).integer(r.time);
  b.text(r.system ? std::string(1, systemLetter(*r.system)) : std::string("L")).integer(r.prn);
  b.real(r.residual).real(r.sigma).real(r.weight);
  return insert(b);
}

bool SqliteRecording::write(const RecordedStatus& s) {
  if (auto why = problemWith(s)) throw std::invalid_argument(fmt::format("{}: refused row: {}", path_, *why));
  begin();
  SqliteStatement& b = insert_status_.reset();
  b.text(s.vehicle_id).integer(s.time).text(estimatorName(s.estimator)).real(windowToFile(s.window));
  b.integer(s.states).integer(s.factors).integer(s.received_imu).integer(s.received_gnss).integer(s.received_fix);
  b.integer(s.rejected).real(s.latency_p50_us).real(s.latency_p99_us).integer(s.memory_bytes).real(s.processing_s);
  return insert(b);
}

void SqliteRecording::commit() {
  if (db_) db_->commit();
}

void SqliteRecording::close() {
  if (!db_) return;
  insert_estimate_ = SqliteStatement();
  insert_residual_ = SqliteStatement();
  insert_status_ = SqliteStatement();
  std::unique_ptr<SqliteDatabase> db = std::move(db_);
  db->close();
}

}  // namespace canyon

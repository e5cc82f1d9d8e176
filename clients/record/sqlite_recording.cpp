#include "clients/record/sqlite_recording.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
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
  cov_xx REAL, cov_xy REAL, cov_xz REAL, cov_yy REAL, cov_yz REAL, cov_zz REAL, window_s REAL NOT NULL);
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

// Binds parameters left to right.
class Binder {
 public:
  explicit Binder(sqlite3_stmt* s) : s_(s) { sqlite3_reset(s_); sqlite3_clear_bindings(s_); }
  Binder& text(std::string_view v) {
    sqlite3_bind_text(s_, ++i_, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Binder& real(double v) { sqlite3_bind_double(s_, ++i_, v); return *this; }
  Binder& integer(std::int64_t v) { sqlite3_bind_int64(s_, ++i_, v); return *this; }
  Binder& null() { sqlite3_bind_null(s_, ++i_); return *this; }
  Binder& real(const std::optional<double>& v) { return v ? real(*v) : null(); }
  Binder& integer(const std::optional<std::uint64_t>& v) {
    return v ? integer(static_cast<std::int64_t>(*v)) : null();
  }

 private:
  sqlite3_stmt* s_;
  int i_ = 0;
};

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
  if (sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(fmt::format("{}: cannot open the SQLite database ({})", path_, message));
  }
  try {
    exec(kSchema);
    insert_estimate_ = prepare(
        "INSERT OR IGNORE INTO estimates VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
    insert_residual_ = prepare("INSERT OR IGNORE INTO residuals VALUES (?,?,?,?,?,?,?,?)");
    insert_status_ = prepare("INSERT OR IGNORE INTO status VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  } catch (...) {
    close();
    throw;
  }
}

SqliteRecording::~SqliteRecording() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() called explicitly does.
  }
}

void SqliteRecording::fail(const std::string& what) const {
  throw std::runtime_error(fmt::format("{}: {} ({})", path_, what, db_ ? sqlite3_errmsg(db_) : "closed"));
}

void SqliteRecording::exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    throw std::runtime_error(fmt::format("{}: {}", path_, text));
  }
}

sqlite3_stmt* SqliteRecording::prepare(const char* sql) {
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db_, sql, -1, &statement, nullptr) != SQLITE_OK) fail("cannot prepare an insert");
  return statement;
}

void SqliteRecording::begin() {
  if (!db_) throw std::logic_error(fmt::format("{}: the database was closed", path_));
  if (!in_transaction_) {
    exec("BEGIN");
    in_transaction_ = true;
  }
}

bool SqliteRecording::step(sqlite3_stmt* statement) {
  if (sqlite3_step(statement) != SQLITE_DONE) fail("insert failed");
  return sqlite3_changes(db_) > 0;
}

bool SqliteRecording::write(const RecordedEstimate& e) {
  if (auto why = problemWith(e)) throw std::invalid_argument(fmt::format("{}: refused row: {}", path_, *why));
  begin();
  const Geodetic g = e.geodetic ? *e.geodetic : ecefToGeodetic(e.position);
  Binder b(insert_estimate_);
  b.text(e.vehicle_id).text(estimatorName(e.estimator)).text(estimateRowKindName(e.kind)).integer(e.time);
  for (int i = 0; i < 3; ++i) b.real(e.position[i]);
  for (int i = 0; i < 3; ++i) b.real(e.velocity ? std::optional<double>((*e.velocity)[i]) : std::nullopt);
  b.real(g.latitude * kDegreesPerRadian).real(g.longitude * kDegreesPerRadian).real(g.height);
  for (const auto& c : e.clock) b.real(c);
  b.real(e.clock_drift);
  static constexpr int kUpper[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (const auto& [i, j] : kUpper)
    b.real(e.position_covariance ? std::optional<double>((*e.position_covariance)(i, j)) : std::nullopt);
  b.real(windowToFile(e.window_s));
  return step(insert_estimate_);
}

bool SqliteRecording::write(const RecordedResidual& r) {
  if (auto why = problemWith(r)) throw std::invalid_argument(fmt::format("{}: refused row: {}", path_, *why));
  begin();
  Binder b(insert_residual_);
  b.text(r.vehicle_id).text(estimatorName(r.estimator)).integer(r.time);
  b.text(r.system ? std::string(1, systemLetter(*r.system)) : std::string("L")).integer(r.prn);
  b.real(r.residual).real(r.sigma).real(r.weight);
  return step(insert_residual_);
}

bool SqliteRecording::write(const RecordedStatus& s) {
  if (auto why = problemWith(s)) throw std::invalid_argument(fmt::format("{}: refused row: {}", path_, *why));
  begin();
  Binder b(insert_status_);
  b.text(s.vehicle_id).integer(s.time).text(estimatorName(s.estimator)).real(windowToFile(s.window_s));
  b.integer(s.states).integer(s.factors).integer(s.received_imu).integer(s.received_gnss).integer(s.received_fix);
  b.integer(s.rejected).real(s.latency_p50_us).real(s.latency_p99_us).integer(s.memory_bytes).real(s.processing_s);
  return step(insert_status_);
}

void SqliteRecording::commit() {
  if (db_ && in_transaction_) {
    exec("COMMIT");
    in_transaction_ = false;
  }
}

void SqliteRecording::close() {
  if (!db_) return;
  std::string error;
  try {
    commit();
  } catch (const std::exception& e) {
    error = e.what();
  }
  for (sqlite3_stmt* s : {insert_estimate_, insert_residual_, insert_status_}) sqlite3_finalize(s);
  insert_estimate_ = insert_residual_ = insert_status_ = nullptr;
  sqlite3_close(db_);
  db_ = nullptr;
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace canyon

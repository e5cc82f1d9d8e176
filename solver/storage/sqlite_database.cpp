#include "solver/storage/sqlite_database.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <stdexcept>
#include <utility>

namespace canyon {

SqliteStatement::SqliteStatement(SqliteDatabase& db, const char* sql) : db_(&db) {
  if (!db.handle()) throw std::logic_error(fmt::format("{}: the database was closed", db.path()));
  if (sqlite3_prepare_v2(db.handle(), sql, -1, &statement_, nullptr) != SQLITE_OK)
    db.fail(fmt::format("cannot prepare \"{}\"", sql));
}

SqliteStatement::~SqliteStatement() { sqlite3_finalize(statement_); }

SqliteStatement::SqliteStatement(SqliteStatement&& other) noexcept
    : db_(other.db_), statement_(std::exchange(other.statement_, nullptr)), next_(other.next_) {}

SqliteStatement& SqliteStatement::operator=(SqliteStatement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(statement_);
    db_ = other.db_;
    statement_ = std::exchange(other.statement_, nullptr);
    next_ = other.next_;
  }
  return *this;
}

SqliteStatement& SqliteStatement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
  next_ = 0;
  return *this;
}

SqliteStatement& SqliteStatement::text(std::string_view v) {
  sqlite3_bind_text(statement_, ++next_, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}

SqliteStatement& SqliteStatement::integer(std::int64_t v) {
  sqlite3_bind_int64(statement_, ++next_, v);
  return *this;
}

SqliteStatement& SqliteStatement::real(double v) {
  sqlite3_bind_double(statement_, ++next_, v);
  return *this;
}

SqliteStatement& SqliteStatement::real(const std::optional<double>& v) { return v ? real(*v) : null(); }

SqliteStatement& SqliteStatement::integer(const std::optional<std::uint64_t>& v) {
  return v ? integer(static_cast<std::int64_t>(*v)) : null();
}

SqliteStatement& SqliteStatement::null() {
  sqlite3_bind_null(statement_, ++next_);
  return *this;
}

bool SqliteStatement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->fail(fmt::format("\"{}\" failed", sqlite3_sql(statement_)));
}

std::int64_t SqliteStatement::columnInteger(int i) const { return sqlite3_column_int64(statement_, i); }

std::string SqliteStatement::columnText(int i) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(statement_, i));
  return text ? std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(statement_, i))) : std::string();
}

SqliteDatabase::SqliteDatabase(std::string path, bool create) : path_(std::move(path)) {
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path_.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error(fmt::format("{}: cannot open the SQLite database ({})", path_, message));
  }
}

SqliteDatabase::~SqliteDatabase() {
  try {
    close();
  } catch (const std::exception&) {
    // A destructor cannot report; close() called explicitly does.
  }
}

void SqliteDatabase::fail(const std::string& what) const {
  throw std::runtime_error(fmt::format("{}: {} ({})", path_, what, db_ ? sqlite3_errmsg(db_) : "closed"));
}

void SqliteDatabase::exec(const char* sql) {
  if (!db_) throw std::logic_error(fmt::format("{}: the database was closed", path_));
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    throw std::runtime_error(fmt::format("{}: {}", path_, text));
  }
}

void SqliteDatabase::begin() {
  if (in_transaction_) return;
  exec("BEGIN");
  in_transaction_ = true;
}

void SqliteDatabase::commit() {
  if (!db_ || !in_transaction_) return;
  exec("COMMIT");
  in_transaction_ = false;
}

std::int64_t SqliteDatabase::changes() const { return db_ ? sqlite3_changes(db_) : 0; }

void SqliteDatabase::close() {
  if (!db_) return;
  std::string error;
  try {
    commit();
  } catch (const std::exception& e) {
    error = e.what();
  }
  sqlite3_close_v2(db_);
  db_ = nullptr;
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace canyon

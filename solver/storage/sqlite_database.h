#pragma once
// A SQLite database and its prepared statements, owned (RAII), with errors as exceptions that name
// the file and SQLite's message. Shared by what canyon stores in SQLite: the server's input journal
// and canyon-record's database. Transactions are explicit: begin() opens one unless one is open,
// commit() ends it; a process killed in between leaves the database as of the last commit.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace canyon {

class SqliteDatabase;

// One prepared statement. Bind values in order with the chained binders after reset(), then
// step() until it returns false (no more rows); columns are read while a row is current.
class SqliteStatement {
 public:
  SqliteStatement() = default;
  SqliteStatement(SqliteDatabase& db, const char* sql);
  ~SqliteStatement();
  SqliteStatement(SqliteStatement&& other) noexcept;
  SqliteStatement& operator=(SqliteStatement&& other) noexcept;
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  SqliteStatement& reset();  // clears bindings and rewinds
  SqliteStatement& text(std::string_view v);
  SqliteStatement& integer(std::int64_t v);
  SqliteStatement& real(double v);
  SqliteStatement& real(const std::optional<double>& v);  // NULL when empty
  SqliteStatement& integer(const std::optional<std::uint64_t>& v);  // NULL when empty
  SqliteStatement& null();

  bool step();  // true: a row is current; false: done. Throws on an error.
  std::int64_t columnInteger(int i) const;
  std::string columnText(int i) const;

 private:
  SqliteDatabase* db_ = nullptr;
  sqlite3_stmt* statement_ = nullptr;
  int next_ = 0;
};

class SqliteDatabase {
 public:
  // Opens (creating it if `create`) the database at `path`; throws std::runtime_error naming it.
  SqliteDatabase(std::string path, bool create);
  ~SqliteDatabase();  // commits; errors are lost here, call close() to see them
  SqliteDatabase(const SqliteDatabase&) = delete;
  SqliteDatabase& operator=(const SqliteDatabase&) = delete;

  void exec(const char* sql);
  void begin();
  void commit();
  bool inTransaction() const { return in_transaction_; }
  std::int64_t changes() const;  // rows changed by the last statement
  void close();                  // commits, then closes; idempotent

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  [[noreturn]] void fail(const std::string& what) const;  // what, with SQLite's message

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  bool in_transaction_ = false;
};

}  // namespace canyon

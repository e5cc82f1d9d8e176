#pragma once
// SqliteRecording: the three tables of a recording (docs/recording-format.md, "SQLite") in one
// SQLite database: tables estimates, residuals and status, one column per CSV column with the
// same name; TEXT for vehicle_id, estimator, kind and system, INTEGER for time_ns, prn and the
// counts, REAL for the rest, NULL where the CSV cell is empty. A batch window is -1, as in CSV.
// Rows are inserted inside a transaction that commit() ends, so a killed recorder leaves the rows
// of every committed transaction and none of a partial one. A unique index on each table's row
// identity (see row_keys.h) makes a row offered twice a no-op (INSERT OR IGNORE), which is how
// --append continues a database without duplicates.
#include <memory>
#include <string>

#include "clients/record/recording_session.h"
#include "solver/evaluation/recording.h"
#include "solver/storage/sqlite_database.h"

namespace canyon {

class SqliteRecording {
 public:
  // New: refuses an existing file; Replace: deletes it first; Append: continues it (creating the
  // tables if they are missing). Throws std::runtime_error naming the file and SQLite's message.
  SqliteRecording(const std::string& path, RecordingMode mode);
  ~SqliteRecording();  // commits; errors are lost here, call close() to see them
  SqliteRecording(const SqliteRecording&) = delete;
  SqliteRecording& operator=(const SqliteRecording&) = delete;

  // Each returns whether the row was new (false: the table already held its identity).
  bool write(const RecordedEstimate& e);
  bool write(const RecordedResidual& r);
  bool write(const RecordedStatus& s);

  void commit();  // ends the current transaction (a new one starts with the next row)
  void close();

  const std::string& path() const { return path_; }

 private:
  void begin();                              // opens a transaction unless one is open
  bool insert(SqliteStatement& statement);  // true when the row was new

  std::string path_;
  std::unique_ptr<SqliteDatabase> db_;
  SqliteStatement insert_estimate_;
  SqliteStatement insert_residual_;
  SqliteStatement insert_status_;
};

}  // namespace canyon

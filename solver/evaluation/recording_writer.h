#pragma once
// Writes a recording directory (docs/recording-format.md): estimates.csv, residuals.csv and
// status.csv, each with its header line, one row per write() call. Numbers are written in their
// shortest round-trip form, so reading the recording back gives every value bit for bit. A row
// the reader would reject is refused (std::invalid_argument naming the problem; nothing written),
// hence whatever this writer writes reads back without errors. No DDS, no threads: canyon-record
// calls it from its own loop, canyon-offline --record once at the end of a run.
#include <fstream>
#include <string>

#include "solver/evaluation/recording.h"

namespace canyon {

struct RecordingWriterOptions {
  // false (default): refuse a directory that already holds one of the three tables, so an old
  // recording is never overwritten by accident; true: replace those files.
  bool replace_existing = false;
  // true: flush each table after every row, so a killed process loses nothing it wrote. Default
  // false (rows are flushed by flush(), close() and the destructor).
  bool flush_every_row = false;
};

class RecordingWriter {
 public:
  // Creates `directory` (with parents) and the three tables with their header lines. Throws
  // std::runtime_error naming the path and the reason when that is not possible.
  explicit RecordingWriter(std::string directory, RecordingWriterOptions options = {});
  ~RecordingWriter();  // closes; errors are lost here, call close() to see them
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void write(const RecordedEstimate& e);
  void write(const RecordedResidual& r);
  void write(const RecordedStatus& s);
  void write(const Recording& recording);  // every row of every table, in order

  // Throw std::runtime_error naming the file when the system reports a write failure.
  void flush();
  void close();  // flushes and closes; later writes throw std::logic_error

  const std::string& directory() const { return directory_; }

 private:
  struct Table {
    std::string path;
    std::ofstream out;
  };
  void open(Table& table, std::string_view file, const std::vector<std::string_view>& columns);
  void emit(Table& table, const std::string& row);
  void check(Table& table);

  std::string directory_;
  RecordingWriterOptions options_;
  Table estimates_, residuals_, status_;
  bool closed_ = false;
};

}  // namespace canyon

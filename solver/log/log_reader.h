#pragma once
// Streaming reader of canyon logs (format version 1, docs/log-format.md). next() returns one
// record at a time and holds at most one open GNSS epoch, so a log of any length reads in
// bounded memory. Bad content never throws: the offending record (or satellite) is dropped, an
// issue records where and why, and reading goes on with the next line. Records that next()
// returns always satisfy the checks of record_checks.h and strictly increase in time per kind.
#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "solver/log/line_source.h"
#include "solver/log/log_format.h"
#include "solver/log/log_issue.h"
#include "solver/log/log_record.h"
#include "solver/log/record_clocks.h"

namespace canyon {

struct LogReaderOptions {
  // Longer lines (bytes, without the newline) are rejected without being stored. Default 64 KiB.
  std::size_t max_line_bytes = kDefaultMaxLineBytes;
  // Issues stored before the reader stops storing them (a final warning says so); the rest are
  // only counted, so a log of garbage cannot grow memory without bound. Default 10000.
  std::size_t max_issues = 10000;
};

class LogReader {
 public:
  // `in` must outlive the reader. `source_name` (a file name) prefixes every issue.
  LogReader(std::istream& in, std::string source_name, LogReaderOptions options = {});

  std::optional<LogRecord> next();  // nullopt at end of input

  const std::vector<LogIssue>& issues() const { return issues_; }
  // Issues found after max_issues were stored.
  std::size_t unrecordedIssueCount() const { return unrecorded_issues_; }
  // Number of the last line read (1-based; 0 before the first).
  int lineNumber() const { return lines_.lineNumber(); }

 private:
  struct OpenEpoch {
    int header_line = 0;
    std::optional<std::size_t> announced;  // SAT lines the header announced (unknown: bad header)
    std::size_t seen = 0;                  // SAT lines consumed so far, kept or dropped
    bool discard = false;                  // the header was rejected: skip its SAT lines
    PseudorangeEpoch epoch;
  };

  std::optional<LogRecord> handleLine();
  bool handleFirstLine();  // true when the line was the header line
  std::optional<LogRecord> handleRecordLine();
  std::optional<LogRecord> readImu();
  std::optional<LogRecord> readFix();
  std::optional<LogRecord> readTruth();
  std::optional<LogRecord> readOdometry();
  std::optional<LogRecord> openEpoch();
  std::optional<LogRecord> addSatellite();
  std::optional<LogRecord> closeEpoch();
  void dropUnfinishedEpoch(const std::string& cut_by);
  void finishInput();
  std::optional<LogRecord> admit(LogRecord record);
  bool fieldCountIs(std::string_view record, std::size_t expected, std::size_t alternative,
                    std::string_view consequence);

  void error(int line, std::string reason);
  void warning(int line, std::string reason);
  void addIssue(LogIssue issue);

  LineSource lines_;
  std::string source_;
  LogReaderOptions options_;
  std::vector<LogIssue> issues_;
  std::size_t unrecorded_issues_ = 0;
  std::vector<std::string_view> fields_;  // views into the current line
  bool header_checked_ = false;
  bool finished_ = false;
  RecordClocks clocks_;
  std::optional<OpenEpoch> epoch_;
};

// A whole log in memory: records in file order, issues in the order found.
struct Log {
  std::vector<LogRecord> records;
  std::vector<LogIssue> issues;
};

Log readLog(std::istream& in, const std::string& source_name,
            const LogReaderOptions& options = {});
// An unreadable file (missing, a directory, no permission) gives one Error issue and no records.
Log readLogFile(const std::string& path);

}  // namespace canyon

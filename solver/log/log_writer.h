#pragma once
// Writes canyon logs (format version 1, docs/log-format.md). Numbers are written in their
// shortest round-trip form and angles through log_angles.h, so reading the log back gives every
// field bit for bit. The writer refuses (std::invalid_argument, nothing written) any record the
// reader would reject: content that breaks record_checks.h or time that does not strictly
// increase for its kind. Hence a log it writes always reads back without errors.
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "solver/log/log_record.h"
#include "solver/log/record_clocks.h"

namespace canyon {

class LogWriter {
 public:
  // Writes the header line "canyon-log 1". `out` must outlive the writer.
  explicit LogWriter(std::ostream& out);

  // One "# ..." line per line of `text`.
  void comment(std::string_view text);

  void write(const LogRecord& r);
  void write(const ImuSample& s);
  void write(const PseudorangeEpoch& e);  // the GNSS header and one SAT line per satellite
  void write(const PositionFix& f);
  void write(const GroundTruth& t);
  void write(const OdometrySample& s);

  // Why write(r) would refuse r (nullopt: it would write it).
  std::optional<std::string> problemWith(const LogRecord& r) const;

  // False once the stream reported a failure (disk full, closed pipe).
  bool good() const { return out_.good(); }

 private:
  void emit(const std::string& text);

  std::ostream& out_;
  RecordClocks clocks_;
};

}  // namespace canyon

#pragma once
// Streaming reader of RINEX 3 observation files: the header's observation types per system and
// time system, then one epoch at a time with each satellite's values by observation code
// ("C1C" -> pseudorange in m). Epoch times are the receiver's, converted to GPS time (GST is GPS
// time; BDT is GPS time - 14 s). Bad content never throws and loses nothing else: a bad value
// drops that value, a bad satellite line that satellite, a bad or cut epoch that epoch, each with
// "file:line: reason"; a bad header (wrong version or type, no observation types, unknown time
// system, no END OF HEADER) ends the reading with the reason.
#include <array>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "solver/log/line_source.h"
#include "solver/log/log_issue.h"
#include "solver/time.h"

namespace canyon {

struct RinexSatelliteValues {
  char system = 'G';
  int prn = 0;
  std::map<std::string, double> values;  // observation code -> value (blank fields left out)
};

struct RinexEpoch {
  GpsNanos time = 0;  // receiver time as GPS time
  int line = 0;       // line of the epoch record, for messages
  int flag = 0;       // 0 OK, 1 power failure before this epoch
  std::vector<RinexSatelliteValues> satellites;
};

struct RinexObservationHeader {
  double version = 0;
  std::map<char, std::vector<std::string>> types;  // system letter -> observation codes in column order
  std::string time_system = "GPS";
};

class RinexObservationReader {
 public:
  // `in` must outlive the reader; `source_name` prefixes every issue. The header is read here:
  // headerOk() says whether it was good.
  RinexObservationReader(std::istream& in, std::string source_name);

  bool headerOk() const { return header_ok_; }
  const RinexObservationHeader& header() const { return header_; }

  std::optional<RinexEpoch> next();  // nullopt at the end (or after a bad header)

  const std::vector<LogIssue>& issues() const { return issues_; }
  std::map<std::string, int> skipped() const { return skipped_; }  // reason -> records passed over

 private:
  bool readHeader();
  void readTypes(std::string_view line);
  std::optional<RinexEpoch> readEpoch(std::string_view line);
  void readSatellite(std::string_view line, RinexEpoch& epoch);
  void skipLines(int count, const std::string& what);
  void error(int line, std::string reason);

  LineSource lines_;
  std::string source_;
  RinexObservationHeader header_;
  bool header_ok_ = false;
  bool ended_ = false;
  std::optional<std::string> pending_;  // a line read ahead (the next epoch record)
  int pending_line_ = 0;
  char types_system_ = 0;  // system whose type list continues on the next line
  std::size_t types_expected_ = 0;
  std::optional<GpsNanos> last_time_;
  std::vector<LogIssue> issues_;
  std::map<std::string, int> skipped_;
};

}  // namespace canyon

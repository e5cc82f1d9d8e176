#include "solver/log/log_reader.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <utility>

#include "solver/log/log_angles.h"
#include "solver/log/log_fields.h"
#include "solver/log/record_checks.h"

namespace canyon {
namespace {

constexpr std::string_view kImuTag = "IMU", kGnssTag = "GNSS", kFixTag = "FIX", kTruthTag = "TRUTH",
                           kOdometryTag = "ODOM";

Vec3 readVec3(FieldCursor& f, std::string_view a, std::string_view b, std::string_view c) {
  Vec3 v;
  v.x() = f.real(a);
  v.y() = f.real(b);
  v.z() = f.real(c);
  return v;
}

// "G05" -> GPS 5. Returns the reason when the field is not a satellite of a known constellation.
std::optional<std::string> parseSatelliteId(std::string_view field, SatelliteObservation& o) {
  if (field.empty()) return std::string("SAT field sys_prn: missing");
  const auto system = systemFromLetter(field[0]);
  if (!system) {
    return fmt::format(
        "SAT field sys_prn: {} has unknown constellation letter {} (expected G, R, E or C)",
        quoteField(field), quoteField(field.substr(0, 1)));
  }
  const std::string_view digits = field.substr(1);
  bool all_digits = !digits.empty() && digits.size() <= 2;
  for (char c : digits) all_digits = all_digits && c >= '0' && c <= '9';
  if (!all_digits) {
    return fmt::format("SAT field sys_prn: {} must be a letter and a PRN of one or two digits",
                       quoteField(field));
  }
  int prn = 0;
  for (char c : digits) prn = prn * 10 + (c - '0');
  if (prn < kMinPrn || prn > kMaxPrn) {
    return fmt::format("SAT field sys_prn: {} has PRN {} out of range {}..{}", quoteField(field),
                       prn, kMinPrn, kMaxPrn);
  }
  o.system = *system;
  o.prn = prn;
  return std::nullopt;
}

}  // namespace

LogReader::LogReader(std::istream& in, std::string source_name, LogReaderOptions options)
    : lines_(in, options.max_line_bytes), source_(std::move(source_name)), options_(options) {}

std::optional<LogRecord> LogReader::next() {
  while (!finished_) {
    switch (lines_.next()) {
      case LineSource::Status::End:
        finishInput();
        finished_ = true;
        return std::nullopt;
      case LineSource::Status::TooLong:
        error(lineNumber(), fmt::format("line is longer than {} bytes; skipped unread",
                                        options_.max_line_bytes));
        break;
      case LineSource::Status::Line:
        if (auto record = handleLine()) return record;
        break;
    }
  }
  return std::nullopt;
}

std::optional<LogRecord> LogReader::handleLine() {
  splitLogFields(lines_.line(), fields_);
  if (fields_.empty()) return std::nullopt;  // blank or comment line
  if (!header_checked_ && handleFirstLine()) return std::nullopt;
  if (epoch_) {
    if (fields_[0] == kSatTag) return addSatellite();
    dropUnfinishedEpoch(fmt::format("line {}", lineNumber()));
  }
  return handleRecordLine();
}

bool LogReader::handleFirstLine() {
  header_checked_ = true;
  const int line = lineNumber();
  const std::string_view first = fields_[0];
  const std::string expected = fmt::format("'{} {}'", kLogMagic, kLogVersion);
  if (first == kLogMagic) {
    if (fields_.size() != 2) {
      error(line, fmt::format("malformed header: expected {} (a version number after {})",
                              expected, kLogMagic));
      return true;
    }
    FieldCursor f("header", fields_, 1);
    const long long version = f.integer("version", 0, std::numeric_limits<int>::max());
    if (!f.ok()) {
      error(line, fmt::format("malformed header: {}; reading on as version {}", f.error(),
                              kLogVersion));
    } else if (version != kLogVersion) {
      error(line, fmt::format("unsupported log version {} (this reader reads version {}); reading "
                              "on as version {}",
                              version, kLogVersion, kLogVersion));
    }
    return true;
  }
  if (first.substr(0, 6) == "canyon") {
    error(line, fmt::format("malformed header {}: expected {}", quoteField(first), expected));
    return true;
  }
  error(line, fmt::format("missing header: the first line must be {}; reading on as version {}",
                          expected, kLogVersion));
  return false;  // the line is a record (or garbage): read it as such
}

std::optional<LogRecord> LogReader::handleRecordLine() {
  const std::string_view tag = fields_[0];
  if (tag == kImuTag) return readImu();
  if (tag == kGnssTag) return openEpoch();
  if (tag == kFixTag) return readFix();
  if (tag == kTruthTag) return readTruth();
  if (tag == kOdometryTag) return readOdometry();
  const int line = lineNumber();
  if (tag == kSatTag) {
    error(line, "SAT line outside a GNSS epoch (no open GNSS header announces it); satellite "
                "dropped");
  } else if (tag == kLogMagic) {
    error(line, "header line repeated after the start of the log (concatenated logs?); ignored");
  } else {
    error(line, fmt::format("unknown record tag {} (expected IMU, GNSS, SAT, FIX, TRUTH or ODOM); line "
                            "dropped",
                            quoteField(tag)));
  }
  return std::nullopt;
}

bool LogReader::fieldCountIs(std::string_view record, std::size_t expected,
                             std::size_t alternative, std::string_view consequence) {
  const std::size_t count = fields_.size() - 1;
  if (count == expected || count == alternative) return true;
  const std::string wanted = expected == alternative
                                 ? fmt::format("{}", expected)
                                 : fmt::format("{} or {}", expected, alternative);
  error(lineNumber(), fmt::format("{}: wrong field count: {} fields after the tag, expected {} "
                                  "(truncated line?); {}",
                                  record, count, wanted, consequence));
  return false;
}

std::optional<LogRecord> LogReader::readImu() {
  if (!fieldCountIs(kImuTag, kImuFields, kImuFieldsWithOrientation, "record dropped")) {
    return std::nullopt;
  }
  FieldCursor f(kImuTag, fields_, 1);
  ImuSample s;
  s.time = f.time("t_ns");
  s.specific_force = readVec3(f, "fx", "fy", "fz");
  s.angular_rate = readVec3(f, "wx", "wy", "wz");
  if (fields_.size() - 1 == kImuFieldsWithOrientation) {
    const double w = f.real("qw");
    const double x = f.real("qx");
    const double y = f.real("qy");
    const double z = f.real("qz");
    s.orientation = Eigen::Quaterniond(w, x, y, z);
  }
  if (!f.ok()) {
    error(lineNumber(), f.error() + "; record dropped");
    return std::nullopt;
  }
  return admit(std::move(s));
}

std::optional<LogRecord> LogReader::readFix() {
  if (!fieldCountIs(kFixTag, kFixFields, kFixFieldsWithCovariance, "record dropped")) {
    return std::nullopt;
  }
  FieldCursor f(kFixTag, fields_, 1);
  PositionFix fix;
  fix.time = f.time("t_ns");
  fix.position = readVec3(f, "x", "y", "z");
  fix.hdop = f.real("hdop");
  fix.num_satellites = static_cast<int>(f.integer("nsat", 0, std::numeric_limits<int>::max()));
  if (fields_.size() - 1 == kFixFieldsWithCovariance) {
    // Upper triangle, row by row; the lower triangle mirrors it.
    Mat3 c;
    c(0, 0) = f.real("cxx");
    c(0, 1) = c(1, 0) = f.real("cxy");
    c(0, 2) = c(2, 0) = f.real("cxz");
    c(1, 1) = f.real("cyy");
    c(1, 2) = c(2, 1) = f.real("cyz");
    c(2, 2) = f.real("czz");
    fix.covariance = c;
  }
  if (!f.ok()) {
    error(lineNumber(), f.error() + "; record dropped");
    return std::nullopt;
  }
  return admit(std::move(fix));
}

std::optional<LogRecord> LogReader::readOdometry() {
  if (!fieldCountIs(kOdometryTag, kOdometryFields, kOdometryFieldsWithBodyVelocity, "record dropped")) {
    return std::nullopt;
  }
  FieldCursor f(kOdometryTag, fields_, 1);
  OdometrySample s;
  s.time = f.time("t_ns");
  s.speed = f.real("speed");
  s.yaw_rate = f.real("yaw_rate");
  s.speed_variance = f.real("speed_var");
  s.yaw_rate_variance = f.real("yaw_rate_var");
  if (fields_.size() - 1 == kOdometryFieldsWithBodyVelocity) s.body_velocity = readVec3(f, "vx", "vy", "vz");
  if (!f.ok()) {
    error(lineNumber(), f.error() + "; record dropped");
    return std::nullopt;
  }
  return admit(std::move(s));
}

std::optional<LogRecord> LogReader::readTruth() {
  if (!fieldCountIs(kTruthTag, kTruthFields, kTruthFields, "record dropped")) return std::nullopt;
  FieldCursor f(kTruthTag, fields_, 1);
  GroundTruth t;
  t.time = f.time("t_ns");
  t.position = readVec3(f, "x", "y", "z");
  t.velocity = readVec3(f, "vx", "vy", "vz");
  t.fixed = f.integer("fixed", 0, 1) == 1;
  if (!f.ok()) {
    error(lineNumber(), f.error() + "; record dropped");
    return std::nullopt;
  }
  return admit(std::move(t));
}

std::optional<LogRecord> LogReader::admit(LogRecord record) {
  const int line = lineNumber();
  if (auto problem = recordProblem(record)) {
    error(line, fmt::format("{}: {}; record dropped", recordTag(recordKind(record)), *problem));
    return std::nullopt;
  }
  const RecordKind kind = recordKind(record);
  const GpsNanos t = recordTime(record);
  if (auto problem = clocks_.problem(kind, t)) {
    error(line, *problem + "; record dropped");
    return std::nullopt;
  }
  clocks_.accept(kind, t);
  return record;
}

std::optional<LogRecord> LogReader::openEpoch() {
  OpenEpoch e;
  e.header_line = lineNumber();
  constexpr std::string_view kSkipped = "epoch dropped, its SAT lines skipped";
  if (!fieldCountIs(kGnssTag, kGnssFields, kGnssFields, kSkipped)) {
    e.discard = true;  // how many SAT lines belong to it is unknown: skip all that follow
    epoch_ = std::move(e);
    return std::nullopt;
  }
  // Read n on its own so that a header with a bad time still tells how many lines to skip.
  FieldCursor count_field(kGnssTag, fields_, 2);
  const auto announced = count_field.integer("n", 0, kMaxSatellitesPerEpoch);
  if (count_field.ok()) e.announced = static_cast<std::size_t>(announced);
  FieldCursor time_field(kGnssTag, fields_, 1);
  e.epoch.time = time_field.time("t_ns");
  if (!time_field.ok() || !count_field.ok()) {
    const std::string& why = time_field.ok() ? count_field.error() : time_field.error();
    error(e.header_line, fmt::format("{}; {}", why, kSkipped));
    e.discard = true;
  } else if (auto problem = clocks_.problem(RecordKind::Gnss, e.epoch.time)) {
    error(e.header_line, fmt::format("{}; {}", *problem, kSkipped));
    e.discard = true;
  }
  e.epoch.observations.reserve(e.announced.value_or(0));
  epoch_ = std::move(e);
  if (epoch_->announced == 0u) {
    if (epoch_->discard) {
      epoch_.reset();
      return std::nullopt;
    }
    return closeEpoch();
  }
  return std::nullopt;
}

std::optional<LogRecord> LogReader::addSatellite() {
  OpenEpoch& e = *epoch_;
  ++e.seen;
  const int line = lineNumber();
  if (!e.discard && fieldCountIs(kSatTag, kSatFields, kSatFields, "satellite dropped")) {
    SatelliteObservation o;
    if (auto problem = parseSatelliteId(fields_[1], o)) {
      error(line, *problem + "; satellite dropped");
    } else {
      const std::string record = fmt::format("SAT {}", satelliteName(o));
      FieldCursor f(record, fields_, 2);
      o.pseudorange = f.real("pr_m");
      o.sat_position = readVec3(f, "sx", "sy", "sz");
      o.sat_velocity = readVec3(f, "svx", "svy", "svz");
      o.satellite_clock = f.real("satclk_m");
      o.iono = f.real("iono_m");
      o.tropo = f.real("tropo_m");
      o.elevation = radiansFromLogDegrees(f.degrees("el_deg"));
      o.azimuth = radiansFromLogDegrees(f.degrees("az_deg"));
      o.cn0 = f.real("cn0_dbhz");
      o.doppler = f.real("doppler_hz");
      bool duplicate = false;
      for (const SatelliteObservation& kept : e.epoch.observations) {
        duplicate = duplicate || (kept.system == o.system && kept.prn == o.prn);
      }
      if (!f.ok()) {
        error(line, f.error() + "; satellite dropped");
      } else if (auto problem = satelliteProblem(o)) {
        error(line, fmt::format("{}: {}; satellite dropped", record, *problem));
      } else if (duplicate) {
        error(line, fmt::format("{} appears twice in the GNSS epoch at t={} (duplicate "
                                "satellite); second dropped",
                                record, e.epoch.time));
      } else {
        e.epoch.observations.push_back(std::move(o));
      }
    }
  }
  if (e.announced && e.seen == *e.announced) {
    if (e.discard) {
      epoch_.reset();
      return std::nullopt;
    }
    return closeEpoch();
  }
  return std::nullopt;
}

std::optional<LogRecord> LogReader::closeEpoch() {
  OpenEpoch e = std::move(*epoch_);
  epoch_.reset();
  const std::size_t kept = e.epoch.observations.size();
  if (kept == 0) {
    error(e.header_line,
          fmt::format("GNSS epoch at t={} has no usable satellites ({} announced); epoch dropped",
                      e.epoch.time, e.announced.value_or(0)));
    return std::nullopt;
  }
  if (kept < static_cast<std::size_t>(kMinSatellitesForFix)) {
    warning(e.header_line,
            fmt::format("GNSS epoch at t={} has only {} satellite{} (fewer than {}): kept for "
                        "the estimators, too few for a single-point fix",
                        e.epoch.time, kept, kept == 1 ? "" : "s", kMinSatellitesForFix));
  }
  clocks_.accept(RecordKind::Gnss, e.epoch.time);
  return LogRecord(std::move(e.epoch));
}

void LogReader::dropUnfinishedEpoch(const std::string& cut_by) {
  const OpenEpoch& e = *epoch_;
  if (!e.discard) {
    error(e.header_line, fmt::format("GNSS epoch at t={} announces {} satellites but only {} SAT "
                                     "lines follow before {} (truncated epoch); epoch dropped",
                                     e.epoch.time, e.announced.value_or(0), e.seen, cut_by));
  }
  epoch_.reset();
}

void LogReader::finishInput() {
  if (epoch_) dropUnfinishedEpoch("the end of input");
  if (lines_.readFailed()) {
    error(lineNumber(), fmt::format("read error after line {}; the rest of the input is lost",
                                    lineNumber()));
  }
  if (!header_checked_) {
    error(lineNumber(), fmt::format("missing header: the input holds no records and no '{} {}' "
                                    "line (empty log)",
                                    kLogMagic, kLogVersion));
  }
}

void LogReader::error(int line, std::string reason) {
  addIssue({source_, line, IssueSeverity::Error, std::move(reason)});
}

void LogReader::warning(int line, std::string reason) {
  addIssue({source_, line, IssueSeverity::Warning, std::move(reason)});
}

void LogReader::addIssue(LogIssue issue) {
  if (issues_.size() < options_.max_issues) {
    issues_.push_back(std::move(issue));
    return;
  }
  if (unrecorded_issues_ == 0) {
    issues_.push_back({source_, issue.line, IssueSeverity::Warning,
                       fmt::format("more than {} issues; later ones are counted, not stored",
                                   options_.max_issues)});
  }
  ++unrecorded_issues_;
}

Log readLog(std::istream& in, const std::string& source_name, const LogReaderOptions& options) {
  Log log;
  LogReader reader(in, source_name, options);
  while (auto record = reader.next()) log.records.push_back(std::move(*record));
  log.issues = reader.issues();
  return log;
}

Log readLogFile(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  auto unreadable = [&](std::string why) {
    Log log;
    log.issues.push_back({path, 0, IssueSeverity::Error, std::move(why)});
    return log;
  };
  if (!std::filesystem::exists(status)) return unreadable("cannot read log: no such file");
  if (std::filesystem::is_directory(status)) {
    return unreadable("cannot read log: it is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) {
    return unreadable(fmt::format("cannot read log: {}", std::strerror(errno)));
  }
  return readLog(in, path);
}

}  // namespace canyon

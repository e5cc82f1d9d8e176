#include "solver/log/log_writer.h"

#include <fmt/format.h>

#include <stdexcept>

#include "solver/log/log_angles.h"
#include "solver/log/log_format.h"
#include "solver/log/record_checks.h"

namespace canyon {
namespace {

void appendVec3(fmt::memory_buffer& b, const Vec3& v) {
  fmt::format_to(std::back_inserter(b), " {} {} {}", v.x(), v.y(), v.z());
}

// Checks a sample against the rules the reader applies and advances the clock of its kind.
// Templated on the sample type so that an epoch is not copied into a LogRecord to be checked.
template <typename Sample>
void admitOrThrow(RecordClocks& clocks, const Sample& s, RecordKind kind) {
  auto problem = recordProblem(s);
  if (!problem) problem = clocks.problem(kind, s.time);
  if (problem) {
    throw std::invalid_argument(fmt::format("LogWriter: cannot write {} at t={}: {}",
                                            recordTag(kind), s.time, *problem));
  }
  clocks.accept(kind, s.time);
}

}  // namespace

LogWriter::LogWriter(std::ostream& out) : out_(out) {
  emit(fmt::format("{} {}\n", kLogMagic, kLogVersion));
}

void LogWriter::comment(std::string_view text) {
  std::string lines;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find('\n', start);
    std::string_view line = text.substr(start, end == std::string_view::npos ? end : end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines += line.empty() ? std::string("#\n") : fmt::format("# {}\n", line);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  emit(lines);
}

std::optional<std::string> LogWriter::problemWith(const LogRecord& r) const {
  if (auto problem = recordProblem(r)) return problem;
  return clocks_.problem(recordKind(r), recordTime(r));
}

void LogWriter::write(const LogRecord& r) {
  std::visit([this](const auto& sample) { write(sample); }, r);
}

void LogWriter::write(const ImuSample& s) {
  admitOrThrow(clocks_, s, RecordKind::Imu);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "IMU {}", s.time);
  appendVec3(b, s.specific_force);
  appendVec3(b, s.angular_rate);
  if (s.orientation) {
    const Eigen::Quaterniond& q = *s.orientation;
    fmt::format_to(std::back_inserter(b), " {} {} {} {}", q.w(), q.x(), q.y(), q.z());
  }
  b.push_back('\n');
  emit(fmt::to_string(b));
}

void LogWriter::write(const PseudorangeEpoch& e) {
  admitOrThrow(clocks_, e, RecordKind::Gnss);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "GNSS {} {}\n", e.time, e.observations.size());
  for (const SatelliteObservation& o : e.observations) {
    fmt::format_to(std::back_inserter(b), "{} {} {}", kSatTag, satelliteName(o), o.pseudorange);
    appendVec3(b, o.sat_position);
    appendVec3(b, o.sat_velocity);
    fmt::format_to(std::back_inserter(b), " {} {} {} {} {} {} {}\n", o.satellite_clock, o.iono,
                   o.tropo, logDegreesText(o.elevation), logDegreesText(o.azimuth), o.cn0,
                   o.doppler);
  }
  emit(fmt::to_string(b));
}

void LogWriter::write(const PositionFix& f) {
  admitOrThrow(clocks_, f, RecordKind::Fix);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "FIX {}", f.time);
  appendVec3(b, f.position);
  fmt::format_to(std::back_inserter(b), " {} {}", f.hdop, f.num_satellites);
  if (f.covariance) {
    const Mat3& c = *f.covariance;
    fmt::format_to(std::back_inserter(b), " {} {} {} {} {} {}", c(0, 0), c(0, 1), c(0, 2),
                   c(1, 1), c(1, 2), c(2, 2));
  }
  b.push_back('\n');
  emit(fmt::to_string(b));
}

void LogWriter::write(const GroundTruth& t) {
  admitOrThrow(clocks_, t, RecordKind::Truth);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "TRUTH {}", t.time);
  appendVec3(b, t.position);
  appendVec3(b, t.velocity);
  fmt::format_to(std::back_inserter(b), " {}\n", t.fixed ? 1 : 0);
  emit(fmt::to_string(b));
}

void LogWriter::write(const OdometrySample& s) {
  admitOrThrow(clocks_, s, RecordKind::Odometry);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "ODOM {} {} {} {} {}", s.time, s.speed, s.yaw_rate, s.speed_variance,
                 s.yaw_rate_variance);
  if (s.body_velocity) appendVec3(b, *s.body_velocity);
  b.push_back('\n');
  emit(fmt::to_string(b));
}

void LogWriter::emit(const std::string& text) {
  out_.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace canyon

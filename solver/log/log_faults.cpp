#include "solver/log/log_faults.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "solver/gnss/spp.h"

namespace canyon {
namespace {

constexpr int kMaxFewSatellites = 3;
constexpr int kFutureImuEvery = 10;

constexpr std::pair<FaultKind, std::string_view> kNames[] = {
    {FaultKind::FewSatellites, "few-satellites"}, {FaultKind::ClockJump, "clock-jump"},
    {FaultKind::SatelliteError, "satellite-error"}, {FaultKind::StuckImuAxis, "stuck-imu-axis"},
    {FaultKind::Gap, "gap"}, {FaultKind::FutureStamps, "future-stamps"}};

struct Span {
  GpsNanos begin = 0;
  GpsNanos end = 0;
  bool contains(GpsNanos t) const { return t >= begin && t < end; }
};

Span spanOf(const LogFault& f, GpsNanos first) {
  const GpsNanos begin = first + fromSeconds(f.start_s);
  const bool open = f.kind == FaultKind::ClockJump && f.duration_s == 0;
  return Span{begin, open ? std::numeric_limits<GpsNanos>::max() : begin + fromSeconds(f.duration_s)};
}

double parseNumber(std::string_view text, std::string_view part, std::string_view what) {
  double value = 0;
  const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
  if (error != std::errc() || end != part.data() + part.size() || !std::isfinite(value) || value < 0)
    throw std::invalid_argument(
        fmt::format("fault '{}': {} '{}' is not a number of seconds >= 0", text, what, part));
  return value;
}

// The epoch's observations, highest in the sky first.
std::vector<SatelliteObservation> byElevation(std::vector<SatelliteObservation> observations) {
  std::stable_sort(observations.begin(), observations.end(),
                   [](const auto& a, const auto& b) { return a.elevation > b.elevation; });
  return observations;
}

// Applies a pseudorange fault to every epoch in the span; returns the originals of those changed.
template <class Change>
std::map<GpsNanos, PseudorangeEpoch> changeEpochs(std::vector<LogRecord>& records, const Span& span, Change change) {
  std::map<GpsNanos, PseudorangeEpoch> originals;
  int index = 0;
  for (LogRecord& r : records) {
    auto* epoch = std::get_if<PseudorangeEpoch>(&r);
    if (!epoch || !span.contains(epoch->time)) continue;
    originals.emplace(epoch->time, *epoch);
    change(*epoch, index++);
  }
  return originals;
}

// A fix at the time of a changed epoch moves with the epoch's single-point solution, or goes.
void followFixes(std::vector<LogRecord>& records, const std::map<GpsNanos, PseudorangeEpoch>& originals) {
  std::map<GpsNanos, PseudorangeEpoch> faulted;
  for (const LogRecord& r : records)
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r); e && originals.count(e->time)) faulted.emplace(e->time, *e);
  std::vector<LogRecord> out;
  out.reserve(records.size());
  for (LogRecord& r : records) {
    auto* fix = std::get_if<PositionFix>(&r);
    const auto original = fix ? originals.find(fix->time) : originals.end();
    if (original == originals.end()) {
      out.push_back(std::move(r));
      continue;
    }
    const auto before = solveSpp(original->second, SppOptions{});
    const auto after = solveSpp(faulted.at(fix->time), SppOptions{});
    if (!after) continue;  // no solution from what is left: a receiver reports no fix
    if (before) fix->position += after->position - before->position;
    fix->num_satellites = after->num_used;
    out.push_back(std::move(r));
  }
  records = std::move(out);
}

void fewSatellites(std::vector<LogRecord>& records, const Span& span) {
  followFixes(records, changeEpochs(records, span, [](PseudorangeEpoch& e, int index) {
                std::vector<SatelliteObservation> kept = byElevation(std::move(e.observations));
                kept.resize(std::min<std::size_t>(kept.size(), index % (kMaxFewSatellites + 1)));
                e.observations = std::move(kept);
              }));
  // An epoch without satellites is no record at all (a log cannot hold one, a receiver sends none).
  records.erase(std::remove_if(records.begin(), records.end(),
                               [](const LogRecord& r) {
                                 const auto* e = std::get_if<PseudorangeEpoch>(&r);
                                 return e && e->observations.empty();
                               }),
                records.end());
}

void clockJump(std::vector<LogRecord>& records, const Span& span) {
  followFixes(records, changeEpochs(records, span, [](PseudorangeEpoch& e, int) {
                for (SatelliteObservation& o : e.observations) o.pseudorange += kClockJumpM;
              }));
}

void satelliteError(std::vector<LogRecord>& records, const Span& span) {
  std::optional<std::pair<GnssSystem, int>> chosen;
  followFixes(records, changeEpochs(records, span, [&](PseudorangeEpoch& e, int) {
                if (!chosen && !e.observations.empty()) {
                  const std::vector<SatelliteObservation> sorted = byElevation(e.observations);
                  chosen = std::make_pair(sorted.front().system, sorted.front().prn);
                }
                for (SatelliteObservation& o : e.observations)
                  if (chosen && o.system == chosen->first && o.prn == chosen->second) o.pseudorange += kSatelliteErrorM;
              }));
}

void stuckImuAxis(std::vector<LogRecord>& records, const Span& span) {
  std::optional<double> held;
  for (LogRecord& r : records) {
    auto* imu = std::get_if<ImuSample>(&r);
    if (!imu) continue;
    if (imu->time < span.begin) held = imu->specific_force.x();
    if (!span.contains(imu->time)) continue;
    if (!held) held = imu->specific_force.x();
    imu->specific_force.x() = *held;
  }
}

void gap(std::vector<LogRecord>& records, const Span& span) {
  records.erase(std::remove_if(records.begin(), records.end(),
                               [&](const LogRecord& r) {
                                 return recordKind(r) != RecordKind::Truth && span.contains(recordTime(r));
                               }),
                records.end());
}

void futureStamps(std::vector<LogRecord>& records, const Span& span) {
  const GpsNanos ahead = fromSeconds(kFutureStampS);
  std::vector<LogRecord> out;
  out.reserve(records.size());
  int imu = 0, odometry = 0;
  for (LogRecord& r : records) {
    out.push_back(r);
    if (!span.contains(recordTime(r))) continue;
    const RecordKind kind = recordKind(r);
    const bool copy = kind == RecordKind::Gnss || kind == RecordKind::Fix ||
                      (kind == RecordKind::Imu && imu++ % kFutureImuEvery == 0) ||
                      (kind == RecordKind::Odometry && odometry++ % kFutureImuEvery == 0);
    if (!copy) continue;
    LogRecord future = r;
    std::visit([&](auto& sample) { sample.time += ahead; }, future);
    out.push_back(std::move(future));
  }
  records = std::move(out);
}

}  // namespace

std::string_view faultName(FaultKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "?";
}

LogFault parseFault(std::string_view text) {
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string_view::npos ? a : text.find(':', a + 1);
  if (b == std::string_view::npos || text.find(':', b + 1) != std::string_view::npos)
    throw std::invalid_argument(fmt::format("fault '{}': expected KIND:START:DURATION", text));
  LogFault fault;
  const std::string_view kind = text.substr(0, a);
  const auto* found = std::find_if(std::begin(kNames), std::end(kNames), [&](const auto& n) { return n.second == kind; });
  if (found == std::end(kNames)) {
    std::string known;
    for (const auto& n : kNames) known += fmt::format("{}{}", known.empty() ? "" : ", ", n.second);
    throw std::invalid_argument(fmt::format("fault '{}': unknown kind '{}' (one of {})", text, kind, known));
  }
  fault.kind = found->first;
  fault.start_s = parseNumber(text, text.substr(a + 1, b - a - 1), "start");
  fault.duration_s = parseNumber(text, text.substr(b + 1), "duration");
  if (fault.duration_s == 0 && fault.kind != FaultKind::ClockJump)
    throw std::invalid_argument(fmt::format("fault '{}': the duration must be > 0 (only a clock jump may last "
                                            "to the end, with 0)", text));
  return fault;
}

std::vector<LogRecord> injectFaults(const std::vector<LogRecord>& records, const std::vector<LogFault>& faults) {
  std::vector<LogRecord> out = records;
  if (out.empty()) return out;
  const GpsNanos first = recordTime(out.front());
  for (const LogFault& f : faults) {
    const Span span = spanOf(f, first);
    switch (f.kind) {
      case FaultKind::FewSatellites: fewSatellites(out, span); break;
      case FaultKind::ClockJump: clockJump(out, span); break;
      case FaultKind::SatelliteError: satelliteError(out, span); break;
      case FaultKind::StuckImuAxis: stuckImuAxis(out, span); break;
      case FaultKind::Gap: gap(out, span); break;
      case FaultKind::FutureStamps: futureStamps(out, span); break;
    }
  }
  return out;
}

}  // namespace canyon

#include "clients/adapters/rtklib_pos.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

#include "solver/geodesy.h"
#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::vector<std::string> splitWhitespace(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string token;
  while (in >> token) out.push_back(token);
  return out;
}

bool parseNumber(const std::string& s, double& out) {
  const char* begin = s.data();
  if (!s.empty() && s[0] == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

bool parseInt(std::string_view s, int& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

enum class PositionKind { Geodetic, Ecef };
enum class VelocityKind { None, Enu, Ecef };

struct Layout {
  bool utc = false;
  PositionKind position = PositionKind::Geodetic;
  VelocityKind velocity = VelocityKind::None;
  // Data-field indices (the time takes fields 0 and 1).
  int p[3] = {-1, -1, -1};
  int v[3] = {-1, -1, -1};
  int quality = -1;
  int fields = 0;  // expected fields per data line
};

// A header or time this reader cannot use.
Refusal invalid(std::string reason) { return Refusal{RefusalCode::InvalidValue, std::move(reason)}; }

// Builds the layout from the header's column names; refused for an unsupported one.
OrRefusal<Layout> layoutOf(const std::vector<std::string>& names) {
  // names[0] is the time system; data line field i + 1 holds column names[i] for i >= 1.
  Layout l;
  if (names[0] == "UTC") l.utc = true;
  else if (names[0] == "JST") return invalid("JST time is not supported (write the solution in GPST or UTC)");
  else if (names[0] != "GPST") return invalid(fmt::format("time system '{}' is not GPST or UTC", names[0]));
  std::map<std::string, int> at;
  for (std::size_t i = 1; i < names.size(); ++i) at[names[i]] = static_cast<int>(i) + 1;
  auto find = [&](const char* name) { const auto it = at.find(name); return it == at.end() ? -1 : it->second; };
  if (find("latitude(d'\")") >= 0) return invalid("latitude in degrees-minutes-seconds is not supported (write decimal degrees)");
  if (find("latitude(deg)") >= 0) {
    l.position = PositionKind::Geodetic;
    l.p[0] = find("latitude(deg)"); l.p[1] = find("longitude(deg)"); l.p[2] = find("height(m)");
  } else if (find("x-ecef(m)") >= 0) {
    l.position = PositionKind::Ecef;
    l.p[0] = find("x-ecef(m)"); l.p[1] = find("y-ecef(m)"); l.p[2] = find("z-ecef(m)");
  }
  if (l.p[0] < 0 || l.p[1] < 0 || l.p[2] < 0)
    return invalid("the header has no position columns (latitude(deg) longitude(deg) height(m), or x/y/z-ecef(m))");
  l.quality = find("Q");
  if (l.quality < 0) return invalid("the header has no Q (solution quality) column");
  if (find("vn(m/s)") >= 0 && find("ve(m/s)") >= 0 && find("vu(m/s)") >= 0) {
    l.velocity = VelocityKind::Enu;
    l.v[0] = find("ve(m/s)"); l.v[1] = find("vn(m/s)"); l.v[2] = find("vu(m/s)");
  } else if (find("vx-ecef(m/s)") >= 0 && find("vy-ecef(m/s)") >= 0 && find("vz-ecef(m/s)") >= 0) {
    l.velocity = VelocityKind::Ecef;
    l.v[0] = find("vx-ecef(m/s)"); l.v[1] = find("vy-ecef(m/s)"); l.v[2] = find("vz-ecef(m/s)");
  }
  l.fields = static_cast<int>(names.size()) + 1;
  return l;
}

// "2025/08/28" "17:30:39.749" or "2381" "408639.749".
OrRefusal<GpsNanos> parseTime(const std::string& a, const std::string& b, bool utc) {
  if (a.find('/') != std::string::npos) {
    CalendarTime c;
    const auto d1 = a.find('/'), d2 = a.find('/', d1 + 1);
    const auto c1 = b.find(':'), c2 = b.find(':', c1 == std::string::npos ? 0 : c1 + 1);
    if (d2 == std::string::npos || c1 == std::string::npos || c2 == std::string::npos ||
        !parseInt(std::string_view(a).substr(0, d1), c.year) ||
        !parseInt(std::string_view(a).substr(d1 + 1, d2 - d1 - 1), c.month) ||
        !parseInt(std::string_view(a).substr(d2 + 1), c.day) ||
        !parseInt(std::string_view(b).substr(0, c1), c.hour) ||
        !parseInt(std::string_view(b).substr(c1 + 1, c2 - c1 - 1), c.minute) ||
        !parseNumber(b.substr(c2 + 1), c.second))
      return invalid(fmt::format("time '{} {}' is not yyyy/mm/dd hh:mm:ss.sss", a, b));
    const auto t = utc ? gpsTimeFromUtcCalendar(c) : gpsTimeFromGpstCalendar(c);
    if (!t) return invalid(fmt::format("time '{} {}' is not a valid date after the GPS epoch", a, b));
    return *t;
  }
  int week = 0;
  double tow = 0;
  if (!parseInt(a, week) || !parseNumber(b, tow) || week < 0 || tow < 0 || tow >= 604800)
    return invalid(fmt::format("time '{} {}' is neither yyyy/mm/dd hh:mm:ss.sss nor GPS week and time of week", a, b));
  if (utc)
    return invalid("week/time-of-week times in UTC are not supported");
  return gpsTimeFromWeekTow(week, tow);
}

}  // namespace

OrRefusal<RtklibPosData> readRtklibPos(const std::string& path, const RtklibPosOptions& options) {
  auto fail = [](std::string reason) -> OrRefusal<RtklibPosData> {
    return Refusal{RefusalCode::InvalidValue, std::move(reason)};
  };
  if (!std::isfinite(options.height_offset_m)) return fail(fmt::format("{}: height offset is not finite", path));
  std::ifstream in(path);
  if (!in) return fail(fmt::format("{}: cannot open the file", path));

  RtklibPosData data;
  RtklibPosSummary& s = data.summary;
  auto report = [&](int line, const std::string& reason) {
    ++s.malformed_lines;
    if (s.problems.size() < options.max_problem_messages) s.problems.push_back(fmt::format("{}:{}: {}", path, line, reason));
  };
  std::optional<Layout> layout;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '%') {
      const auto names = splitWhitespace(line.substr(1));
      if (!names.empty() && (names[0] == "GPST" || names[0] == "UTC" || names[0] == "JST")) {
        const OrRefusal<Layout> read = layoutOf(names);
        if (!read) return fail(fmt::format("{}:{}: {}", path, number, read.reason()));
        layout = *read;
        s.time_system = names[0];
        s.has_velocity = layout->velocity != VelocityKind::None;
      }
      continue;
    }
    if (!layout) return fail(fmt::format("{}:{}: data before the column header ('%  GPST ...' line)", path, number));
    ++s.data_lines;
    const auto f = splitWhitespace(line);
    if (static_cast<int>(f.size()) != layout->fields) {
      report(number, fmt::format("{} fields, the header announces {}", f.size(), layout->fields));
      continue;
    }
    const OrRefusal<GpsNanos> t = parseTime(f[0], f[1], layout->utc);
    if (!t) { report(number, t.reason()); continue; }
    double p[3], v[3] = {0, 0, 0}, q = 0;
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      if (!parseNumber(f[layout->p[k]], p[k])) { report(number, fmt::format("position field {} '{}' is not a number", layout->p[k] + 1, f[layout->p[k]])); ok = false; }
      if (ok && layout->velocity != VelocityKind::None && !parseNumber(f[layout->v[k]], v[k])) {
        report(number, fmt::format("velocity field {} '{}' is not a number", layout->v[k] + 1, f[layout->v[k]]));
        ok = false;
      }
    }
    if (!ok) continue;
    if (!parseNumber(f[layout->quality], q) || q != std::floor(q) || q < 0 || q > 7) {
      report(number, fmt::format("Q '{}' is not a solution quality 0..7", f[layout->quality]));
      continue;
    }
    GroundTruth g;
    g.time = *t;
    if (layout->position == PositionKind::Geodetic) {
      if (std::abs(p[0]) > 90 || std::abs(p[1]) > 360) {
        report(number, fmt::format("latitude {} / longitude {} out of range", p[0], p[1]));
        continue;
      }
      g.position = geodeticToEcef(Geodetic{p[0] * kDeg, p[1] * kDeg, p[2] + options.height_offset_m});
    } else {
      g.position = Vec3(p[0], p[1], p[2]);
    }
    if (layout->velocity == VelocityKind::Enu) g.velocity = enuToEcefRotation(g.position) * Vec3(v[0], v[1], v[2]);
    if (layout->velocity == VelocityKind::Ecef) g.velocity = Vec3(v[0], v[1], v[2]);
    g.fixed = q == 1;
    if (!data.points.empty() && g.time <= data.points.back().time) {
      report(number, fmt::format("time {} s does not increase (previous line at {} s)", toSeconds(g.time),
                                 toSeconds(data.points.back().time)));
      continue;
    }
    data.points.push_back(g);
    if (g.fixed) ++s.fixed;
  }
  if (!layout) return fail(fmt::format("{}: no column header ('%  GPST  latitude(deg) ...' line) found", path));
  s.points = static_cast<int>(data.points.size());
  return data;
}

}  // namespace canyon

#include "clients/adapters/imu_csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "solver/log/csv_row.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Line {
  ImuSample sample;
  std::int64_t counter = 0;
  std::size_t end_offset = 0;  // byte after the line's newline, in the file as read
  std::size_t lf_before = 0;   // bare LFs up to and including this line's
  bool complete = false;       // ended by a newline
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::optional<std::string> parseLine(std::string_view text, Line& line, double gravity) {
  std::vector<std::string> cells;
  if (auto why = splitCsvRow(text, cells)) return why;
  if (cells.size() != 7)
    return fmt::format("{} fields, expected 7 (ax,ay,az [g], gx,gy,gz [deg/s], counter [ms])", cells.size());
  std::array<std::string_view, 7> fields;
  for (std::size_t i = 0; i < fields.size(); ++i) fields[i] = trim(cells[i]);
  static constexpr const char* kNames[6] = {"ax", "ay", "az", "gx", "gy", "gz"};
  double v[6];
  for (int i = 0; i < 6; ++i) {
    const auto f = fields[i];
    const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v[i]);
    if (f.empty() || ec != std::errc() || ptr != f.data() + f.size()) return fmt::format("{} '{}' is not a number", kNames[i], f);
    if (!std::isfinite(v[i])) return fmt::format("{} '{}' is not finite", kNames[i], f);
  }
  const auto f = fields[6];
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), line.counter);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size()) return fmt::format("counter '{}' is not an integer", f);
  if (line.counter < 0) return fmt::format("counter {} is negative", line.counter);
  line.sample.specific_force = Vec3(v[0], v[1], v[2]) * gravity;
  line.sample.angular_rate = Vec3(v[3], v[4], v[5]) * kDeg;
  return std::nullopt;
}

}  // namespace

GpsNanos ImuClockFit::timeOf(std::int64_t counter_ms) const {
  const double seconds = offset_s + slope * static_cast<double>(counter_ms - counter_origin_ms) * 1e-3;
  return start + fromSeconds(seconds);
}

OrRefusal<ImuCsvData> readImuCsv(const std::string& csv_path, const RtklibTimeTag& tag, const ImuCsvOptions& options) {
  auto fail = [&](std::string reason) -> OrRefusal<ImuCsvData> {
    return Refusal{RefusalCode::InvalidValue, fmt::format("{}: {}", csv_path, reason)};
  };
  if (tag.records.empty()) return fail("its time-tag file has no records");
  if (!(options.standard_gravity > 0)) return fail("standard_gravity must be positive");
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) return fail("cannot open the file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  ImuCsvData data;
  ImuCsvSummary& s = data.summary;
  auto report = [&](int line_number, const std::string& reason) {
    ++s.malformed_lines;
    if (s.problems.size() < options.max_problem_messages) {
      s.problems.push_back(fmt::format("{}:{}: {}", csv_path, line_number, reason));
    }
  };

  std::vector<Line> lines;
  std::size_t position = 0, bare_lf = 0;
  int line_number = 0;
  std::optional<std::int64_t> previous_counter;
  while (position < text.size()) {
    const std::size_t newline = text.find('\n', position);
    const bool complete = newline != std::string::npos;
    const std::size_t end = complete ? newline + 1 : text.size();
    if (complete && (newline == 0 || text[newline - 1] != '\r')) ++bare_lf;
    ++line_number;
    const std::string_view body = trim(std::string_view(text).substr(position, (complete ? newline : end) - position));
    position = end;
    if (body.empty()) continue;
    ++s.data_lines;
    Line line;
    if (const auto problem = parseLine(body, line, options.standard_gravity)) {
      report(line_number, *problem + (complete ? "" : " (last line, not ended by a newline)"));
      continue;
    }
    if (previous_counter && line.counter <= *previous_counter) {
      report(line_number, fmt::format("counter {} does not increase (previous {})", line.counter, *previous_counter));
      continue;
    }
    previous_counter = line.counter;
    line.end_offset = end;
    line.lf_before = bare_lf;
    line.complete = complete;
    lines.push_back(line);
  }

  const std::uint64_t last_position = tag.records.back().file_position;
  switch (options.line_ends) {
    case TagLineEnds::AsRead: s.crlf_restored = false; break;
    case TagLineEnds::RestoreCrlf: s.crlf_restored = true; break;
    case TagLineEnds::Auto: {
      const auto as_read = static_cast<double>(text.size());
      const auto restored = static_cast<double>(text.size() + bare_lf);
      s.crlf_restored = bare_lf > 0 && std::abs(restored - last_position) < std::abs(as_read - last_position);
      break;
    }
  }

  // Arrival time of each complete line, and the least-squares line through them.
  std::vector<std::pair<double, double>> points;  // (counter s from origin, arrival s from start)
  const std::int64_t origin = lines.empty() ? 0 : lines.front().counter;
  for (const Line& line : lines) {
    if (!line.complete) continue;
    const std::uint64_t end = line.end_offset + (s.crlf_restored ? line.lf_before : 0);
    const auto it = std::lower_bound(tag.records.begin(), tag.records.end(), end,
                                     [](const TimeTagRecord& r, std::uint64_t pos) { return r.file_position < pos; });
    if (it == tag.records.end()) continue;
    points.emplace_back(static_cast<double>(line.counter - origin) * 1e-3, it->tick_ms * 1e-3);
  }
  if (points.size() < 2) return fail(fmt::format("only {} lines can be matched with a time-tag record", points.size()));
  double mx = 0, my = 0;
  for (const auto& [x, y] : points) {
    mx += x;
    my += y;
  }
  mx /= points.size();
  my /= points.size();
  double sxx = 0, sxy = 0;
  for (const auto& [x, y] : points) {
    sxx += (x - mx) * (x - mx);
    sxy += (x - mx) * (y - my);
  }
  if (!(sxx > 0)) return fail("the matched lines all have the same counter");
  ImuClockFit& fit = s.clock;
  fit.slope = sxy / sxx;
  if (!(fit.slope > 0)) return fail(fmt::format("the fitted clock slope {} is not positive", fit.slope));
  const double intercept = my - fit.slope * mx;
  double sum_r2 = 0, min_r = INFINITY, max_r = -INFINITY;
  for (const auto& [x, y] : points) {
    const double r = y - (intercept + fit.slope * x);
    sum_r2 += r * r;
    min_r = std::min(min_r, r);
    max_r = std::max(max_r, r);
  }
  fit.counter_origin_ms = origin;
  fit.start = tag.start;
  fit.residual_rms_s = std::sqrt(sum_r2 / points.size());
  fit.latency_shift_s = min_r;
  fit.offset_s = intercept + min_r;
  fit.max_latency_s = max_r - min_r;
  fit.lines_used = static_cast<int>(points.size());

  data.samples.reserve(lines.size());
  for (Line& line : lines) {
    line.sample.time = fit.timeOf(line.counter);
    // Counters 1 ms apart stay apart with a positive slope near 1; the check guards the log's rule.
    if (!data.samples.empty() && line.sample.time <= data.samples.back().time) continue;
    data.samples.push_back(line.sample);
  }
  s.samples = static_cast<int>(data.samples.size());
  return data;
}

}  // namespace canyon

#include "clients/ubx2log/conversion_report.h"

#include <fmt/format.h>

#include <algorithm>

namespace canyon {
namespace {

void appendProblems(std::string& out, const std::vector<std::string>& problems, std::size_t total,
                    std::size_t max_problems) {
  const std::size_t shown = std::min(problems.size(), max_problems);
  for (std::size_t i = 0; i < shown; ++i) out += "  " + problems[i] + "\n";
  if (total > shown) out += fmt::format("  ... {} more\n", total - shown);
}

}  // namespace

std::string reportUbx(const std::string& path, const UbxDecodeSummary& s, std::size_t max_problems) {
  std::string out = fmt::format("{}: {} UBX frames:", path, s.frames.frames);
  for (const auto& [name, n] : s.messages) out += fmt::format(" {} {},", name, n);
  out.back() = '\n';
  out += fmt::format("  {} bad checksums, {} oversized lengths, {} truncated frames, {} bytes outside UBX frames "
                     "(NMEA, noise)\n",
                     s.frames.bad_checksums, s.frames.oversized_lengths, s.frames.truncated,
                     s.frames.bytes_outside_frames);
  out += "  ephemerides decoded:";
  for (GnssSystem sys : kAllSystems) out += fmt::format(" {} {}", systemName(sys), s.ephemerides[index(sys)]);
  out += fmt::format("; Klobuchar coefficients: {}\n", s.ionosphere_source);
  out += fmt::format("  {} GNSS epochs, {} fixes (NAV-PVT carrier solution: {} none, {} float, {} fixed)\n",
                     s.gnss_epochs, s.fixes, s.carrier_solutions[0], s.carrier_solutions[1], s.carrier_solutions[2]);
  if (!s.skipped.empty()) {
    out += "  left out:\n";
    for (const auto& [reason, n] : s.skipped) out += fmt::format("    {:6d}  {}\n", n, reason);
  }
  appendProblems(out, s.problems, s.problem_count, max_problems);
  return out;
}

std::string reportImu(const std::string& path, const ImuCsvSummary& s, const TimeTagReadSummary& tag,
                      std::size_t max_problems) {
  std::string out = fmt::format(
      "{}: {} samples from {} lines ({} malformed); counter -> GPST: slope {:.7f}, fit residual RMS {:.1f} ms, "
      "lower-envelope shift {:.1f} ms, largest latency {:.1f} ms, {} lines matched with {} tag records{}\n",
      path, s.samples, s.data_lines, s.malformed_lines, s.clock.slope, s.clock.residual_rms_s * 1e3,
      s.clock.latency_shift_s * 1e3, s.clock.max_latency_s * 1e3, s.clock.lines_used, tag.records,
      s.crlf_restored ? " (CRLF line ends restored for the tag positions)" : "");
  appendProblems(out, tag.problems, tag.rejected, max_problems);
  appendProblems(out, s.problems, static_cast<std::size_t>(s.malformed_lines), max_problems);
  return out;
}

std::string reportPos(const std::string& path, const RtklibPosSummary& s, std::size_t max_problems) {
  std::string out = fmt::format("{}: {} reference points ({} fixed), time in {}, {} velocity, {} malformed lines\n",
                                path, s.points, s.fixed, s.time_system, s.has_velocity ? "with" : "without",
                                s.malformed_lines);
  appendProblems(out, s.problems, static_cast<std::size_t>(s.malformed_lines), max_problems);
  return out;
}

}  // namespace canyon

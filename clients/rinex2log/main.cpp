// canyon-rinex2log: converts RINEX 3 observation and navigation files into a canonical canyon log
// (docs/log-format.md): each observation epoch becomes a GNSS epoch with satellite positions,
// clocks and atmospheric corrections from the broadcast ephemerides, built by the same code as
// canyon-ubx2log (clients/adapters/rinex_conversion.h).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "clients/adapters/rinex_conversion.h"
#include "solver/log/log_writer.h"

namespace {

using namespace canyon;

struct Settings {
  std::string obs_path, output_path;
  std::vector<std::string> nav_paths;
  std::string fix_source = "none";
  double elevation_mask_deg = 0;
  bool no_iono = false, no_tropo = false, quiet = false;
  std::size_t max_problems = 20;
};

std::string report(const Settings& s, const RinexConversionSummary& summary, std::size_t written) {
  std::string out =
      fmt::format("{}: {} epochs read, {} GNSS epochs and {} fixes written to {}\n", s.obs_path, summary.epochs_read,
                  summary.gnss_epochs, summary.fixes, s.output_path.empty() ? "stdout" : s.output_path);
  out += "  ephemerides read:";
  for (GnssSystem sys : kAllSystems) out += fmt::format(" {} {}", systemName(sys), summary.ephemerides[index(sys)]);
  out += fmt::format("; Klobuchar coefficients: {}\n", summary.ionosphere_source);
  if (!summary.skipped.empty()) {
    out += "  left out:\n";
    for (const auto& [reason, n] : summary.skipped) out += fmt::format("    {:6d}  {}\n", n, reason);
  }
  const std::size_t shown = std::min(summary.issues.size(), s.max_problems);
  for (std::size_t i = 0; i < shown; ++i) out += "  " + describe(summary.issues[i]) + "\n";
  if (summary.issues.size() > shown) out += fmt::format("  ... {} more\n", summary.issues.size() - shown);
  if (written == 0) out += "  nothing written\n";
  return out;
}

int run(const Settings& s, std::ostream& out) {
  std::vector<RinexNavigation> navigation;
  for (const std::string& path : s.nav_paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::cerr << "canyon-rinex2log: " << path << ": cannot open for reading\n";
      return 1;
    }
    navigation.push_back(readRinexNavigation(in, path));
  }
  std::ifstream obs(s.obs_path, std::ios::binary);
  if (!obs) {
    std::cerr << "canyon-rinex2log: " << s.obs_path << ": cannot open for reading\n";
    return 1;
  }
  RinexConversionOptions options;
  options.pseudoranges.elevation_mask = s.elevation_mask_deg * M_PI / 180.0;
  options.pseudoranges.apply_ionosphere = !s.no_iono;
  options.pseudoranges.apply_troposphere = !s.no_tropo;
  options.spp_fixes = s.fix_source == "spp";
  const RinexConversion conversion = convertRinex(obs, s.obs_path, navigation, options);

  LogWriter writer(out);
  writer.comment("written by canyon-rinex2log");
  writer.comment(fmt::format("GNSS{} from {}", options.spp_fixes ? " and FIX (spp)" : "", s.obs_path));
  for (const std::string& path : s.nav_paths) writer.comment("ephemerides from " + path);
  std::size_t written = 0;
  for (const LogRecord& r : conversion.records) {
    try {
      writer.write(r);
      ++written;
    } catch (const std::invalid_argument& e) {
      std::cerr << "canyon-rinex2log: record at t=" << recordTime(r) << " ns not written: " << e.what() << "\n";
    }
  }
  out.flush();
  if (!s.quiet) std::cerr << report(s, conversion.summary, written);
  if (!writer.good()) {
    std::cerr << "canyon-rinex2log: writing the log failed (disk full or closed pipe)\n";
    return 1;
  }
  return written > 0 && written == conversion.records.size() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "canyon-rinex2log: convert RINEX 3 (3.00-3.05) observation and navigation files into a canonical canyon log\n"
      "(docs/log-format.md). Each observation epoch -> one GNSS epoch: one signal per satellite (GPS C1C, Galileo\n"
      "C1C/C1X/C1B, BeiDou C2I/C1I/C6I), satellite position/velocity/clock from the broadcast ephemerides (GPS LNAV,\n"
      "Galileo I/NAV, BeiDou), Klobuchar ionosphere from the navigation header, Saastamoinen troposphere, elevation\n"
      "and azimuth: the same code as canyon-ubx2log. GLONASS is left out (no GLONASS orbit model).\n"
      "Problems are reported as file:line: reason; a bad line loses only what it holds.\n"
      "Exit status: 0 done, 1 an input could not be read or nothing was written, 2 bad command line."};
  app.add_option("--obs", s.obs_path, "RINEX 3 observation file")->required()->check(CLI::ExistingFile);
  app.add_option("--nav", s.nav_paths, "RINEX 3 navigation file (repeat for several)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", s.output_path, "canonical log to write (default: stdout)");
  app.add_option("--fix-source", s.fix_source, "FIX records from: spp (canyon's SPP of each epoch), none")
      ->check(CLI::IsMember({"spp", "none"}))
      ->capture_default_str();
  app.add_option("--elevation-mask", s.elevation_mask_deg, "leave out satellites below this elevation, deg")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  app.add_flag("--no-iono", s.no_iono, "do not fill the ionospheric delay (iono_m = 0)");
  app.add_flag("--no-tropo", s.no_tropo, "do not fill the tropospheric delay (tropo_m = 0)");
  app.add_option("--problems", s.max_problems, "print at most this many problem lines")->capture_default_str();
  app.add_flag("-q,--quiet", s.quiet, "print no summary on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  std::ofstream file;
  if (!s.output_path.empty()) {
    file.open(s.output_path, std::ios::binary | std::ios::trunc);
    if (!file) {
      std::cerr << "canyon-rinex2log: " << s.output_path << ": cannot open for writing\n";
      return 1;
    }
  }
  return run(s, s.output_path.empty() ? std::cout : file);
}

// canyon-ubx2log: converts a u-blox receiver recording into a canonical canyon log
// (docs/log-format.md): RXM-RAWX + RXM-SFRBX -> GNSS epochs with satellite positions, clocks and
// atmospheric corrections, NAV-PVT -> FIX, an IMU CSV with its RTKLIB time tags -> IMU, an RTKLIB
// .pos -> TRUTH. In --stream mode it reads a pipe or a serial device and writes each record as
// soon as it is complete (publishing to canyon-server over DDS is canyon-replay's job).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>

#include "clients/adapters/imu_csv.h"
#include "clients/adapters/rtklib_pos.h"
#include "clients/adapters/rtklib_tag.h"
#include "clients/adapters/track_fixes.h"
#include "clients/adapters/ubx_record_decoder.h"
#include "clients/ubx2log/byte_source.h"
#include "clients/ubx2log/conversion_report.h"
#include "solver/log/log_writer.h"

namespace {

using namespace canyon;

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

// SIGINT / SIGTERM end the stream loop after the current chunk; no SA_RESTART, so a blocked
// read() returns at once.
void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

struct Settings {
  std::string ubx_path, imu_path, imu_tag_path, pos_path, output_path;
  std::string fix_source = "navpvt";
  double elevation_mask_deg = 0;
  double truth_height_offset = 0;
  bool no_iono = false, no_tropo = false, stream = false, quiet = false;
  int baud = 115200;
  long max_epochs = 0;
  std::size_t max_problems = 20;
  TrackDegradation track;  // --fix-source track
  double imu_yaw_deg = 0;  // the IMU's axes turned about z into the body frame (x forward, y left, z up)
};

UbxRecordDecoderOptions decoderOptions(const Settings& s) {
  UbxRecordDecoderOptions o;
  o.fix_source = s.fix_source == "spp"      ? FixSource::Spp
                 : s.fix_source == "navpvt" ? FixSource::NavPvt
                                            : FixSource::None;  // none, or track (from --pos below)
  o.pseudoranges.elevation_mask = s.elevation_mask_deg * M_PI / 180.0;
  o.pseudoranges.apply_ionosphere = !s.no_iono;
  o.pseudoranges.apply_troposphere = !s.no_tropo;
  o.max_problem_messages = std::max<std::size_t>(s.max_problems, 1);
  return o;
}

// Writes one record; false (with the reason on stderr) when the writer refuses it, which the
// decoders' own ordering rules should make impossible.
bool writeRecord(LogWriter& writer, const LogRecord& r) {
  try {
    writer.write(r);
    return true;
  } catch (const std::invalid_argument& e) {
    std::cerr << "canyon-ubx2log: record at t=" << recordTime(r) << " ns not written: " << e.what() << "\n";
    return false;
  }
}

// Streams the UBX input: each chunk's records are written and flushed at once.
int runStream(const Settings& s, std::ostream& out) {
  auto source = ByteSource::open(s.ubx_path, s.baud);
  if (!source) {
    std::cerr << "canyon-ubx2log: " << source.refusal().reason << "\n";
    return 1;
  }
  installStopHandlers();
  LogWriter writer(out);
  writer.comment(fmt::format("canyon-ubx2log --stream {} ({})", s.ubx_path,
                             source->isTerminal() ? fmt::format("serial, {} baud", s.baud) : "pipe or file"));
  out.flush();
  UbxRecordDecoder decoder(s.ubx_path, decoderOptions(s));
  std::vector<std::uint8_t> buffer(4096);
  long epochs = 0;
  bool done = false;
  auto emit = [&](const std::vector<LogRecord>& records) {
    for (const LogRecord& r : records) {
      if (s.max_epochs > 0 && recordKind(r) == RecordKind::Gnss && epochs >= s.max_epochs) {
        done = true;
        break;
      }
      writeRecord(writer, r);
      if (recordKind(r) == RecordKind::Gnss) ++epochs;
    }
    out.flush();
    if (!writer.good()) done = true;
  };
  while (!done && !g_stop) {
    const auto read = source->read(buffer.data(), buffer.size());
    if (!read) {
      std::cerr << "canyon-ubx2log: " << s.ubx_path << ": read failed: " << read.refusal().reason << "\n";
      break;
    }
    const long n = *read;
    if (n == 0) break;
    if (n == -1) continue;  // interrupted: the loop condition sees g_stop
    emit(decoder.feed(buffer.data(), static_cast<std::size_t>(n)));
  }
  if (!done) emit(decoder.finish());
  if (!s.quiet) std::cerr << reportUbx(s.ubx_path, decoder.summary(), s.max_problems);
  if (!writer.good()) {
    std::cerr << "canyon-ubx2log: writing the log failed (disk full or closed pipe)\n";
    return 1;
  }
  return epochs > 0 ? 0 : 1;
}

int runFiles(const Settings& s, std::ostream& out) {
  std::vector<LogRecord> records;
  std::vector<std::string> provenance;
  if (!s.ubx_path.empty()) {
    auto source = ByteSource::open(s.ubx_path, s.baud);
    if (!source) {
      std::cerr << "canyon-ubx2log: " << source.refusal().reason << "\n";
      return 1;
    }
    UbxRecordDecoder decoder(s.ubx_path, decoderOptions(s));
    std::vector<std::uint8_t> buffer(1 << 16);
    while (true) {
      const auto read = source->read(buffer.data(), buffer.size());
      if (!read) {
        std::cerr << "canyon-ubx2log: " << s.ubx_path << ": read failed: " << read.refusal().reason << "\n";
        return 1;
      }
      const long n = *read;
      if (n == 0) break;
      if (n == -1) continue;
      auto part = decoder.feed(buffer.data(), static_cast<std::size_t>(n));
      records.insert(records.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
    }
    auto rest = decoder.finish();
    records.insert(records.end(), std::make_move_iterator(rest.begin()), std::make_move_iterator(rest.end()));
    const UbxDecodeSummary summary = decoder.summary();
    if (!s.quiet) std::cerr << reportUbx(s.ubx_path, summary, s.max_problems);
    provenance.push_back(fmt::format("GNSS and FIX ({}) from {}", s.fix_source, s.ubx_path));
  }
  if (!s.imu_path.empty()) {
    const std::string tag_path = s.imu_tag_path.empty() ? s.imu_path + ".tag" : s.imu_tag_path;
    TimeTagReadSummary tag_summary;
    const auto tag = readRtklibTimeTag(tag_path, &tag_summary, s.max_problems);
    if (!tag) {
      std::cerr << "canyon-ubx2log: " << tag.refusal().reason << "\n";
      return 1;
    }
    const auto imu = readImuCsv(s.imu_path, *tag, ImuCsvOptions{});
    if (!imu) {
      std::cerr << "canyon-ubx2log: " << imu.refusal().reason << "\n";
      return 1;
    }
    if (!s.quiet) std::cerr << reportImu(s.imu_path, imu->summary, tag_summary, s.max_problems);
    const Mat3 to_body = Eigen::AngleAxisd(s.imu_yaw_deg * M_PI / 180, Vec3::UnitZ()).toRotationMatrix();
    for (ImuSample sample : imu->samples) {
      sample.specific_force = to_body * sample.specific_force;
      sample.angular_rate = to_body * sample.angular_rate;
      records.emplace_back(sample);
    }
    provenance.push_back(fmt::format("IMU (no orientation) from {} with time tags {}, axes turned {} deg about z",
                                     s.imu_path, tag_path, s.imu_yaw_deg));
  }
  if (!s.pos_path.empty()) {
    RtklibPosOptions pos_options;
    pos_options.height_offset_m = s.truth_height_offset;
    const auto pos = readRtklibPos(s.pos_path, pos_options);
    if (!pos) {
      std::cerr << "canyon-ubx2log: " << pos.refusal().reason << "\n";
      return 1;
    }
    if (!s.quiet) std::cerr << reportPos(s.pos_path, pos->summary, s.max_problems);
    for (const GroundTruth& g : pos->points) records.emplace_back(g);
    provenance.push_back(fmt::format("TRUTH from {} (fixed = RTKLIB Q 1, height offset {} m)", s.pos_path,
                                     s.truth_height_offset));
    if (s.fix_source == "track") {
      const auto fixes = fixesFromTrack(pos->points, s.track);
      if (!fixes) {
        std::cerr << "canyon-ubx2log: --fix-source track: " << fixes.refusal().reason << "\n";
        return 2;
      }
      for (const PositionFix& f : *fixes) records.emplace_back(f);
      provenance.push_back(fmt::format("FIX from the TRUTH track: {} Hz, {} m of white noise per axis (seed {})",
                                       s.track.rate_hz, s.track.noise_m, s.track.seed));
    }
  }
  if (records.empty()) {
    std::cerr << "canyon-ubx2log: the inputs gave no records\n";
    return 1;
  }
  // One time line for all kinds (each kind is already in order; the sort is stable).
  std::stable_sort(records.begin(), records.end(),
                   [](const LogRecord& a, const LogRecord& b) { return recordTime(a) < recordTime(b); });
  LogWriter writer(out);
  writer.comment("written by canyon-ubx2log");
  for (const std::string& p : provenance) writer.comment(p);
  std::size_t written = 0;
  for (const LogRecord& r : records) written += writeRecord(writer, r) ? 1 : 0;
  out.flush();
  if (!writer.good()) {
    std::cerr << "canyon-ubx2log: writing the log failed (disk full or closed pipe)\n";
    return 1;
  }
  if (!s.quiet) {
    std::cerr << fmt::format("wrote {} records to {}\n", written, s.output_path.empty() ? "stdout" : s.output_path);
  }
  return written == records.size() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "canyon-ubx2log: convert a u-blox UBX recording into a canonical canyon log (docs/log-format.md).\n"
      "  RXM-RAWX + RXM-SFRBX -> GNSS epochs: one signal per satellite (GPS L1C/A, Galileo E1, BeiDou B1I or B3I),\n"
      "     satellite position/velocity/clock from the decoded broadcast ephemerides (GPS LNAV, Galileo I/NAV,\n"
      "     BeiDou D1), Klobuchar ionosphere, Saastamoinen troposphere, elevation and azimuth.\n"
      "  NAV-PVT -> FIX (covariance from hAcc/vAcc, HDOP from NAV-DOP or else pDOP).\n"
      "  --imu CSV (+ RTKLIB .tag) -> IMU samples in GPS time, without orientation.\n"
      "  --pos RTKLIB solution -> TRUTH (fixed = Q 1).\n"
      "File mode merges all inputs in time order. --stream reads a pipe or serial device (UBX only) and\n"
      "writes each record as it completes; canyon-replay publishes logs to the server over DDS.\n"
      "Problems are reported as file:offset (UBX) or file:line (CSV, .pos) with the reason.\n"
      "Exit status: 0 done, 1 an input could not be read or nothing was written, 2 bad command line."};
  app.add_option("-u,--ubx", s.ubx_path, "u-blox UBX input: file, '-' for stdin; with --stream also a FIFO or serial device");
  app.add_option("--imu", s.imu_path, "raw IMU CSV: ax,ay,az [g], gx,gy,gz [deg/s], counter [ms]")->check(CLI::ExistingFile);
  app.add_option("--imu-tag", s.imu_tag_path, "RTKLIB time-tag file of the IMU CSV (default: <imu>.tag)")
      ->check(CLI::ExistingFile);
  app.add_option("--imu-yaw", s.imu_yaw_deg,
                 "turn the IMU's axes by this many degrees about its z axis into canyon's body frame (x forward, "
                 "y left, z up); drive_0708's IMU has x backward and y right: 180")
      ->capture_default_str();
  app.add_option("--pos", s.pos_path, "RTKLIB .pos solution to use as TRUTH")->check(CLI::ExistingFile);
  app.add_option("--truth-height-offset", s.truth_height_offset,
                 "metres added to the .pos heights (e.g. minus the geoid separation when they are above sea level)")
      ->capture_default_str();
  app.add_option("-o,--output", s.output_path, "canonical log to write (default: stdout)");
  app.add_option("--fix-source", s.fix_source,
                 "FIX records from: navpvt (receiver), spp (canyon's SPP), track (the --pos track, degraded), none")
      ->check(CLI::IsMember({"navpvt", "spp", "track", "none"}))
      ->capture_default_str();
  app.add_option("--track-rate", s.track.rate_hz, "--fix-source track: fixes per second")->capture_default_str();
  app.add_option("--track-noise", s.track.noise_m, "--fix-source track: white noise per ECEF axis, m")
      ->capture_default_str();
  app.add_option("--track-seed", s.track.seed, "--fix-source track: seed of the noise")->capture_default_str();
  app.add_option("--elevation-mask", s.elevation_mask_deg, "leave out satellites below this elevation, deg")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  app.add_flag("--no-iono", s.no_iono, "do not fill the ionospheric delay (iono_m = 0)");
  app.add_flag("--no-tropo", s.no_tropo, "do not fill the tropospheric delay (tropo_m = 0)");
  app.add_flag("--stream", s.stream, "decode as bytes arrive and write each record at once (UBX only)");
  app.add_option("--baud", s.baud, "serial speed when --ubx is a terminal device")->capture_default_str();
  app.add_option("--max-epochs", s.max_epochs, "--stream: stop after this many GNSS epochs (0: until the input ends)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--problems", s.max_problems, "print at most this many problem lines per input")->capture_default_str();
  app.add_flag("-q,--quiet", s.quiet, "print no summary on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help or the error
    return code == 0 ? 0 : 2;
  }

  if (s.fix_source == "track" && s.pos_path.empty()) {
    std::cerr << "canyon-ubx2log: --fix-source track needs --pos (the track the fixes are made from)\n";
    return 2;
  }
  if (s.ubx_path.empty() && s.imu_path.empty() && s.pos_path.empty()) {
    std::cerr << "canyon-ubx2log: give at least one input (--ubx, --imu or --pos); see --help\n";
    return 2;
  }
  if (s.stream && (s.ubx_path.empty() || !s.imu_path.empty() || !s.pos_path.empty())) {
    std::cerr << "canyon-ubx2log: --stream takes a --ubx input only (IMU CSV and .pos are files: convert them "
                 "without --stream)\n";
    return 2;
  }
  std::ofstream file;
  if (!s.output_path.empty()) {
    file.open(s.output_path, std::ios::binary | std::ios::trunc);
    if (!file) {
      std::cerr << "canyon-ubx2log: " << s.output_path << ": cannot open for writing\n";
      return 1;
    }
  }
  std::ostream& out = s.output_path.empty() ? std::cout : file;
  return s.stream ? runStream(s, out) : runFiles(s, out);
}

// canyon-record: subscribes to a canyon-server's outputs over DDS and writes them as a recording
// (docs/recording-format.md) that canyon-eval and spreadsheets read; optionally also SQLite and
// the smoothed-window and diagnostics tables. Stops after N epochs, after a duration, or on
// SIGINT/SIGTERM, and drains the readers before it closes, so nothing received is lost.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "clients/common/stop_signal.h"
#include "clients/record/extra_tables.h"
#include "clients/record/recorder.h"
#include "clients/record/recording_session.h"
#include "clients/record/sqlite_recording.h"
#include "idl/dds.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitWriteFailed = 1;  // the recording could not be opened or written
constexpr int kExitUsage = 2;
constexpr int kExitDdsError = 4;

int fail(int code, const std::string& message) {
  std::cerr << "canyon-record: " << message << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace canyon;
  CLI::App app{"canyon-record: record a canyon-server's estimates, final states, residuals and status over DDS "
               "into a recording directory for canyon-eval (docs/recording-format.md)."};
  app.footer(
      "Tables: DIR/estimates.csv, residuals.csv, status.csv (the recording); with --smoothed-window also\n"
      "DIR/smoothed_window.csv, with --diagnostics DIR/diagnostics.csv (see docs/clients.md).\n"
      "Stops after --epochs, after --duration or on SIGINT/SIGTERM (whichever comes first); it then drains\n"
      "what DDS already delivered, flushes and closes, and exits 0. Every row is flushed as it is written.\n"
      "Exit status: 0 done; 1 the recording could not be opened or written; 2 bad command line; 4 DDS error.\n"
      "DDS: with CYCLONEDDS_URI unset the bundled loopback-only config is used (see docs/dds.md).\n"
      "Example: canyon-record -o run1 --epochs 300 --sqlite run1/recording.sqlite");

  std::string output, sqlite_path, vehicle, partition, count_by = "fgo-tc";
  bool append = false, replace = false, smoothed = false, diagnostics = false;
  std::uint64_t epochs = 0;
  double duration_s = 0, linger_s = 0.5;
  int domain = 0;
  app.add_option("-o,--output", output, "recording directory (created if missing)")->required();
  auto* append_flag = app.add_flag("--append", append,
                                   "continue the recording in DIR: keep its rows, skip rows it already has "
                                   "(same vehicle, estimator, kind and time for estimates)");
  app.add_flag("--replace", replace, "replace the recording in DIR")->excludes(append_flag);
  app.add_option("--sqlite", sqlite_path, "also write the three tables into this SQLite database (same --append / "
                                          "--replace rules)");
  app.add_flag("--smoothed-window", smoothed, "also record every SmoothedWindow snapshot (DIR/smoothed_window.csv)");
  app.add_flag("--diagnostics", diagnostics, "also record the server's diagnostics (DIR/diagnostics.csv)");
  app.add_option("--vehicle", vehicle, "record only this vehicle (default: every vehicle)");
  app.add_option("--epochs", epochs, "stop after this many epochs (see --count-by); 0: no limit")
      ->capture_default_str();
  app.add_option("--count-by", count_by, "estimator whose real-time estimates count epochs, or 'any' (an epoch "
                                         "is counted when any estimator publishes a newer one)")
      ->check(CLI::IsMember({"ekf-lc", "ekf-tc", "fgo-lc", "fgo-tc", "any"}))
      ->capture_default_str();
  app.add_option("--duration", duration_s, "stop after this many seconds; 0: no limit")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--linger", linger_s, "after the last epoch of --epochs, keep recording this many seconds so "
                                       "that its residuals, final states and status still arrive")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--partition", partition, "DDS partition the server uses (default: none)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help or the error
    return rc == 0 ? kExitOk : kExitUsage;
  }

  const RecordingMode mode = append ? RecordingMode::Append : replace ? RecordingMode::Replace : RecordingMode::New;
  RecorderOptions options;
  if (!vehicle.empty()) options.vehicle_id = vehicle;
  if (count_by == "any") options.count_by = std::nullopt;
  else options.count_by = parseEstimatorKind(count_by);
  options.smoothed_window = smoothed;
  options.diagnostics = diagnostics;
  options.qos.partition = partition;

  installStopHandlers();
  OpenedRecording recording;
  std::unique_ptr<SqliteRecording> sqlite;
  std::unique_ptr<CsvTableFile> smoothed_table, diagnostics_table;
  try {
    recording = openRecording(output, mode);
    if (recording.cut_partial_lines)
      std::cerr << "canyon-record: " << output << ": cut " << recording.cut_partial_lines
                << " unterminated last line(s) left by an interrupted recorder\n";
    if (!sqlite_path.empty()) sqlite = std::make_unique<SqliteRecording>(sqlite_path, mode);
    namespace fs = std::filesystem;
    if (smoothed)
      smoothed_table = std::make_unique<CsvTableFile>((fs::path(output) / kSmoothedWindowFile).string(),
                                                      smoothedWindowColumns(), mode);
    if (diagnostics)
      diagnostics_table = std::make_unique<CsvTableFile>((fs::path(output) / kDiagnosticsFile).string(),
                                                         diagnosticColumns(), mode);
  } catch (const std::exception& e) {
    return fail(kExitWriteFailed, e.what());
  }
  if (sqlite) {
    // Rows an appended CSV recording holds go into the database too (INSERT OR IGNORE skips any
    // it has), so the two stay the same recording.
    try {
      for (const auto& row : recording.existing.estimates) sqlite->write(row);
      for (const auto& row : recording.existing.residuals) sqlite->write(row);
      for (const auto& row : recording.existing.status) sqlite->write(row);
      sqlite->commit();
    } catch (const std::exception& e) {
      return fail(kExitWriteFailed, e.what());
    }
  }
  RowKeys keys;
  keys.remember(recording.existing);

  std::unique_ptr<Participant> participant;
  std::unique_ptr<Recorder> recorder;
  try {
    std::cerr << ensureDdsConfig() << "\n";
    participant = std::make_unique<Participant>(static_cast<dds_domainid_t>(domain));
    recorder = std::make_unique<Recorder>(*participant, options, *recording.writer, sqlite.get(),
                                          smoothed_table.get(), diagnostics_table.get(), std::move(keys));
  } catch (const std::exception& e) {
    return fail(kExitDdsError, e.what());
  }
  std::cerr << fmt::format("canyon-record: recording {} into {}{} (DDS domain {})\n",
                           vehicle.empty() ? "every vehicle" : "vehicle " + vehicle, output,
                           recording.existing.estimates.empty() ? "" : " (appending)", domain);

  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  std::optional<Clock::time_point> stop_at;
  if (duration_s > 0) stop_at = started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(duration_s));
  std::string why = "signal";
  bool said_matched = false;
  try {
    while (stopSignal().load() == 0) {
      if (!said_matched && recorder->outputsMatched()) {
        std::cerr << "canyon-record: matched a server's outputs (estimates, final states, residuals, status)\n";
        said_matched = true;
      }
      const auto now = Clock::now();
      if (stop_at && now >= *stop_at) {
        if (why == "signal") why = "duration";
        break;
      }
      recorder->poll(std::chrono::milliseconds(100));
      if (epochs > 0 && recorder->epochs() >= epochs && why == "signal") {
        why = fmt::format("{} epochs", epochs);
        const auto linger_end =
            Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(linger_s));
        stop_at = stop_at ? std::min(*stop_at, linger_end) : linger_end;
      }
    }
    if (stopSignal().load() != 0) why = fmt::format("signal {}", stopSignal().load());
    recorder->finish();
    recording.writer->close();
    if (sqlite) sqlite->close();
  } catch (const std::exception& e) {
    return fail(kExitWriteFailed, e.what());
  }
  const RecorderCounts& c = recorder->counts();
  std::cerr << fmt::format(
      "canyon-record: stopped ({}): {} epochs; rows: {} estimates, {} final states, {} residuals, {} status, "
      "{} smoothed-window, {} diagnostics; {} duplicates skipped, {} refused, {} estimates missed (seq gaps), "
      "{} LC residuals rotated at a neighbouring estimate\n",
      why, recorder->epochs(), c.estimates, c.final_states, c.residual_rows, c.status_rows, c.smoothed_rows,
      c.diagnostics, c.duplicates, c.refused, c.estimate_seq_gaps, c.approximate_frames);
  return kExitOk;
}

#pragma once
// The optional tables canyon-record writes beside a recording (canyon-eval ignores them):
//   smoothed_window.csv (--smoothed-window): every state of every SmoothedWindow snapshot, one row
//     per state: vehicle_id, estimator, snapshot_time_ns (newest state), snapshot_seq, window_s
//     (-1 batch), total_states, index (0 = oldest sent), time_ns, x, y, z, vx, vy, vz,
//     var_x, var_y, var_z (ECEF m^2), clock_gps_m .. clock_beidou_m (empty when not estimated),
//     clock_drift_mps. A snapshot of a W-state window is W rows: large for long windows.
//   diagnostics.csv (--diagnostics): one row per rejected input: vehicle_id, time_ns, seq, topic,
//     sample_seq, code, reason.
// Same cell rules as the recording (docs/recording-format.md); every row is flushed as written.
// In Append mode an existing table must have the same header; its unterminated last line is cut.
// Rows are not de-duplicated (a snapshot or diagnostic is not re-sent to a new subscriber).
#include <fstream>
#include <string>
#include <vector>

#include "clients/record/recording_session.h"
#include "idl/canyon.h"

namespace canyon {

inline constexpr char kSmoothedWindowFile[] = "smoothed_window.csv";
inline constexpr char kDiagnosticsFile[] = "diagnostics.csv";

class CsvTableFile {
 public:
  // Throws std::runtime_error naming the path and why (exists in New mode, other header, I/O).
  CsvTableFile(const std::string& path, const std::vector<std::string>& columns, RecordingMode mode);
  void writeRow(const std::vector<std::string>& cells);  // throws std::runtime_error on I/O failure
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::size_t columns_;
  std::ofstream out_;
};

// Rows written; throws std::invalid_argument for an unknown estimator code.
std::size_t writeSmoothedWindow(CsvTableFile& table, const canyon_v1_SmoothedWindow& sample);
void writeDiagnostic(CsvTableFile& table, const canyon_v1_Diagnostic& sample);

const std::vector<std::string>& smoothedWindowColumns();
const std::vector<std::string>& diagnosticColumns();

}  // namespace canyon

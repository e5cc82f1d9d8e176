#pragma once
// Recorder: subscribes to the server's outputs and writes them as recording rows.
//   Estimate, FinalState, Residuals, Status  -> the recording (RecordingWriter; SQLite too if given)
//   SmoothedWindow, Diagnostic               -> their own CSV tables, when given (extra_tables.h)
// Samples of other vehicles than RecorderOptions::vehicle_id are ignored. A row already in the
// recording (RowKeys) is skipped, so an appended recording holds no duplicates. A sample that
// cannot become a valid row is counted as refused and its reason logged (first few).
// LC residuals arrive in ENU; the ECEF rows need the estimate's position at the same epoch. A
// residual whose estimate has not arrived yet waits for it (topics are not ordered with respect to
// each other); at finish() the ones still waiting use the vehicle's newest estimate (counted in
// approximate_frames) - the ENU frame moves by microradians between epochs.
// Epochs: the number of distinct epochs seen in real-time estimates of `count_by` (nullopt: of any
// estimator), per vehicle, counted when an estimate is newer than that vehicle's newest so far.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "clients/record/extra_tables.h"
#include "clients/record/row_keys.h"
#include "clients/record/sqlite_recording.h"
#include "idl/dds.h"
#include "idl/loss_counter.h"
#include "solver/evaluation/recording_writer.h"

namespace canyon {

struct RecorderOptions {
  std::optional<std::string> vehicle_id;        // nullopt: every vehicle
  std::optional<EstimatorKind> count_by = EstimatorKind::FgoTc;  // which estimates count epochs
  bool smoothed_window = false;                 // subscribe to SmoothedWindow (needs a table)
  bool diagnostics = false;                     // subscribe to Diagnostic (needs a table)
  QosOptions qos;                               // partition etc.; must agree with the server's
  std::size_t max_logged_refusals = 10;         // reasons printed to stderr, then only counted
};

struct RecorderCounts {
  std::uint64_t estimates = 0, final_states = 0, residual_rows = 0, status_rows = 0;
  std::uint64_t smoothed_rows = 0, diagnostics = 0;
  std::uint64_t duplicates = 0;          // rows the recording already held
  std::uint64_t refused = 0;             // samples that could not become valid rows
  std::uint64_t approximate_frames = 0;  // LC residuals rotated at a neighbouring estimate
  std::uint64_t estimate_seq_gaps = 0;   // Estimate samples missed (gaps in seq)
};

class Recorder {
 public:
  // The sinks must outlive the recorder; sqlite, smoothed and diagnostics may be null.
  Recorder(const Participant& participant, RecorderOptions options, RecordingWriter& recording,
           SqliteRecording* sqlite, CsvTableFile* smoothed, CsvTableFile* diagnostics, RowKeys keys);

  // Takes whatever the readers hold, waiting up to `wait` for estimates when there are none,
  // and writes it. Returns the number of samples taken. Throws std::runtime_error when writing
  // fails (the caller stops: a recorder that cannot write has failed).
  std::size_t poll(std::chrono::milliseconds wait);
  // Drains every reader until a pass takes nothing (at most `max_passes`), resolves waiting LC
  // residuals, commits SQLite and flushes the tables.
  void finish(int max_passes = 100);

  std::uint64_t epochs() const { return epochs_; }
  const RecorderCounts& counts() const { return counts_; }
  // Writers matched on the Estimate topic (0: no server seen yet).
  std::uint32_t matchedServers() const { return estimates_.matchedWriters(); }
  // Whether the estimate, final-state, residual and status readers have each matched a writer.
  // From then on nothing a matched server writes on them is missed; before, a server that has
  // matched these readers may write samples they never see (a volatile reader starts at its match).
  bool outputsMatched() const;

 private:
  struct PendingResidual {
    canyon_v1_Residuals sample;  // shallow copy with an empty satellite sequence (LC has none)
    int polls_waited = 0;
  };
  bool wanted(const char (&vehicle_id)[33]) const;
  void handle(const canyon_v1_Estimate& s, const dds_sample_info_t& info);
  void handle(const canyon_v1_FinalState& s);
  void handle(const canyon_v1_Residuals& s);
  void handle(const canyon_v1_Status& s);
  void resolvePending(bool at_finish);
  void writeResidualRows(const canyon_v1_Residuals& s, const Geodetic& frame);
  void refuse(const char* topic, const std::exception& e);
  template <typename Row>
  void store(const Row& row, std::uint64_t& counter);

  RecorderOptions options_;
  RecordingWriter& recording_;
  SqliteRecording* sqlite_;
  CsvTableFile* smoothed_table_;
  CsvTableFile* diagnostics_table_;
  RowKeys keys_;

  Reader<canyon_v1_Estimate> estimates_;
  Reader<canyon_v1_FinalState> finals_;
  Reader<canyon_v1_Residuals> residuals_;
  Reader<canyon_v1_Status> status_;
  std::optional<Reader<canyon_v1_SmoothedWindow>> smoothed_;
  std::optional<Reader<canyon_v1_Diagnostic>> diagnostics_;

  // Recent estimate positions per (vehicle, estimator code): time -> geodetic, bounded.
  std::map<std::pair<std::string, std::uint8_t>, std::map<GpsNanos, Geodetic>> frames_;
  std::map<std::string, Geodetic> newest_frame_;  // per vehicle
  std::map<std::pair<std::string, std::uint8_t>, std::optional<Window>> window_in_force_;
  std::deque<PendingResidual> pending_;
  std::map<std::string, GpsNanos> newest_epoch_;  // per vehicle, for epoch counting
  std::uint64_t epochs_ = 0;
  LossCounter estimate_loss_;
  RecorderCounts counts_;
};

}  // namespace canyon
